// EMCY: golden frames, round trips, malformed frames, and a name for every error code.

#include <legbench/drivers/canopen/emcy.h>

#include <gtest/gtest.h>

#include <random>

#include "canopen_test_support.h"

namespace legbench::canopen {
namespace {

using testing::frame;

TEST(Emcy, GoldenFollowingErrorFromNode2) {
  const EmcyMessage message{2,
                            emcy_code::kFollowingError,
                            kErrorRegisterGeneric | kErrorRegisterDeviceProfile,
                            {0x01, 0x02, 0x03, 0x04, 0x05}};
  EXPECT_EQ(encode_emcy(message), frame(0x082, {0x11, 0x86, 0x21, 0x01, 0x02, 0x03, 0x04, 0x05}));
  EXPECT_EQ(decode_emcy(frame(0x082, {0x11, 0x86, 0x21, 0x01, 0x02, 0x03, 0x04, 0x05})).value(), message);
}

TEST(Emcy, GoldenErrorReset) {
  const EmcyMessage reset{127};
  EXPECT_EQ(encode_emcy(reset), frame(0x0FF, {0, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_TRUE(decode_emcy(encode_emcy(reset)).value().is_error_reset());
}

TEST(Emcy, RandomMessagesRoundTrip) {
  std::mt19937 random(1014);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<unsigned> node(1, 127);
  for (int i = 0; i < 5000; ++i) {
    EmcyMessage message{*NodeId::from(node(random))};
    message.error_code = static_cast<std::uint16_t>(byte(random) << 8 | byte(random));
    message.error_register = static_cast<std::uint8_t>(byte(random));
    for (auto& b : message.manufacturer) b = static_cast<std::uint8_t>(byte(random));
    const CanFrame encoded = encode_emcy(message);
    ASSERT_EQ(encoded.length(), 8u);
    EXPECT_EQ(encoded.id(), 0x080u + message.node.value());
    EXPECT_EQ(decode_emcy(encoded).value(), message);
  }
}

TEST(Emcy, MalformedFramesAreReported) {
  EXPECT_EQ(decode_emcy(frame(0x082, {0x11, 0x86, 0x21})).error(), DecodeError::wrong_length);
  EXPECT_EQ(decode_emcy(frame(0x080, {0, 0, 0, 0, 0, 0, 0, 0})).error(), DecodeError::wrong_cob_id);  // SYNC
  EXPECT_EQ(decode_emcy(frame(0x182, {0, 0, 0, 0, 0, 0, 0, 0})).error(), DecodeError::wrong_cob_id);
  EXPECT_EQ(decode_emcy(CanFrame::remote(0x082, IdFormat::standard, 8)).error(), DecodeError::wrong_frame_kind);
  EXPECT_EQ(decode_emcy(CanFrame::data(0x082, IdFormat::extended, {0, 0, 0, 0, 0, 0, 0, 0})).error(),
            DecodeError::wrong_frame_kind);
}

TEST(EmcyCodeName, NamedCodes) {
  EXPECT_EQ(emcy_code_name(0x0000), "error reset or no error");
  EXPECT_EQ(emcy_code_name(0x8611), "following error");
  EXPECT_EQ(emcy_code_name(0x8130), "life guard error or heartbeat error");
  EXPECT_EQ(emcy_code_name(0x8250), "RPDO timeout");
  EXPECT_EQ(emcy_code_name(0x8120), "CAN in error passive mode");
  EXPECT_EQ(emcy_code_name(0x81FD), "CAN bus off (vendor specific: Maxon EPOS4)");
  EXPECT_EQ(emcy_code_name(0x2310), "continuous over-current");
  EXPECT_EQ(emcy_code_name(0x4210), "excess temperature device");
  EXPECT_EQ(emcy_code_name(0x3210), "DC link over-voltage");
  EXPECT_EQ(emcy_code_name(0x3220), "DC link under-voltage");
  EXPECT_EQ(emcy_code_name(0x8210), "PDO not processed due to length error");
  EXPECT_EQ(emcy_code_name(0x1000), "generic error");
}

TEST(EmcyCodeName, FallsBackToTheClass) {
  EXPECT_EQ(emcy_code_name(0x1234), "generic error");
  EXPECT_EQ(emcy_code_name(0x2000), "current");
  EXPECT_EQ(emcy_code_name(0x2345), "current, device output side");
  EXPECT_EQ(emcy_code_name(0x3012), "voltage");
  EXPECT_EQ(emcy_code_name(0x4321), "temperature");
  EXPECT_EQ(emcy_code_name(0x4201), "device temperature");
  EXPECT_EQ(emcy_code_name(0x5123), "device hardware");
  EXPECT_EQ(emcy_code_name(0x6100), "internal software");
  EXPECT_EQ(emcy_code_name(0x6400), "device software");
  EXPECT_EQ(emcy_code_name(0x7001), "additional modules");
  EXPECT_EQ(emcy_code_name(0x8F00), "monitoring / communication");
  EXPECT_EQ(emcy_code_name(0x8111), "communication");
  EXPECT_EQ(emcy_code_name(0x8299), "protocol error");
  EXPECT_EQ(emcy_code_name(0x9000), "external error");
  EXPECT_EQ(emcy_code_name(0xFF42), "device specific");
  EXPECT_EQ(emcy_code_name(0xF001), "additional functions");
  EXPECT_EQ(emcy_code_name(0xA000), "unassigned error code class");
}

TEST(EmcyCodeName, EveryCodeHasAName) {
  for (unsigned code = 0; code <= 0xFFFF; ++code) {
    EXPECT_FALSE(emcy_code_name(static_cast<std::uint16_t>(code)).empty()) << code;
  }
}

TEST(Emcy, Describe) {
  EXPECT_EQ(describe_error_register(0), "none");
  EXPECT_EQ(describe_error_register(kErrorRegisterGeneric | kErrorRegisterCurrent), "generic, current");
  EXPECT_EQ(describe_error_register(0xFF),
            "generic, current, voltage, temperature, communication, device profile, reserved bit 6, manufacturer");
  const EmcyMessage message{2,
                            emcy_code::kFollowingError,
                            kErrorRegisterGeneric | kErrorRegisterDeviceProfile,
                            {0x01, 0x02, 0x03, 0x04, 0x05}};
  EXPECT_EQ(describe(message),
            "EMCY node 2: 0x8611 following error, error register 0x21 (generic, device profile), "
            "manufacturer 01 02 03 04 05");
}

}  // namespace
}  // namespace legbench::canopen
