// CanFrame against the kernel's own structures: golden bytes of struct can_frame / canfd_frame for
// every kind of frame, byte-identical round trips of random frames, and every invalid input refused
// with a message that names the rule and the value.

#include <legbench/drivers/can/can_frame.h>

#include <bit>
#include <cstring>
#include <string>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace legbench::can {
namespace {

template <typename Raw>
std::vector<std::uint8_t> bytes_of(const Raw& raw) {
  std::vector<std::uint8_t> bytes(sizeof raw);
  std::memcpy(bytes.data(), &raw, sizeof raw);
  return bytes;
}

template <typename Raw>
Raw raw_from(const std::vector<std::uint8_t>& bytes) {
  Raw raw;
  EXPECT_EQ(bytes.size(), sizeof raw);
  std::memcpy(&raw, bytes.data(), sizeof raw);
  return raw;
}

std::vector<std::uint8_t> padded(std::vector<std::uint8_t> bytes, std::size_t size) {
  bytes.resize(size, 0);
  return bytes;
}

// Golden bytes are little-endian (the can_id is native byte order); every target of this project is.
static_assert(std::endian::native == std::endian::little);

TEST(CanFrame, StandardDataFrameIsTheKernelStructByteForByte) {
  const CanFrame frame = CanFrame::data(0x123, IdFormat::standard, {0xDE, 0xAD, 0xBE, 0xEF});
  const std::vector<std::uint8_t> golden = {0x23, 0x01, 0x00, 0x00, 0x04, 0x00, 0x00, 0x00,
                                            0xDE, 0xAD, 0xBE, 0xEF, 0x00, 0x00, 0x00, 0x00};
  EXPECT_EQ(bytes_of(frame.to_can_frame()), golden);
  EXPECT_EQ(CanFrame::from_can_frame(raw_from<can_frame>(golden)), frame);
}

TEST(CanFrame, ExtendedDataFrameCarriesTheEffFlag) {
  const CanFrame frame = CanFrame::data(0x12345678, IdFormat::extended, {0x01});
  const std::vector<std::uint8_t> golden = {0x78, 0x56, 0x34, 0x92, 0x01, 0x00, 0x00, 0x00,
                                            0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};
  EXPECT_EQ(bytes_of(frame.to_can_frame()), golden);
  EXPECT_EQ(CanFrame::from_can_frame(raw_from<can_frame>(golden)), frame);
}

TEST(CanFrame, RemoteFrameCarriesTheRequestedLengthAndNoData) {
  const CanFrame frame = CanFrame::remote(0x123, IdFormat::standard, 5);
  const std::vector<std::uint8_t> golden = {0x23, 0x01, 0x00, 0x40, 0x05, 0x00, 0x00, 0x00,
                                            0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};
  EXPECT_EQ(bytes_of(frame.to_can_frame()), golden);
  EXPECT_EQ(frame.length(), 5U);
  EXPECT_TRUE(frame.payload().empty());
  EXPECT_EQ(CanFrame::from_can_frame(raw_from<can_frame>(golden)), frame);
}

TEST(CanFrame, Len8DlcIsKeptForEightByteFrames) {
  CanFrame frame = CanFrame::data(0x7FF, IdFormat::standard, {1, 2, 3, 4, 5, 6, 7, 8});
  frame.set_len8_dlc(0xE);
  const std::vector<std::uint8_t> golden = {0xFF, 0x07, 0x00, 0x00, 0x08, 0x00, 0x00, 0x0E,
                                            0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08};
  EXPECT_EQ(bytes_of(frame.to_can_frame()), golden);
  EXPECT_EQ(CanFrame::from_can_frame(raw_from<can_frame>(golden)), frame);
}

TEST(CanFrame, ErrorFrameIsErrFlagAndClassesWithEightDetailBytes) {
  ErrorDetails details;
  details.controller_status = CAN_ERR_CRTL_TX_PASSIVE;
  details.tx_error_count = 130;
  details.rx_error_count = 7;
  const CanFrame frame = CanFrame::error(ErrorClass::controller | ErrorClass::error_counters, details);
  const std::vector<std::uint8_t> golden = {0x04, 0x02, 0x00, 0x20, 0x08, 0x00, 0x00, 0x00,
                                            0x00, 0x20, 0x00, 0x00, 0x00, 0x00, 130,  7};
  EXPECT_EQ(bytes_of(frame.to_can_frame()), golden);
  const CanFrame decoded = CanFrame::from_can_frame(raw_from<can_frame>(golden));
  EXPECT_EQ(decoded, frame);
  EXPECT_TRUE(decoded.is_error());
  EXPECT_TRUE(decoded.error_classes().contains(ErrorClass::controller));
  EXPECT_TRUE(decoded.error_classes().contains(ErrorClass::error_counters));
  EXPECT_FALSE(decoded.error_classes().contains(ErrorClass::bus_off));
  EXPECT_EQ(decoded.error_details(), details);
}

TEST(CanFrame, ErrorFrameKeepsTheReservedByteVerbatim) {
  std::vector<std::uint8_t> golden = {0x40, 0x00, 0x00, 0x20, 0x08, 0x00, 0x00, 0x00,
                                      0x00, 0x00, 0x00, 0x00, 0x00, 0x5A, 0x00, 0x00};
  const CanFrame frame = CanFrame::from_can_frame(raw_from<can_frame>(golden));
  EXPECT_EQ(frame.error_classes(), ErrorClasses(ErrorClass::bus_off));
  EXPECT_EQ(bytes_of(frame.to_can_frame()), golden);
}

TEST(CanFrame, FdFrameIsACanfdFrameWithFdfAndItsFlags) {
  const std::vector<std::uint8_t> data = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
  const CanFrame frame = CanFrame::fd(0x123, IdFormat::standard, data, {.bit_rate_switch = true});
  std::vector<std::uint8_t> golden = {0x23, 0x01, 0x00, 0x00, 0x0C, CANFD_FDF | CANFD_BRS, 0x00, 0x00};
  golden.insert(golden.end(), data.begin(), data.end());
  golden = padded(golden, CANFD_MTU);
  EXPECT_EQ(bytes_of(frame.to_canfd_frame()), golden);
  EXPECT_EQ(CanFrame::from_canfd_frame(raw_from<canfd_frame>(golden)), frame);
  EXPECT_EQ(frame.wire_size(), 72U);
}

TEST(CanFrame, FdFrameFromAnOlderKernelWithoutFdfIsTheSameFrame) {
  // Kernels before CAN XL (6.2) leave CANFD_FDF clear; the frame is the same, and goes out with it.
  canfd_frame raw{};
  raw.can_id = 0x321;
  raw.len = 2;
  raw.flags = CANFD_ESI;
  raw.data[0] = 0xAA;
  raw.data[1] = 0x55;
  const CanFrame frame = CanFrame::from_canfd_frame(raw);
  EXPECT_EQ(frame, CanFrame::fd(0x321, IdFormat::standard, {0xAA, 0x55}, {.error_state_indicator = true}));
  EXPECT_EQ(frame.to_canfd_frame().flags, CANFD_ESI | CANFD_FDF);
}

TEST(CanFrame, WireEncodingIsTheStructAndDecodesBySize) {
  const CanFrame classic = CanFrame::data(0x42, IdFormat::standard, {7});
  const CanFrame fd = CanFrame::fd(0x42, IdFormat::extended, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16});
  for (const CanFrame& frame : {classic, fd}) {
    std::array<std::byte, kFdWireSize> packet{};
    const std::size_t size = frame.encode(packet);
    EXPECT_EQ(size, frame.wire_size());
    EXPECT_EQ(CanFrame::decode(std::span<const std::byte>(packet.data(), size)), frame);
  }
  std::array<std::byte, 17> odd{};
  EXPECT_THROW(CanFrame::decode(odd), FrameError);
  EXPECT_FALSE(CanFrame::try_decode(odd).has_value());
}

TEST(CanFrame, RandomFramesRoundTripByteIdentically) {
  std::mt19937_64 random(20240611);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> kind(0, 3);
  constexpr std::array<std::size_t, 16> kFdLengths{0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  for (int i = 0; i < 2000; ++i) {
    const IdFormat format = random() % 2 ? IdFormat::extended : IdFormat::standard;
    const std::uint32_t id =
        static_cast<std::uint32_t>(random()) & (format == IdFormat::extended ? kExtendedIdMask : kStandardIdMask);
    std::vector<std::uint8_t> data(64);
    for (auto& b : data) b = static_cast<std::uint8_t>(byte(random));
    CanFrame frame;
    switch (kind(random)) {
      case 0: {
        const std::size_t length = random() % 9;
        frame = CanFrame::data(id, format, std::span(data.data(), length));
        if (length == 8 && random() % 2) frame.set_len8_dlc(static_cast<std::uint8_t>(9 + random() % 7));
        break;
      }
      case 1: frame = CanFrame::remote(id, format, random() % 9); break;
      case 2:
        frame = CanFrame::fd(id, format, std::span(data.data(), kFdLengths[random() % kFdLengths.size()]),
                             {.bit_rate_switch = random() % 2 == 0, .error_state_indicator = random() % 2 == 0});
        break;
      default: frame = CanFrame::error_from_bytes(ErrorClasses::from_bits(static_cast<std::uint32_t>(random())),
                                                  std::span(data.data(), 8));
    }
    SCOPED_TRACE(::testing::Message() << "frame " << i << ": " << frame);
    if (frame.is_fd()) {
      const canfd_frame raw = frame.to_canfd_frame();
      const CanFrame back = CanFrame::from_canfd_frame(raw);
      EXPECT_EQ(back, frame);
      EXPECT_EQ(bytes_of(back.to_canfd_frame()), bytes_of(raw));
    } else {
      const can_frame raw = frame.to_can_frame();
      const CanFrame back = CanFrame::from_can_frame(raw);
      EXPECT_EQ(back, frame);
      EXPECT_EQ(bytes_of(back.to_can_frame()), bytes_of(raw));
    }
  }
}

TEST(CanFrame, ValidFdLengthsAreExactlyTheDlcLengths) {
  std::vector<std::size_t> valid;
  for (std::size_t length = 0; length <= 70; ++length) {
    if (is_valid_fd_length(length)) valid.push_back(length);
  }
  EXPECT_EQ(valid, (std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64}));
  EXPECT_EQ(length_to_dlc(9), 9);
  EXPECT_EQ(length_to_dlc(12), 9);
  EXPECT_EQ(length_to_dlc(13), 10);
  EXPECT_EQ(length_to_dlc(64), 15);
  EXPECT_EQ(dlc_to_length(15), 64U);
  EXPECT_THROW(length_to_dlc(65), FrameError);
}

// Runs `make` and expects a FrameError whose message contains every one of `parts`.
template <typename Make>
void expect_frame_error(Make make, std::initializer_list<const char*> parts) {
  try {
    make();
    ADD_FAILURE() << "no FrameError";
  } catch (const FrameError& error) {
    for (const char* part : parts) {
      EXPECT_NE(std::string(error.what()).find(part), std::string::npos)
          << "'" << part << "' not in: " << error.what();
    }
  }
}

TEST(CanFrame, InvalidLengthsAreRejectedNamingTheRuleAndTheValue) {
  const std::vector<std::uint8_t> nine(9);
  const std::vector<std::uint8_t> thirteen(13);
  expect_frame_error([&] { CanFrame::data(1, IdFormat::standard, nine); }, {"at most 8", "got 9"});
  expect_frame_error([&] { CanFrame::remote(1, IdFormat::standard, 9); }, {"at most 8", "got 9"});
  expect_frame_error([&] { CanFrame::fd(1, IdFormat::standard, nine); }, {"0-8, 12, 16", "got 9"});
  expect_frame_error([&] { CanFrame::fd(1, IdFormat::standard, thirteen); }, {"got 13"});

  can_frame classic{};
  classic.can_id = 0x123;
  classic.len = 9;
  expect_frame_error([&] { CanFrame::from_can_frame(classic); }, {"at most 8", "got 9"});
  EXPECT_FALSE(CanFrame::try_from_can_frame(classic).has_value());

  canfd_frame fd{};
  fd.can_id = 0x123;
  fd.len = 10;
  expect_frame_error([&] { CanFrame::from_canfd_frame(fd); }, {"0-8, 12, 16", "got 10"});
  fd.len = 65;
  EXPECT_FALSE(CanFrame::try_from_canfd_frame(fd).has_value());
}

TEST(CanFrame, InvalidIdentifiersAndFlagCombinationsAreRejected) {
  expect_frame_error([] { CanFrame::data(0x800, IdFormat::standard, {}); }, {"0x7FF", "got 0x800"});
  expect_frame_error([] { CanFrame::data(0x20000000, IdFormat::extended, {}); }, {"0x1FFFFFFF", "got 0x20000000"});

  can_frame stray{};
  stray.can_id = 0x1000;  // a standard frame with bits above the 11 identifier bits
  expect_frame_error([&] { CanFrame::from_can_frame(stray); }, {"0x7FF", "got 0x1000"});

  can_frame error_with_eff{};
  error_with_eff.can_id = CAN_ERR_FLAG | CAN_EFF_FLAG | CAN_ERR_BUSOFF;
  error_with_eff.len = 8;
  expect_frame_error([&] { CanFrame::from_can_frame(error_with_eff); }, {"error frame"});

  canfd_frame fd_remote{};
  fd_remote.can_id = 0x123 | CAN_RTR_FLAG;
  expect_frame_error([&] { CanFrame::from_canfd_frame(fd_remote); }, {"no remote frames"});

  canfd_frame fd_unknown_flags{};
  fd_unknown_flags.can_id = 0x123;
  fd_unknown_flags.flags = 0x80;
  expect_frame_error([&] { CanFrame::from_canfd_frame(fd_unknown_flags); }, {"unknown CAN FD flags", "0x80"});

  can_frame bad_len8{};
  bad_len8.can_id = 0x123;
  bad_len8.len = 7;
  bad_len8.len8_dlc = 9;
  expect_frame_error([&] { CanFrame::from_can_frame(bad_len8); }, {"8-byte", "got 7"});

  CanFrame short_frame = CanFrame::data(1, IdFormat::standard, {1, 2});
  EXPECT_THROW(short_frame.set_len8_dlc(9), FrameError);
  CanFrame full = CanFrame::data(1, IdFormat::standard, {1, 2, 3, 4, 5, 6, 7, 8});
  expect_frame_error([&] { full.set_len8_dlc(8); }, {"9-15", "got 8"});
  EXPECT_THROW(full.to_canfd_frame(), FrameError);
  EXPECT_THROW(CanFrame::fd(1, IdFormat::standard, {}).to_can_frame(), FrameError);
}

TEST(CanFrame, SameFrameIgnoresOnlyTheTimestamp) {
  CanFrame a = CanFrame::data(0x10, IdFormat::standard, {1});
  CanFrame b = a;
  b.set_timestamp(std::chrono::seconds(5));
  EXPECT_NE(a, b);
  EXPECT_TRUE(same_frame(a, b));
  EXPECT_FALSE(same_frame(a, CanFrame::data(0x10, IdFormat::standard, {2})));
  EXPECT_FALSE(same_frame(a, CanFrame::data(0x10, IdFormat::extended, {1})));
}

TEST(ErrorClasses, NamesAreTheKernelsAndParseBack) {
  for (ErrorClass error_class : all_error_classes()) {
    EXPECT_EQ(error_class_from_name(error_class_name(error_class)), error_class);
  }
  EXPECT_EQ(error_class_from_name("BUSOFF"), ErrorClass::bus_off);
  EXPECT_EQ(error_class_from_name("tx-timeout"), ErrorClass::tx_timeout);
  EXPECT_FALSE(error_class_from_name("bus-off").has_value());
  EXPECT_EQ(error_classes_to_string(ErrorClass::bus_off | ErrorClass::restarted), "busoff|restarted");
  EXPECT_EQ(error_classes_to_string({}), "none");
}

}  // namespace
}  // namespace legbench::can
