// SDO frames (CiA 301 7.2.4.3): golden bytes for every message, round trips of random messages,
// and what does not decode.

#include <legbench/drivers/canopen/sdo.h>

#include <gtest/gtest.h>

#include <random>

#include "canopen_test_support.h"

namespace legbench::canopen {
namespace {

using testing::bytes_of;
using testing::frame;
using Bytes = std::vector<std::uint8_t>;

constexpr ObjectAddress kProfileAcceleration{0x6083, 0x00};
constexpr ObjectAddress kFollowingErrorWindow{0x6065, 0x00};
constexpr ObjectAddress kDeviceName{od::kManufacturerDeviceName, 0x00};

Bytes encoded(const SdoRequest& request) { return bytes_of(encode_sdo(request)); }
Bytes encoded(const SdoResponse& response) { return bytes_of(encode_sdo(response)); }

TEST(SdoFrames, ExpeditedDownloadOfAnUnsigned32) {
  // write 1000 (0x3E8) to 6065h:00 on node 1
  const SdoRequest request =
      SdoInitiateDownloadRequest{kFollowingErrorWindow, SdoExpedited{SdoExpeditedData{0xE8, 0x03, 0x00, 0x00}}};
  EXPECT_EQ(encode_sdo_request(1, request), frame(0x601, {0x23, 0x65, 0x60, 0x00, 0xE8, 0x03, 0x00, 0x00}));
  // and the server's confirmation
  EXPECT_EQ(encode_sdo_response(1, SdoInitiateDownloadResponse{kFollowingErrorWindow}),
            frame(0x581, {0x60, 0x65, 0x60, 0x00, 0x00, 0x00, 0x00, 0x00}));
}

TEST(SdoFrames, ExpeditedDownloadSizesSetN) {
  const auto initiate = [](SdoExpeditedData data) {
    return encoded(SdoRequest{SdoInitiateDownloadRequest{kProfileAcceleration, SdoExpedited{data}}});
  };
  EXPECT_EQ(initiate({0x11}), (Bytes{0x2F, 0x83, 0x60, 0x00, 0x11, 0, 0, 0}));                    // n = 3
  EXPECT_EQ(initiate({0x11, 0x22}), (Bytes{0x2B, 0x83, 0x60, 0x00, 0x11, 0x22, 0, 0}));           // n = 2
  EXPECT_EQ(initiate({0x11, 0x22, 0x33}), (Bytes{0x27, 0x83, 0x60, 0x00, 0x11, 0x22, 0x33, 0}));  // n = 1
  EXPECT_EQ(encoded(SdoRequest{
                SdoInitiateDownloadRequest{kProfileAcceleration, SdoExpedited{SdoExpeditedData{1, 2, 3, 4}, false}}}),
            (Bytes{0x22, 0x83, 0x60, 0x00, 1, 2, 3, 4}))
      << "e=1, s=0: size not indicated";
  EXPECT_THROW((void)encoded(SdoRequest{SdoInitiateDownloadRequest{kProfileAcceleration, SdoExpedited{}}}),
               std::invalid_argument);
}

TEST(SdoFrames, ExpeditedUploadResponses) {
  const auto response = [](SdoExpeditedData data) {
    return encoded(SdoResponse{SdoInitiateUploadResponse{kProfileAcceleration, SdoExpedited{data}}});
  };
  EXPECT_EQ(response({1, 2, 3, 4}), (Bytes{0x43, 0x83, 0x60, 0x00, 1, 2, 3, 4}));
  EXPECT_EQ(response({1, 2, 3}), (Bytes{0x47, 0x83, 0x60, 0x00, 1, 2, 3, 0}));
  EXPECT_EQ(response({1, 2}), (Bytes{0x4B, 0x83, 0x60, 0x00, 1, 2, 0, 0}));
  EXPECT_EQ(response({1}), (Bytes{0x4F, 0x83, 0x60, 0x00, 1, 0, 0, 0}));
  EXPECT_EQ(encode_sdo_request(3, SdoInitiateUploadRequest{kProfileAcceleration}),
            frame(0x603, {0x40, 0x83, 0x60, 0x00, 0, 0, 0, 0}));
}

TEST(SdoFrames, SegmentedDownload) {
  // 10 bytes to 1008h:00: initiate with size, then 7 + 3 bytes
  EXPECT_EQ(encoded(SdoRequest{SdoInitiateDownloadRequest{kDeviceName, SdoSegmented{10}}}),
            (Bytes{0x21, 0x08, 0x10, 0x00, 0x0A, 0x00, 0x00, 0x00}));
  EXPECT_EQ(encoded(SdoRequest{SdoInitiateDownloadRequest{kDeviceName, SdoSegmented{}}}),
            (Bytes{0x20, 0x08, 0x10, 0x00, 0, 0, 0, 0}))
      << "size not indicated";
  EXPECT_EQ(encoded(SdoRequest{SdoDownloadSegmentRequest{false, SdoSegmentData{1, 2, 3, 4, 5, 6, 7}, false}}),
            (Bytes{0x00, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(encoded(SdoRequest{SdoDownloadSegmentRequest{true, SdoSegmentData{8, 9, 10}, true}}),
            (Bytes{0x19, 8, 9, 10, 0, 0, 0, 0}))
      << "t=1, n=4, c=1";
  EXPECT_EQ(encoded(SdoRequest{SdoDownloadSegmentRequest{false, SdoSegmentData{}, true}}),
            (Bytes{0x0F, 0, 0, 0, 0, 0, 0, 0}))
      << "empty last segment: n=7, c=1";
  EXPECT_EQ(encoded(SdoResponse{SdoDownloadSegmentResponse{false}}), (Bytes{0x20, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(encoded(SdoResponse{SdoDownloadSegmentResponse{true}}), (Bytes{0x30, 0, 0, 0, 0, 0, 0, 0}));
}

TEST(SdoFrames, SegmentedUpload) {
  EXPECT_EQ(encoded(SdoResponse{SdoInitiateUploadResponse{kDeviceName, SdoSegmented{300}}}),
            (Bytes{0x41, 0x08, 0x10, 0x00, 0x2C, 0x01, 0x00, 0x00}));
  EXPECT_EQ(encoded(SdoRequest{SdoUploadSegmentRequest{false}}), (Bytes{0x60, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(encoded(SdoRequest{SdoUploadSegmentRequest{true}}), (Bytes{0x70, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(
      encoded(SdoResponse{SdoUploadSegmentResponse{false, SdoSegmentData{'E', 'P', 'O', 'S', '4', ' ', 'M'}, false}}),
      (Bytes{0x00, 'E', 'P', 'O', 'S', '4', ' ', 'M'}));
  EXPECT_EQ(encoded(SdoResponse{SdoUploadSegmentResponse{true, SdoSegmentData{'o', 'd'}, true}}),
            (Bytes{0x1B, 'o', 'd', 0, 0, 0, 0, 0}))
      << "t=1, n=5, c=1";
}

TEST(SdoFrames, Abort) {
  EXPECT_EQ(encode_sdo_response(1, SdoAbort{{0x2000, 0x01}, AbortCode::object_does_not_exist}),
            frame(0x581, {0x80, 0x00, 0x20, 0x01, 0x00, 0x00, 0x02, 0x06}));
  EXPECT_EQ(encode_sdo_request(1, SdoAbort{kDeviceName, AbortCode::protocol_timed_out}),
            frame(0x601, {0x80, 0x08, 0x10, 0x00, 0x00, 0x00, 0x04, 0x05}));
}

TEST(SdoFrames, DecodeGoldenFrames) {
  const auto request = decode_sdo_request(1, frame(0x601, {0x23, 0x65, 0x60, 0x00, 0xE8, 0x03, 0x00, 0x00}));
  ASSERT_TRUE(request.has_value());
  const auto& initiate = std::get<SdoInitiateDownloadRequest>(*request);
  EXPECT_EQ(initiate.object, kFollowingErrorWindow);
  EXPECT_EQ(std::get<SdoExpedited>(initiate.payload).data, (SdoExpeditedData{0xE8, 0x03, 0x00, 0x00}));

  const auto unsized = decode_sdo_response(bytes_of(frame(0x581, {0x42, 0x83, 0x60, 0x00, 1, 2, 3, 4}).payload()));
  ASSERT_TRUE(unsized.has_value());
  const auto& expedited = std::get<SdoExpedited>(std::get<SdoInitiateUploadResponse>(*unsized).payload);
  EXPECT_FALSE(expedited.size_indicated);
  EXPECT_EQ(expedited.data.size(), 4u) << "e=1, s=0: the 4 bytes, n ignored";

  const auto abort = decode_sdo_response(1, frame(0x581, {0x80, 0x00, 0x20, 0x01, 0x00, 0x00, 0x02, 0x06}));
  EXPECT_EQ(std::get<SdoAbort>(abort.value()), (SdoAbort{{0x2000, 0x01}, AbortCode::object_does_not_exist}));
}

TEST(SdoFrames, ReservedBitsAreIgnored) {
  // download segment response with reserved bits 3..0 set, initiate request with x (bit 4) set
  const auto response = decode_sdo_response(Bytes{0x3F, 1, 2, 3, 4, 5, 6, 7});
  EXPECT_EQ(std::get<SdoDownloadSegmentResponse>(response.value()), (SdoDownloadSegmentResponse{true}));
  const auto request = decode_sdo_request(Bytes{0x33, 0x65, 0x60, 0x00, 1, 2, 3, 4});
  EXPECT_EQ(std::get<SdoExpedited>(std::get<SdoInitiateDownloadRequest>(request.value()).payload).data.size(), 4u);
}

TEST(SdoFrames, WhatDoesNotDecode) {
  EXPECT_EQ(decode_sdo_request(Bytes{0x23, 0x65, 0x60, 0x00, 1, 2, 3}).error(), DecodeError::wrong_length);
  EXPECT_EQ(decode_sdo_response(Bytes{}).error(), DecodeError::wrong_length);
  for (const std::uint8_t command : {0xA0, 0xC0, 0xE0, 0xFF}) {  // block upload, block download, 7
    EXPECT_EQ(decode_sdo_request(Bytes{command, 0, 0, 0, 0, 0, 0, 0}).error(), DecodeError::unknown_command);
    EXPECT_EQ(decode_sdo_response(Bytes{command, 0, 0, 0, 0, 0, 0, 0}).error(), DecodeError::unknown_command);
  }
  EXPECT_EQ(decode_sdo_request(1, frame(0x602, {0x40, 0, 0, 0, 0, 0, 0, 0})).error(), DecodeError::wrong_cob_id);
  EXPECT_EQ(decode_sdo_request(1, frame(0x581, {0x40, 0, 0, 0, 0, 0, 0, 0})).error(), DecodeError::wrong_cob_id);
  EXPECT_EQ(decode_sdo_request(1, CanFrame::remote(0x601, IdFormat::standard, 8)).error(),
            DecodeError::wrong_frame_kind);
  EXPECT_EQ(decode_sdo_response(1, CanFrame::fd(0x581, IdFormat::standard, {0x60, 0, 0, 0, 0, 0, 0, 0})).error(),
            DecodeError::wrong_frame_kind);
  EXPECT_EQ(sdo_multiplexer(Bytes{0x40, 0x08, 0x10}), std::nullopt);
  EXPECT_EQ(sdo_multiplexer(Bytes{0x40, 0x08, 0x10, 0x02}), (ObjectAddress{0x1008, 0x02}));
}

// Random messages of every kind survive encode -> decode unchanged.
class SdoRandomMessages {
 public:
  explicit SdoRandomMessages(unsigned seed) : random_(seed) {}

  ObjectAddress object() { return {static_cast<std::uint16_t>(byte() << 8 | byte()), byte()}; }
  bool flag() { return (byte() & 1) != 0; }
  std::uint8_t byte() { return static_cast<std::uint8_t>(bytes_(random_)); }
  template <std::size_t N>
  BoundedBytes<N> data(std::size_t min_size) {
    std::uniform_int_distribution<std::size_t> size(min_size, N);
    BoundedBytes<N> data;
    for (std::size_t n = size(random_); n > 0; --n) data.push_back(byte());
    return data;
  }
  SdoInitiatePayload payload() {
    if (flag()) {
      SdoExpedited expedited{data<4>(1), true};
      if (expedited.data.size() == 4 && flag()) expedited.size_indicated = false;
      return expedited;
    }
    return SdoSegmented{flag() ? std::optional<std::uint32_t>(std::uniform_int_distribution<std::uint32_t>()(random_))
                               : std::nullopt};
  }
  AbortCode code() { return static_cast<AbortCode>(std::uniform_int_distribution<std::uint32_t>()(random_)); }

  SdoRequest request() {
    switch (byte() % 5) {
      case 0: return SdoInitiateDownloadRequest{object(), payload()};
      case 1: return SdoDownloadSegmentRequest{flag(), data<7>(0), flag()};
      case 2: return SdoInitiateUploadRequest{object()};
      case 3: return SdoUploadSegmentRequest{flag()};
      default: return SdoAbort{object(), code()};
    }
  }
  SdoResponse response() {
    switch (byte() % 5) {
      case 0: return SdoInitiateDownloadResponse{object()};
      case 1: return SdoDownloadSegmentResponse{flag()};
      case 2: return SdoInitiateUploadResponse{object(), payload()};
      case 3: return SdoUploadSegmentResponse{flag(), data<7>(0), flag()};
      default: return SdoAbort{object(), code()};
    }
  }

 private:
  std::mt19937 random_;
  std::uniform_int_distribution<int> bytes_{0, 255};
};

TEST(SdoFrames, RandomMessagesRoundTrip) {
  SdoRandomMessages messages(7240);
  for (int i = 0; i < 20000; ++i) {
    const SdoRequest request = messages.request();
    const CanFrame request_frame = encode_sdo_request(5, request);
    ASSERT_EQ(request_frame.length(), 8u);
    EXPECT_EQ(decode_sdo_request(5, request_frame).value(), request) << request_frame;
    const SdoResponse response = messages.response();
    const CanFrame response_frame = encode_sdo_response(5, response);
    ASSERT_EQ(response_frame.length(), 8u);
    EXPECT_EQ(decode_sdo_response(5, response_frame).value(), response) << response_frame;
  }
}

}  // namespace
}  // namespace legbench::canopen
