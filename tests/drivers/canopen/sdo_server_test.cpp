// SdoServer against scripted client frames: the server's timeout, unknown and unexpected command
// specifiers, malformed requests, aborts from the client, and size checks of segmented downloads.

#include <legbench/drivers/canopen/sdo_server.h>

#include <gtest/gtest.h>

#include "canopen_test_support.h"

namespace legbench::canopen {
namespace {

using namespace std::chrono_literals;
using testing::frame;
using testing::MemoryObjectDictionary;
using testing::pattern;
using Access = MemoryObjectDictionary::Access;
using Bytes = std::vector<std::uint8_t>;

constexpr ObjectAddress kDomain{0x2100, 0};
constexpr ObjectAddress kControlword{0x6040, 0};

class SdoServerTest : public ::testing::Test {
 protected:
  SdoServerTest() {
    dictionary.add(kDomain, pattern(20), Access::read_write, false);
    dictionary.add(kControlword, {0x00, 0x00});
  }
  std::optional<CanFrame> send(std::initializer_list<std::uint8_t> bytes, std::chrono::nanoseconds now = 0ms) {
    return server.on_frame(frame(0x605, bytes), now);
  }
  static CanFrame abort_frame(ObjectAddress object, AbortCode code) {
    return encode_sdo_response(5, SdoAbort{object, code});
  }

  MemoryObjectDictionary dictionary;
  SdoServer server{NodeId{5}, dictionary, {.timeout = 200ms}};
};

TEST_F(SdoServerTest, TimesOutWhenTheClientStopsInTheMiddleOfAnUpload) {
  EXPECT_EQ(send({0x40, 0x00, 0x21, 0x00, 0, 0, 0, 0}, 1s), frame(0x585, {0x41, 0x00, 0x21, 0x00, 20, 0, 0, 0}));
  EXPECT_EQ(send({0x60, 0, 0, 0, 0, 0, 0, 0}, 1100ms)->payload()[0], 0x00);
  EXPECT_TRUE(server.busy());
  EXPECT_EQ(server.deadline(), 1300ms);
  EXPECT_FALSE(server.check_timeout(1300ms).has_value());
  const auto timeout = server.check_timeout(1300ms + 1ns);
  ASSERT_TRUE(timeout.has_value());
  EXPECT_EQ(*timeout, frame(0x585, {0x80, 0x00, 0x21, 0x00, 0x00, 0x00, 0x04, 0x05}));
  EXPECT_FALSE(server.busy());
  EXPECT_FALSE(server.check_timeout(10s).has_value()) << "once";
  // The late segment request has no transfer any more.
  EXPECT_EQ(send({0x70, 0, 0, 0, 0, 0, 0, 0}, 2s), abort_frame({}, AbortCode::command_specifier_invalid));
}

TEST_F(SdoServerTest, TimesOutWhenTheClientStopsInTheMiddleOfADownload) {
  EXPECT_EQ(send({0x21, 0x00, 0x21, 0x00, 14, 0, 0, 0}, 0ms), frame(0x585, {0x60, 0x00, 0x21, 0x00, 0, 0, 0, 0}));
  EXPECT_TRUE(server.check_timeout(201ms).has_value());
  EXPECT_EQ(dictionary.writes(), 0u);
}

TEST_F(SdoServerTest, ExpeditedTransfersLeaveNothingToTimeOut) {
  EXPECT_EQ(send({0x2B, 0x40, 0x60, 0x00, 0x0F, 0x00, 0, 0}), frame(0x585, {0x60, 0x40, 0x60, 0x00, 0, 0, 0, 0}));
  EXPECT_FALSE(server.busy());
  EXPECT_FALSE(server.check_timeout(1h).has_value());
  EXPECT_EQ(dictionary.value(kControlword), (Bytes{0x0F, 0x00}));
}

TEST_F(SdoServerTest, UnknownCommandSpecifierIsAborted) {
  EXPECT_EQ(send({0xE0, 0x40, 0x60, 0x00, 0, 0, 0, 0}),
            abort_frame(kControlword, AbortCode::command_specifier_invalid));
  // Block download / upload initiate: block transfer is refused by design, the same way.
  EXPECT_EQ(send({0xC6, 0x00, 0x21, 0x00, 20, 0, 0, 0}), abort_frame(kDomain, AbortCode::command_specifier_invalid));
  EXPECT_EQ(send({0xA4, 0x00, 0x21, 0x00, 0x7F, 0, 0, 0}), abort_frame(kDomain, AbortCode::command_specifier_invalid));
}

TEST_F(SdoServerTest, SegmentRequestsWithoutATransferAreAborted) {
  EXPECT_EQ(send({0x60, 0, 0, 0, 0, 0, 0, 0}), abort_frame({}, AbortCode::command_specifier_invalid));
  EXPECT_EQ(send({0x00, 1, 2, 3, 4, 5, 6, 7}), abort_frame({}, AbortCode::command_specifier_invalid));
  // A download segment during an upload.
  ASSERT_TRUE(send({0x40, 0x00, 0x21, 0x00, 0, 0, 0, 0}).has_value());
  EXPECT_EQ(send({0x00, 1, 2, 3, 4, 5, 6, 7}), abort_frame(kDomain, AbortCode::command_specifier_invalid));
  EXPECT_FALSE(server.busy());
}

TEST_F(SdoServerTest, MalformedRequestsAreAborted) {
  EXPECT_EQ(send({0x40, 0x40, 0x60, 0x00}), abort_frame(kControlword, AbortCode::command_specifier_invalid))
      << "4 bytes: the multiplexer is still read";
  EXPECT_EQ(send({0x40}), abort_frame({}, AbortCode::command_specifier_invalid));
  EXPECT_EQ(send({}), abort_frame({}, AbortCode::command_specifier_invalid));
  EXPECT_EQ(server.on_frame(CanFrame::remote(0x605, IdFormat::standard, 8), 0ms),
            abort_frame({}, AbortCode::command_specifier_invalid));
}

TEST_F(SdoServerTest, OtherTrafficIsIgnored) {
  for (const CanFrame& other :
       {frame(0x606, {0x40, 0x40, 0x60, 0x00, 0, 0, 0, 0}), frame(0x585, {0x40, 0x40, 0x60, 0x00, 0, 0, 0, 0}),
        frame(0x000, {0x01, 0x05}), CanFrame::data(0x605, IdFormat::extended, {0x40, 0x40, 0x60, 0x00, 0, 0, 0, 0}),
        CanFrame::fd(0x605, IdFormat::standard, {0x40, 0x40, 0x60, 0x00, 0, 0, 0, 0})}) {
    EXPECT_FALSE(server.on_frame(other, 0ms).has_value()) << other;
  }
}

TEST_F(SdoServerTest, AnAbortFromTheClientEndsTheTransferSilently) {
  ASSERT_TRUE(send({0x40, 0x00, 0x21, 0x00, 0, 0, 0, 0}).has_value());
  EXPECT_TRUE(server.busy());
  EXPECT_FALSE(send({0x80, 0x00, 0x21, 0x00, 0x00, 0x00, 0x04, 0x05}).has_value());
  EXPECT_FALSE(server.busy());
  EXPECT_FALSE(send({0x80, 0x00, 0x21, 0x00, 0x00, 0x00, 0x04, 0x05}).has_value()) << "also when idle";
}

TEST_F(SdoServerTest, ANewInitiateReplacesARunningTransfer) {
  ASSERT_TRUE(send({0x21, 0x00, 0x21, 0x00, 14, 0, 0, 0}).has_value());
  ASSERT_TRUE(send({0x00, 1, 2, 3, 4, 5, 6, 7}).has_value());
  EXPECT_EQ(send({0x40, 0x40, 0x60, 0x00, 0, 0, 0, 0}), frame(0x585, {0x4B, 0x40, 0x60, 0x00, 0, 0, 0, 0}));
  EXPECT_FALSE(server.busy());
  EXPECT_EQ(dictionary.writes(), 0u) << "the abandoned download wrote nothing";
}

TEST_F(SdoServerTest, SegmentedDownloadMustMatchItsIndicatedSize) {
  ASSERT_TRUE(send({0x21, 0x00, 0x21, 0x00, 10, 0, 0, 0}).has_value());
  ASSERT_TRUE(send({0x00, 1, 2, 3, 4, 5, 6, 7}).has_value());
  EXPECT_EQ(send({0x11, 1, 2, 3, 4, 5, 6, 7}), abort_frame(kDomain, AbortCode::length_too_high)) << "14 of 10";

  ASSERT_TRUE(send({0x21, 0x00, 0x21, 0x00, 10, 0, 0, 0}).has_value());
  EXPECT_EQ(send({0x01, 1, 2, 3, 4, 5, 6, 7}), abort_frame(kDomain, AbortCode::length_too_low)) << "7 of 10";
  EXPECT_EQ(dictionary.writes(), 0u);

  ASSERT_TRUE(send({0x20, 0x00, 0x21, 0x00, 0, 0, 0, 0}).has_value()) << "size not indicated";
  EXPECT_EQ(send({0x05, 1, 2, 3, 4, 5, 0, 0}), frame(0x585, {0x20, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(dictionary.value(kDomain), (Bytes{1, 2, 3, 4, 5}));
}

TEST_F(SdoServerTest, DownloadLargerThanTheBufferIsRefusedAtOnce) {
  EXPECT_EQ(send({0x21, 0x00, 0x21, 0x00, 0xFF, 0xFF, 0xFF, 0xFF}), abort_frame(kDomain, AbortCode::out_of_memory));
}

TEST_F(SdoServerTest, ExpeditedDownloadWithoutSizePassesAllFourBytes) {
  dictionary.add({0x6065, 0}, {0, 0, 0, 0});
  EXPECT_EQ(send({0x22, 0x65, 0x60, 0x00, 0x10, 0x27, 0x00, 0x00}), frame(0x585, {0x60, 0x65, 0x60, 0x00, 0, 0, 0, 0}));
  EXPECT_EQ(dictionary.value({0x6065, 0}), (Bytes{0x10, 0x27, 0x00, 0x00}));
  // The access decides: a 2-byte object refuses the 4 bytes.
  EXPECT_EQ(send({0x22, 0x40, 0x60, 0x00, 0x06, 0x00, 0x00, 0x00}),
            abort_frame(kControlword, AbortCode::length_too_high));
}

}  // namespace
}  // namespace legbench::canopen
