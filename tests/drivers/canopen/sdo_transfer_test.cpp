// SdoClient and SdoServer connected in memory: the test carries every frame from one to the other
// (and may alter it on the way). Expedited and segmented reads and writes of every size class,
// toggle errors detected at either end, aborts from the server, and the exact frames of a
// segmented transfer.

#include <gtest/gtest.h>

#include <string>

#include "canopen_test_support.h"
#include <legbench/drivers/canopen/sdo.h>
#include <legbench/drivers/canopen/sdo_client.h>
#include <legbench/drivers/canopen/sdo_server.h>

namespace legbench::canopen {
namespace {

using namespace std::chrono_literals;
using testing::bytes_of;
using testing::Exchange;
using testing::frame;
using testing::MemoryObjectDictionary;
using testing::pattern;
using testing::run_transfer;
using Access = MemoryObjectDictionary::Access;
using Bytes = std::vector<std::uint8_t>;

constexpr NodeId kNode = 1;
constexpr ObjectAddress kDeviceType{od::kDeviceType, 0};
constexpr ObjectAddress kDeviceName{od::kManufacturerDeviceName, 0};
constexpr ObjectAddress kProducerHeartbeat{od::kProducerHeartbeatTime, 0};
constexpr ObjectAddress kFollowingErrorWindow{0x6065, 0};
constexpr ObjectAddress kModesOfOperation{0x6060, 0};
constexpr ObjectAddress kDomain{0x2100, 0};    // a manufacturer DOMAIN of any length
constexpr ObjectAddress kPassword{0x2200, 0};  // write only

class SdoTransferTest : public ::testing::Test {
 protected:
  SdoTransferTest() {
    dictionary.add(kDeviceType, {0x92, 0x01, 0x02, 0x00}, Access::read_only);
    dictionary.add(kDeviceName, Bytes{'E', 'P', 'O', 'S', '4'}, Access::read_write, false);
    dictionary.add(kProducerHeartbeat, {0x64, 0x00});
    dictionary.add(kFollowingErrorWindow, {0xD0, 0x07, 0x00, 0x00});
    dictionary.add(kModesOfOperation, {0x08});
    dictionary.add(kDomain, {}, Access::read_write, false);
    dictionary.add(kPassword, {0, 0, 0, 0}, Access::write_only);
  }

  Exchange download(ObjectAddress object, const Bytes& data) {
    return run_transfer(client, server, client.start_download(object, data, 0ms).value());
  }
  Exchange upload(ObjectAddress object) {
    return run_transfer(client, server, client.start_upload(object, 0ms).value());
  }

  static const SdoCompleted& completed(const Exchange& exchange) {
    const auto* done = std::get_if<SdoCompleted>(&exchange.outcome);
    if (done == nullptr) throw std::runtime_error("the transfer did not complete");
    return *done;
  }
  static const SdoAborted& aborted(const Exchange& exchange) {
    const auto* abort = std::get_if<SdoAborted>(&exchange.outcome);
    if (abort == nullptr) throw std::runtime_error("the transfer was not aborted");
    return *abort;
  }

  MemoryObjectDictionary dictionary;
  SdoClient client{kNode};
  SdoServer server{kNode, dictionary};
};

TEST_F(SdoTransferTest, ExpeditedWritesOfOneTwoAndFourBytes) {
  const Exchange one = download(kModesOfOperation, {0x09});
  EXPECT_TRUE(completed(one).data.empty());
  EXPECT_EQ(one.requests, (std::vector{frame(0x601, {0x2F, 0x60, 0x60, 0x00, 0x09, 0, 0, 0})}));
  EXPECT_EQ(one.responses, (std::vector{frame(0x581, {0x60, 0x60, 0x60, 0x00, 0, 0, 0, 0})}));
  EXPECT_EQ(dictionary.value(kModesOfOperation), (Bytes{0x09}));

  const Exchange two = download(kProducerHeartbeat, {0xC8, 0x00});
  EXPECT_EQ(completed(two).object, kProducerHeartbeat);
  EXPECT_EQ(two.requests.front(), frame(0x601, {0x2B, 0x17, 0x10, 0x00, 0xC8, 0x00, 0, 0}));
  EXPECT_EQ(dictionary.value(kProducerHeartbeat), (Bytes{0xC8, 0x00}));

  const Exchange four = download(kFollowingErrorWindow, {0xE8, 0x03, 0x00, 0x00});
  (void)completed(four);
  EXPECT_EQ(four.requests.front(), frame(0x601, {0x23, 0x65, 0x60, 0x00, 0xE8, 0x03, 0x00, 0x00}));
  EXPECT_EQ(four.responses.front(), frame(0x581, {0x60, 0x65, 0x60, 0x00, 0x00, 0x00, 0x00, 0x00}));
  EXPECT_EQ(dictionary.value(kFollowingErrorWindow), (Bytes{0xE8, 0x03, 0x00, 0x00}));
  EXPECT_FALSE(client.busy());
  EXPECT_FALSE(server.busy());
}

TEST_F(SdoTransferTest, ExpeditedReadsOfOneTwoAndFourBytes) {
  const Exchange one = upload(kModesOfOperation);
  EXPECT_EQ(completed(one).data, (Bytes{0x08}));
  EXPECT_EQ(one.responses, (std::vector{frame(0x581, {0x4F, 0x60, 0x60, 0x00, 0x08, 0, 0, 0})}));

  const Exchange two = upload(kProducerHeartbeat);
  EXPECT_EQ(completed(two).data, (Bytes{0x64, 0x00}));
  EXPECT_EQ(two.responses.front(), frame(0x581, {0x4B, 0x17, 0x10, 0x00, 0x64, 0x00, 0, 0}));

  const Exchange four = upload(kDeviceType);
  EXPECT_EQ(completed(four).data, (Bytes{0x92, 0x01, 0x02, 0x00}));
  EXPECT_EQ(four.requests, (std::vector{frame(0x601, {0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0})}));
  EXPECT_EQ(four.responses, (std::vector{frame(0x581, {0x43, 0x00, 0x10, 0x00, 0x92, 0x01, 0x02, 0x00})}));
  EXPECT_EQ(read_le<std::uint32_t>(completed(four).data).value(), 0x00020192u);
}

TEST_F(SdoTransferTest, SegmentedWriteOfEightBytesFrameByFrame) {
  const Bytes name{'L', 'e', 'g', 'b', 'e', 'n', 'c', 'h'};
  const Exchange exchange = download(kDeviceName, name);
  (void)completed(exchange);
  EXPECT_EQ(exchange.requests, (std::vector{
                                   frame(0x601, {0x21, 0x08, 0x10, 0x00, 0x08, 0x00, 0x00, 0x00}),  // size 8
                                   frame(0x601, {0x00, 'L', 'e', 'g', 'b', 'e', 'n', 'c'}),         // t=0
                                   frame(0x601, {0x1D, 'h', 0, 0, 0, 0, 0, 0}),                     // t=1, n=6, c=1
                               }));
  EXPECT_EQ(exchange.responses, (std::vector{
                                    frame(0x581, {0x60, 0x08, 0x10, 0x00, 0, 0, 0, 0}),
                                    frame(0x581, {0x20, 0, 0, 0, 0, 0, 0, 0}),
                                    frame(0x581, {0x30, 0, 0, 0, 0, 0, 0, 0}),
                                }));
  EXPECT_EQ(dictionary.value(kDeviceName), name);
}

TEST_F(SdoTransferTest, SegmentedReadOfEightBytesFrameByFrame) {
  dictionary.add(kDeviceName, Bytes{'E', 'P', 'O', 'S', '4', ' ', '5', '0'}, Access::read_only, false);
  const Exchange exchange = upload(kDeviceName);
  EXPECT_EQ(completed(exchange).data, (Bytes{'E', 'P', 'O', 'S', '4', ' ', '5', '0'}));
  EXPECT_EQ(exchange.requests, (std::vector{
                                   frame(0x601, {0x40, 0x08, 0x10, 0x00, 0, 0, 0, 0}),
                                   frame(0x601, {0x60, 0, 0, 0, 0, 0, 0, 0}),
                                   frame(0x601, {0x70, 0, 0, 0, 0, 0, 0, 0}),
                               }));
  EXPECT_EQ(exchange.responses, (std::vector{
                                    frame(0x581, {0x41, 0x08, 0x10, 0x00, 0x08, 0x00, 0x00, 0x00}),
                                    frame(0x581, {0x00, 'E', 'P', 'O', 'S', '4', ' ', '5'}),
                                    frame(0x581, {0x1D, '0', 0, 0, 0, 0, 0, 0}),
                                }));
}

class SdoSegmentedSizes : public SdoTransferTest, public ::testing::WithParamInterface<std::size_t> {};

TEST_P(SdoSegmentedSizes, WriteThenReadBack) {
  const std::size_t size = GetParam();
  const Bytes data = pattern(size, static_cast<std::uint8_t>(size));
  const Exchange write = download(kDomain, data);
  (void)completed(write);
  const std::size_t segments = (size + 6) / 7;
  EXPECT_EQ(write.requests.size(), 1 + segments);
  EXPECT_EQ(dictionary.value(kDomain), data);
  for (std::size_t i = 1; i < write.requests.size(); ++i) {  // toggles 0, 1, 0, ...
    const bool toggle = (write.requests[i].payload()[0] & kSdoToggleBit) != 0;
    EXPECT_EQ(toggle, (i - 1) % 2 == 1) << "segment " << i;
    EXPECT_EQ((write.responses[i].payload()[0] & kSdoToggleBit) != 0, toggle) << "the server echoes the toggle";
  }

  const Exchange read = upload(kDomain);
  EXPECT_EQ(completed(read).data, data);
  EXPECT_EQ(read.responses.size(), 1 + segments);
  EXPECT_EQ(read_le<std::uint32_t>(read.responses.front().payload().subspan(4)).value(), size) << "size indicated";
}

INSTANTIATE_TEST_SUITE_P(Sizes, SdoSegmentedSizes, ::testing::Values(5, 7, 8, 14, 15, 50, 300, 4096),
                         [](const auto& info) { return std::to_string(info.param) + "_bytes"; });

TEST_F(SdoTransferTest, FiveAndSevenBytesAreSegmentedAsWell) {
  for (const std::size_t size : {5u, 7u}) {
    const Exchange exchange = download(kDomain, pattern(size));
    EXPECT_EQ(exchange.requests.front().payload()[0], 0x21) << size << " bytes do not fit an expedited frame";
    EXPECT_EQ(exchange.requests.size(), 2u);
    const std::uint8_t last = exchange.requests[1].payload()[0];
    EXPECT_EQ(last, static_cast<std::uint8_t>(((7 - size) << 1) | 1)) << "t=0, n=7-size, c=1";
  }
}

TEST_F(SdoTransferTest, DeviceNameOf300BytesRoundTrips) {
  std::string name;
  while (name.size() < 300) name += "legbench knee drive EPOS4 50/8 CAN ";
  name.resize(300);
  const Bytes bytes(name.begin(), name.end());
  (void)completed(download(kDeviceName, bytes));
  const Exchange read = upload(kDeviceName);
  EXPECT_EQ(std::string(completed(read).data.begin(), completed(read).data.end()), name);
  EXPECT_EQ(read.requests.size(), 1u + 43u);  // 300 = 42 * 7 + 6
}

TEST_F(SdoTransferTest, EmptyDownloadIsOneEmptySegment) {
  const Exchange exchange = download(kDomain, {});
  (void)completed(exchange);
  EXPECT_EQ(exchange.requests, (std::vector{frame(0x601, {0x21, 0x00, 0x21, 0x00, 0, 0, 0, 0}),
                                            frame(0x601, {0x0F, 0, 0, 0, 0, 0, 0, 0})}));
  EXPECT_TRUE(dictionary.value(kDomain).empty());
  EXPECT_TRUE(completed(upload(kDomain)).data.empty());
}

TEST_F(SdoTransferTest, ServerAbortsAReadOfAMissingObject) {
  const Exchange exchange = upload({0x2000, 0x00});
  const SdoAborted& abort = aborted(exchange);
  EXPECT_EQ(abort.code, AbortCode::object_does_not_exist);
  EXPECT_EQ(abort.origin, AbortOrigin::server);
  EXPECT_FALSE(abort.frame.has_value()) << "a server's abort is not answered";
  EXPECT_EQ(exchange.responses.back(), frame(0x581, {0x80, 0x00, 0x20, 0x00, 0x00, 0x00, 0x02, 0x06}));
  EXPECT_FALSE(client.busy());
}

TEST_F(SdoTransferTest, ServerAbortsAMissingSubIndexAndAWriteOnlyRead) {
  EXPECT_EQ(aborted(upload({od::kDeviceType, 0x01})).code, AbortCode::sub_index_does_not_exist);
  EXPECT_EQ(aborted(upload(kPassword)).code, AbortCode::read_of_write_only);
}

TEST_F(SdoTransferTest, ServerAbortsAWriteToAReadOnlyObject) {
  const Exchange exchange = download(kDeviceType, {1, 2, 3, 4});
  EXPECT_EQ(aborted(exchange).code, AbortCode::write_of_read_only);
  EXPECT_EQ(exchange.responses.back(), frame(0x581, {0x80, 0x00, 0x10, 0x00, 0x02, 0x00, 0x01, 0x06}));
  EXPECT_EQ(dictionary.value(kDeviceType), (Bytes{0x92, 0x01, 0x02, 0x00})) << "unchanged";
}

TEST_F(SdoTransferTest, ServerAbortsAWriteOfTheWrongLength) {
  EXPECT_EQ(aborted(download(kProducerHeartbeat, {1, 2, 3, 4})).code, AbortCode::length_too_high);
  EXPECT_EQ(aborted(download(kFollowingErrorWindow, {1, 2})).code, AbortCode::length_too_low);
}

TEST_F(SdoTransferTest, SegmentedWriteToAMissingObjectIsRefusedBeforeAnySegment) {
  const Exchange exchange = download({0x2001, 0x00}, pattern(300));
  EXPECT_EQ(aborted(exchange).code, AbortCode::object_does_not_exist);
  EXPECT_EQ(exchange.requests.size(), 1u) << "only the initiate request went out";
  const Exchange read_only = download(kDeviceType, pattern(20));
  EXPECT_EQ(aborted(read_only).code, AbortCode::write_of_read_only);
  EXPECT_EQ(read_only.requests.size(), 1u);
}

TEST_F(SdoTransferTest, ServerDetectsAWrongToggleInADownload) {
  // The client's third segment goes out with the toggle of the second.
  const Exchange exchange = run_transfer(client, server, client.start_download(kDomain, pattern(50), 0ms).value(),
                                         [](std::size_t i, CanFrame& request) {
                                           if (i == 3) request.mutable_payload()[0] ^= kSdoToggleBit;
                                         });
  const SdoAborted& abort = aborted(exchange);
  EXPECT_EQ(abort.code, AbortCode::toggle_bit_not_alternated);
  EXPECT_EQ(abort.origin, AbortOrigin::server);
  EXPECT_EQ(exchange.responses.back(), frame(0x581, {0x80, 0x00, 0x21, 0x00, 0x00, 0x00, 0x03, 0x05}));
  EXPECT_TRUE(dictionary.value(kDomain).empty()) << "nothing written";
  EXPECT_FALSE(server.busy());
  EXPECT_EQ(server.last_abort(), AbortCode::toggle_bit_not_alternated);
}

TEST_F(SdoTransferTest, ServerDetectsAWrongToggleInAnUpload) {
  dictionary.add(kDomain, pattern(50), Access::read_write, false);
  const Exchange exchange =
      run_transfer(client, server, client.start_upload(kDomain, 0ms).value(), [](std::size_t i, CanFrame& request) {
        if (i == 2) request.mutable_payload()[0] ^= kSdoToggleBit;
      });
  EXPECT_EQ(aborted(exchange).code, AbortCode::toggle_bit_not_alternated);
  EXPECT_EQ(aborted(exchange).origin, AbortOrigin::server);
}

TEST_F(SdoTransferTest, ClientDetectsAWrongToggleInAnUpload) {
  dictionary.add(kDomain, pattern(50), Access::read_write, false);
  const Exchange exchange = run_transfer(client, server, client.start_upload(kDomain, 0ms).value(), {},
                                         [](std::size_t i, CanFrame& response) {
                                           if (i == 2) response.mutable_payload()[0] ^= kSdoToggleBit;
                                         });
  const SdoAborted& abort = aborted(exchange);
  EXPECT_EQ(abort.code, AbortCode::toggle_bit_not_alternated);
  EXPECT_EQ(abort.origin, AbortOrigin::client);
  ASSERT_TRUE(abort.frame.has_value());
  EXPECT_EQ(*abort.frame, frame(0x601, {0x80, 0x00, 0x21, 0x00, 0x00, 0x00, 0x03, 0x05}));
  EXPECT_FALSE(server.busy()) << "the server took the client's abort";
  EXPECT_FALSE(client.busy());
}

TEST_F(SdoTransferTest, ClientDetectsAWrongToggleInADownload) {
  const Exchange exchange = run_transfer(client, server, client.start_download(kDomain, pattern(50), 0ms).value(), {},
                                         [](std::size_t i, CanFrame& response) {
                                           if (i == 1) response.mutable_payload()[0] ^= kSdoToggleBit;
                                         });
  EXPECT_EQ(aborted(exchange).code, AbortCode::toggle_bit_not_alternated);
  EXPECT_EQ(aborted(exchange).origin, AbortOrigin::client);
  EXPECT_FALSE(server.busy());
}

TEST_F(SdoTransferTest, TransfersContinueAfterAnAbort) {
  EXPECT_EQ(aborted(upload({0x2000, 0})).code, AbortCode::object_does_not_exist);
  EXPECT_EQ(completed(upload(kModesOfOperation)).data, (Bytes{0x08}));
  EXPECT_EQ(completed(download(kDomain, pattern(20))).object, kDomain);
}

TEST_F(SdoTransferTest, LargeTransfersRespectTheConfiguredLimits) {
  SdoServer small_server{kNode, dictionary, {.timeout = 1s, .max_download_size = 100}};
  const Exchange write = run_transfer(client, small_server, client.start_download(kDomain, pattern(101), 0ms).value());
  EXPECT_EQ(aborted(write).code, AbortCode::out_of_memory);
  dictionary.add(kDomain, pattern(101), Access::read_write, false);
  SdoClient small_client{kNode, {.timeout = 1s, .max_upload_size = 100}};
  const Exchange read = run_transfer(small_client, server, small_client.start_upload(kDomain, 0ms).value());
  EXPECT_EQ(aborted(read).code, AbortCode::out_of_memory);
  EXPECT_EQ(aborted(read).origin, AbortOrigin::client);
}

}  // namespace
}  // namespace legbench::canopen
