// Object addresses and the little-endian transfer syntax of CiA 301 7.1.

#include <legbench/drivers/canopen/object_dictionary.h>

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <vector>

namespace legbench::canopen {
namespace {

using Bytes = std::vector<std::uint8_t>;

template <std::size_t N>
Bytes v(const std::array<std::uint8_t, N>& bytes) {
  return {bytes.begin(), bytes.end()};
}

TEST(LittleEndian, GoldenBytes) {
  EXPECT_EQ(v(to_le_bytes<std::uint8_t>(0xA5)), (Bytes{0xA5}));
  EXPECT_EQ(v(to_le_bytes<std::uint16_t>(0x1234)), (Bytes{0x34, 0x12}));
  EXPECT_EQ(v(to_le_bytes<std::uint32_t>(0x12345678)), (Bytes{0x78, 0x56, 0x34, 0x12}));
  EXPECT_EQ(v(to_le_bytes<std::int8_t>(-128)), (Bytes{0x80}));
  EXPECT_EQ(v(to_le_bytes<std::int16_t>(-2)), (Bytes{0xFE, 0xFF}));
  EXPECT_EQ(v(to_le_bytes<std::int32_t>(-1000)), (Bytes{0x18, 0xFC, 0xFF, 0xFF}));
  EXPECT_EQ(v(to_le_bytes<std::int32_t>(std::numeric_limits<std::int32_t>::min())), (Bytes{0x00, 0x00, 0x00, 0x80}));
  static_assert(to_le_bytes<std::uint16_t>(0xBEEF)[0] == 0xEF);
  static_assert(from_le_bytes<std::int16_t>(std::array<std::uint8_t, 2>{0x00, 0x80}) == -32768);
}

template <CanopenInteger T>
void expect_round_trips(std::mt19937& random) {
  std::uniform_int_distribution<long long> distribution(std::numeric_limits<T>::min(), std::numeric_limits<T>::max());
  for (int i = 0; i < 2000; ++i) {
    const auto value = static_cast<T>(distribution(random));
    const auto bytes = to_le_bytes(value);
    EXPECT_EQ(from_le_bytes<T>(bytes), value);
    EXPECT_EQ(read_le<T>(bytes).value(), value);
  }
  for (const T edge : {std::numeric_limits<T>::min(), std::numeric_limits<T>::max(), T{0}}) {
    EXPECT_EQ(from_le_bytes<T>(to_le_bytes(edge)), edge);
  }
}

TEST(LittleEndian, EveryTypeRoundTrips) {
  std::mt19937 random(301);
  expect_round_trips<std::uint8_t>(random);
  expect_round_trips<std::uint16_t>(random);
  expect_round_trips<std::uint32_t>(random);
  expect_round_trips<std::int8_t>(random);
  expect_round_trips<std::int16_t>(random);
  expect_round_trips<std::int32_t>(random);
}

TEST(LittleEndian, ReadOfTheWrongLengthIsAnError) {
  const Bytes four{1, 2, 3, 4};
  EXPECT_EQ(read_le<std::uint16_t>(four).error(), DecodeError::wrong_length);
  EXPECT_EQ(read_le<std::uint32_t>(std::span<const std::uint8_t>(four).first(3)).error(), DecodeError::wrong_length);
  EXPECT_EQ(read_le<std::uint32_t>(four).value(), 0x04030201u);
}

TEST(ObjectAddress, PrintsAsIndexAndSubIndex) {
  EXPECT_EQ(to_string(ObjectAddress{0x6065, 0x00}), "0x6065:00");
  EXPECT_EQ(to_string(ObjectAddress{od::kIdentity, od::kIdentitySerialNumber}), "0x1018:04");
  EXPECT_LT((ObjectAddress{0x1000, 5}), (ObjectAddress{0x1001, 0}));
}

TEST(ObjectDictionary, StandardIndices) {
  EXPECT_EQ(od::kDeviceType, 0x1000);
  EXPECT_EQ(od::kErrorRegister, 0x1001);
  EXPECT_EQ(od::kCobIdSync, 0x1005);
  EXPECT_EQ(od::kCommunicationCyclePeriod, 0x1006);
  EXPECT_EQ(od::kManufacturerDeviceName, 0x1008);
  EXPECT_EQ(od::kCobIdEmcy, 0x1014);
  EXPECT_EQ(od::kConsumerHeartbeatTime, 0x1016);
  EXPECT_EQ(od::kProducerHeartbeatTime, 0x1017);
  EXPECT_EQ(od::kIdentity, 0x1018);
  EXPECT_EQ(od::kIdentityVendorId, 1);
  EXPECT_EQ(od::kIdentityProductCode, 2);
  EXPECT_EQ(od::kIdentityRevisionNumber, 3);
  EXPECT_EQ(od::kIdentitySerialNumber, 4);
  EXPECT_EQ(od::kRpdoCommunicationBase, 0x1400);
  EXPECT_EQ(od::kRpdoMappingBase, 0x1600);
  EXPECT_EQ(od::kTpdoCommunicationBase, 0x1800);
  EXPECT_EQ(od::kTpdoMappingBase, 0x1A00);
  // 1016h entry: node 3 watched with 150 ms
  EXPECT_EQ(od::consumer_heartbeat_entry(3, 150), 0x00030096u);
}

}  // namespace
}  // namespace legbench::canopen
