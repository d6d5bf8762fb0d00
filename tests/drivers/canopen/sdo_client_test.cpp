// SdoClient against scripted server frames: timeouts on virtual time, and every way a server's
// answer can be wrong.

#include <legbench/drivers/canopen/sdo_client.h>

#include <gtest/gtest.h>

#include "canopen_test_support.h"

namespace legbench::canopen {
namespace {

using namespace std::chrono_literals;
using testing::frame;
using testing::pattern;
using Bytes = std::vector<std::uint8_t>;

constexpr ObjectAddress kPositionActual{0x6064, 0x00};
constexpr ObjectAddress kFollowingErrorWindow{0x6065, 0x00};
constexpr ObjectAddress kDeviceName{0x1008, 0x00};

// A copy: the event is usually a temporary.
SdoAborted aborted(const SdoClientEvent& event) {
  const auto* abort = std::get_if<SdoAborted>(&event);
  if (abort == nullptr) throw std::runtime_error("no abort");
  return *abort;
}

class SdoClientTest : public ::testing::Test {
 protected:
  SdoClient client{NodeId{1}, {.timeout = 100ms}};
};

TEST_F(SdoClientTest, TimesOutWhenTheServerDoesNotAnswer) {
  const auto request = client.start_upload(kDeviceName, 1000ms);
  ASSERT_TRUE(request.has_value());
  EXPECT_EQ(client.deadline(), 1100ms);
  EXPECT_FALSE(client.check_timeout(1050ms).has_value());
  EXPECT_FALSE(client.check_timeout(1100ms).has_value()) << "the deadline itself is in time";
  const auto timeout = client.check_timeout(1100ms + 1ns);
  ASSERT_TRUE(timeout.has_value());
  EXPECT_EQ(timeout->code, AbortCode::protocol_timed_out);
  EXPECT_EQ(timeout->origin, AbortOrigin::client);
  EXPECT_EQ(timeout->object, kDeviceName);
  ASSERT_TRUE(timeout->frame.has_value());
  EXPECT_EQ(*timeout->frame, frame(0x601, {0x80, 0x08, 0x10, 0x00, 0x00, 0x00, 0x04, 0x05}));
  EXPECT_FALSE(client.busy());
  EXPECT_FALSE(client.check_timeout(5s).has_value()) << "once";
}

TEST_F(SdoClientTest, EachResponseRestartsTheTimeout) {
  ASSERT_TRUE(client.start_upload(kDeviceName, 0ms).has_value());
  const auto next = client.on_frame(frame(0x581, {0x41, 0x08, 0x10, 0x00, 20, 0, 0, 0}), 90ms);
  ASSERT_TRUE(std::holds_alternative<SdoSend>(next));
  EXPECT_FALSE(client.check_timeout(150ms).has_value());
  EXPECT_EQ(client.deadline(), 190ms);
  EXPECT_TRUE(client.check_timeout(191ms).has_value());
}

TEST_F(SdoClientTest, OneTransferAtATime) {
  ASSERT_TRUE(client.start_upload(kDeviceName, 0ms).has_value());
  EXPECT_EQ(client.start_upload(kPositionActual, 0ms).error(), SdoClientError::busy);
  EXPECT_EQ(client.start_download(kPositionActual, Bytes{1}, 0ms).error(), SdoClientError::busy);
  const auto cancel = client.cancel();
  ASSERT_TRUE(cancel.has_value());
  EXPECT_EQ(*cancel, frame(0x601, {0x80, 0x08, 0x10, 0x00, 0x00, 0x00, 0x00, 0x08}));  // general error
  EXPECT_TRUE(client.start_upload(kPositionActual, 0ms).has_value());
  EXPECT_FALSE(SdoClient(NodeId{2}).cancel().has_value()) << "nothing to cancel";
}

TEST_F(SdoClientTest, OtherTrafficIsIgnored) {
  ASSERT_TRUE(client.start_upload(kPositionActual, 0ms).has_value());
  for (const CanFrame& other : {frame(0x582, {0x43, 0x64, 0x60, 0x00, 1, 2, 3, 4}),  // another server
                                frame(0x601, {0x43, 0x64, 0x60, 0x00, 1, 2, 3, 4}),  // a request
                                frame(0x181, {1, 2, 3, 4, 5, 6, 7, 8}), frame(0x080, {}),
                                CanFrame::data(0x581, IdFormat::extended, {0x43, 0x64, 0x60, 0x00, 1, 2, 3, 4}),
                                CanFrame::fd(0x581, IdFormat::standard, {0x43, 0x64, 0x60, 0x00, 1, 2, 3, 4}),
                                CanFrame::error(can::ErrorClass::bus_off)}) {
    EXPECT_TRUE(std::holds_alternative<SdoIgnored>(client.on_frame(other, 1ms))) << other;
  }
  EXPECT_TRUE(client.busy());
  SdoClient idle{NodeId{1}};
  EXPECT_TRUE(std::holds_alternative<SdoIgnored>(idle.on_frame(frame(0x581, {0x60, 0, 0, 0, 0, 0, 0, 0}), 0ms)))
      << "a response with no transfer running";
}

TEST_F(SdoClientTest, WrongResponseMultiplexerIsAborted) {
  ASSERT_TRUE(client.start_upload(kPositionActual, 0ms).has_value());
  const auto event = client.on_frame(frame(0x581, {0x43, 0x65, 0x60, 0x00, 1, 2, 3, 4}), 1ms);  // 6065h
  const SdoAborted abort = aborted(event);
  EXPECT_EQ(abort.code, AbortCode::general_parameter_incompatibility);
  EXPECT_EQ(abort.origin, AbortOrigin::client);
  EXPECT_EQ(*abort.frame, frame(0x601, {0x80, 0x64, 0x60, 0x00, 0x43, 0x00, 0x04, 0x06}));

  ASSERT_TRUE(client.start_download(kFollowingErrorWindow, Bytes{1, 0, 0, 0}, 0ms).has_value());
  EXPECT_EQ(aborted(client.on_frame(frame(0x581, {0x60, 0x65, 0x60, 0x01, 0, 0, 0, 0}), 1ms)).code,
            AbortCode::general_parameter_incompatibility)
      << "sub-index 01 instead of 00";
}

TEST_F(SdoClientTest, UnknownCommandSpecifierIsAborted) {
  for (const std::uint8_t command : {0xE0, 0xA0, 0xC4}) {  // cs 7, block download/upload responses
    ASSERT_TRUE(client.start_upload(kPositionActual, 0ms).has_value());
    const SdoAborted abort = aborted(client.on_frame(frame(0x581, {command, 0x64, 0x60, 0x00, 0, 0, 0, 0}), 1ms));
    EXPECT_EQ(abort.code, AbortCode::command_specifier_invalid);
    EXPECT_EQ(*abort.frame, frame(0x601, {0x80, 0x64, 0x60, 0x00, 0x01, 0x00, 0x04, 0x05}));
  }
}

TEST_F(SdoClientTest, ResponseOfAnotherProtocolStepIsAborted) {
  ASSERT_TRUE(client.start_upload(kPositionActual, 0ms).has_value());
  EXPECT_EQ(aborted(client.on_frame(frame(0x581, {0x60, 0x64, 0x60, 0x00, 0, 0, 0, 0}), 1ms)).code,
            AbortCode::command_specifier_invalid)
      << "a download response to an upload";
  ASSERT_TRUE(client.start_download(kDeviceName, pattern(20), 0ms).has_value());
  ASSERT_TRUE(
      std::holds_alternative<SdoSend>(client.on_frame(frame(0x581, {0x60, 0x08, 0x10, 0x00, 0, 0, 0, 0}), 1ms)));
  EXPECT_EQ(aborted(client.on_frame(frame(0x581, {0x00, 1, 2, 3, 4, 5, 6, 7}), 2ms)).code,
            AbortCode::command_specifier_invalid)
      << "an upload segment during a download";
}

TEST_F(SdoClientTest, MalformedResponsesAreAborted) {
  ASSERT_TRUE(client.start_upload(kPositionActual, 0ms).has_value());
  EXPECT_EQ(aborted(client.on_frame(frame(0x581, {0x43, 0x64, 0x60, 0x00, 1, 2, 3}), 1ms)).code,
            AbortCode::command_specifier_invalid)
      << "7 bytes";
  ASSERT_TRUE(client.start_upload(kPositionActual, 0ms).has_value());
  EXPECT_EQ(aborted(client.on_frame(frame(0x581, {}), 1ms)).code, AbortCode::command_specifier_invalid);
  ASSERT_TRUE(client.start_upload(kPositionActual, 0ms).has_value());
  EXPECT_EQ(aborted(client.on_frame(CanFrame::remote(0x581, IdFormat::standard, 8), 1ms)).code,
            AbortCode::command_specifier_invalid);
}

TEST_F(SdoClientTest, ServerAbortWithAnyMultiplexerEndsTheTransfer) {
  ASSERT_TRUE(client.start_upload(kPositionActual, 0ms).has_value());
  const SdoAborted abort = aborted(client.on_frame(frame(0x581, {0x80, 0, 0, 0, 0x22, 0x00, 0x00, 0x08}), 1ms));
  EXPECT_EQ(abort.code, AbortCode::data_not_stored_device_state);
  EXPECT_EQ(abort.origin, AbortOrigin::server);
  EXPECT_EQ(abort.object, kPositionActual);
  EXPECT_FALSE(abort.frame.has_value());
  EXPECT_FALSE(client.busy());
}

TEST_F(SdoClientTest, ExpeditedUploadWithoutSizeGivesAllFourBytes) {
  ASSERT_TRUE(client.start_upload(kPositionActual, 0ms).has_value());
  const auto event = client.on_frame(frame(0x581, {0x42, 0x64, 0x60, 0x00, 0x10, 0x20, 0x30, 0x40}), 1ms);
  EXPECT_EQ(std::get<SdoCompleted>(event).data, (Bytes{0x10, 0x20, 0x30, 0x40}));
}

// Found by the sdo_client fuzz target: an expedited upload of 4 bytes completed although the client
// takes at most 2 (the limit was checked for segmented uploads only).
TEST(SdoClientLimits, ExpeditedUploadLargerThanTheLimitIsAborted) {
  SdoClient small{NodeId{1}, {.timeout = 100ms, .max_upload_size = 2}};
  ASSERT_TRUE(small.start_upload(kPositionActual, 0ms).has_value());
  const SdoAborted abort = aborted(small.on_frame(frame(0x581, {0x43, 0x64, 0x60, 0x00, 1, 2, 3, 4}), 1ms));
  EXPECT_EQ(abort.code, AbortCode::out_of_memory);
  EXPECT_EQ(abort.origin, AbortOrigin::client);
  EXPECT_TRUE(abort.frame.has_value());
  EXPECT_FALSE(small.busy());

  ASSERT_TRUE(small.start_upload(kPositionActual, 2ms).has_value());
  const auto event = small.on_frame(frame(0x581, {0x4B, 0x64, 0x60, 0x00, 1, 2, 0, 0}), 3ms);  // 2 bytes
  EXPECT_EQ(std::get<SdoCompleted>(event).data, (Bytes{1, 2}));
}

// Found by the sdo_client fuzz target: a segmented download completed with the bytes it had written as
// its data, where a download's SdoCompleted carries none (sdo_client.h).
TEST_F(SdoClientTest, SegmentedDownloadCompletesWithoutData) {
  const Bytes name{'l', 'e', 'g', 'b', 'e', 'n', 'c', 'h'};
  ASSERT_TRUE(client.start_download(kDeviceName, name, 0ms).has_value());
  ASSERT_TRUE(std::holds_alternative<SdoSend>(client.on_frame(frame(0x581, {0x60, 0x08, 0x10, 0x00, 0, 0, 0, 0}), 0ms)));
  ASSERT_TRUE(std::holds_alternative<SdoSend>(client.on_frame(frame(0x581, {0x20, 0, 0, 0, 0, 0, 0, 0}), 0ms)));
  const auto done = client.on_frame(frame(0x581, {0x30, 0, 0, 0, 0, 0, 0, 0}), 0ms);
  EXPECT_EQ(std::get<SdoCompleted>(done).object, kDeviceName);
  EXPECT_TRUE(std::get<SdoCompleted>(done).data.empty());
}

TEST_F(SdoClientTest, UploadLongerOrShorterThanIndicatedIsAborted) {
  ASSERT_TRUE(client.start_upload(kDeviceName, 0ms).has_value());
  ASSERT_TRUE(
      std::holds_alternative<SdoSend>(client.on_frame(frame(0x581, {0x41, 0x08, 0x10, 0x00, 10, 0, 0, 0}), 0ms)));
  ASSERT_TRUE(std::holds_alternative<SdoSend>(client.on_frame(frame(0x581, {0x00, 1, 2, 3, 4, 5, 6, 7}), 0ms)));
  EXPECT_EQ(aborted(client.on_frame(frame(0x581, {0x10, 1, 2, 3, 4, 5, 6, 7}), 0ms)).code, AbortCode::length_too_high)
      << "14 bytes of 10";

  ASSERT_TRUE(client.start_upload(kDeviceName, 0ms).has_value());
  ASSERT_TRUE(
      std::holds_alternative<SdoSend>(client.on_frame(frame(0x581, {0x41, 0x08, 0x10, 0x00, 10, 0, 0, 0}), 0ms)));
  EXPECT_EQ(aborted(client.on_frame(frame(0x581, {0x01, 1, 2, 3, 4, 5, 6, 7}), 0ms)).code, AbortCode::length_too_low)
      << "7 bytes of 10, then the last segment";
}

TEST_F(SdoClientTest, UploadWithoutIndicatedSizeTakesWhatComes) {
  ASSERT_TRUE(client.start_upload(kDeviceName, 0ms).has_value());
  const auto request = client.on_frame(frame(0x581, {0x40, 0x08, 0x10, 0x00, 0, 0, 0, 0}), 0ms);  // s=0
  EXPECT_EQ(std::get<SdoSend>(request).frame, frame(0x601, {0x60, 0, 0, 0, 0, 0, 0, 0}));
  const auto second = client.on_frame(frame(0x581, {0x00, 'a', 'b', 'c', 'd', 'e', 'f', 'g'}), 0ms);
  EXPECT_EQ(std::get<SdoSend>(second).frame, frame(0x601, {0x70, 0, 0, 0, 0, 0, 0, 0}));
  const auto done = client.on_frame(frame(0x581, {0x1B, 'h', 'i', 0, 0, 0, 0, 0}), 0ms);
  EXPECT_EQ(std::get<SdoCompleted>(done).data, (Bytes{'a', 'b', 'c', 'd', 'e', 'f', 'g', 'h', 'i'}));
}

}  // namespace
}  // namespace legbench::canopen
