// PDO records and mapping: COB-ID and mapping-entry bits, validation, pack/unpack of every type,
// and the CiA 301 mapping procedure in its exact order.

#include <legbench/drivers/canopen/pdo.h>

#include <gtest/gtest.h>

#include <random>

#include "canopen_test_support.h"

namespace legbench::canopen {
namespace {

using testing::bytes_of;
using testing::frame;
using Bytes = std::vector<std::uint8_t>;

TEST(PdoRecords, IndicesOfPdoN) {
  EXPECT_EQ(pdo_communication_index(PdoDirection::receive, 1), 0x1400);
  EXPECT_EQ(pdo_communication_index(PdoDirection::receive, 512), 0x15FF);
  EXPECT_EQ(pdo_mapping_index(PdoDirection::receive, 2), 0x1601);
  EXPECT_EQ(pdo_communication_index(PdoDirection::transmit, 4), 0x1803);
  EXPECT_EQ(pdo_mapping_index(PdoDirection::transmit, 1), 0x1A00);
  EXPECT_THROW((void)pdo_mapping_index(PdoDirection::transmit, 0), std::invalid_argument);
  EXPECT_THROW((void)pdo_communication_index(PdoDirection::receive, 513), std::invalid_argument);
}

TEST(PdoRecords, CobIdBits) {
  EXPECT_EQ((PdoCobId{0x181}).to_u32(), 0x00000181u);
  EXPECT_EQ((PdoCobId{0x181, false}).to_u32(), 0x80000181u);
  EXPECT_EQ((PdoCobId{0x181, true, false}).to_u32(), 0x40000181u);
  EXPECT_EQ((PdoCobId{0x181, false, false}).to_u32(), 0xC0000181u);
  EXPECT_EQ((PdoCobId{0x12345678, true, true, true}).to_u32(), 0x32345678u);
  EXPECT_EQ(PdoCobId::from_u32(0xC0000181u), (PdoCobId{0x181, false, false, false}));
  EXPECT_EQ(PdoCobId::from_u32(0x20000181u), (PdoCobId{0x181, true, true, true}));
  EXPECT_EQ(PdoCobId::from_u32(0x0000F181u).can_id, 0x181u) << "11-bit ids ignore bits 28..11";
  std::mt19937 random(1800);
  for (int i = 0; i < 1000; ++i) {
    const std::uint32_t value = std::uniform_int_distribution<std::uint32_t>()(random);
    const PdoCobId cob_id = PdoCobId::from_u32(value);
    if (cob_id.extended) {
      EXPECT_EQ(cob_id.to_u32(), value);
    }
    EXPECT_EQ(PdoCobId::from_u32(cob_id.to_u32()), cob_id);
  }
}

TEST(PdoRecords, TransmissionTypes) {
  EXPECT_TRUE(is_synchronous(0));
  EXPECT_TRUE(is_synchronous(1));
  EXPECT_TRUE(is_synchronous(240));
  EXPECT_FALSE(is_synchronous(241));
  EXPECT_TRUE(is_synchronous(kPdoRtrOnlySynchronous));
  EXPECT_FALSE(is_synchronous(254));
  EXPECT_TRUE(is_event_driven(254));
  EXPECT_TRUE(is_event_driven(255));
  EXPECT_FALSE(is_event_driven(1));
  for (unsigned t = 241; t <= 251; ++t) EXPECT_TRUE(is_reserved_transmission_type(static_cast<std::uint8_t>(t)));
  EXPECT_FALSE(is_reserved_transmission_type(252));
}

TEST(PdoRecords, MappingEntryIsIndexSubAndLength) {
  EXPECT_EQ((PdoMappingEntry{{0x607A, 0x00}, 32}).to_u32(), 0x607A0020u);
  EXPECT_EQ((PdoMappingEntry{{0x30D1, 0x02}, 32}).to_u32(), 0x30D10220u);
  EXPECT_EQ((PdoEntry{{0x6040, 0}, PdoValueType::u16}).mapping_entry().to_u32(), 0x60400010u);
  EXPECT_EQ(PdoMappingEntry::from_u32(0x60B20010u), (PdoMappingEntry{{0x60B2, 0x00}, 16}));
  EXPECT_EQ(PdoMappingEntry::from_u32(0xFFFFFFFFu), (PdoMappingEntry{{0xFFFF, 0xFF}, 255}));
}

TEST(PdoValidation, RawMappingsAreCheckedLikeANodeWould) {
  const auto entry = [](std::uint8_t bits) { return PdoMappingEntry{{0x2000, 1}, bits}; };
  EXPECT_TRUE(validate_mapping(std::vector{entry(32), entry(16), entry(8), entry(8)}).has_value());
  EXPECT_TRUE(validate_mapping({}).has_value()) << "an empty mapping (PDO with no data)";
  EXPECT_EQ(validate_mapping(std::vector{entry(32), entry(12)}).error(), (PdoError{PdoErrorKind::not_byte_aligned, 1}));
  EXPECT_EQ(validate_mapping(std::vector{entry(24)}).error(), (PdoError{PdoErrorKind::unsupported_length, 0}));
  EXPECT_EQ(validate_mapping(std::vector{entry(0)}).error(), (PdoError{PdoErrorKind::unsupported_length, 0}));
  EXPECT_EQ(validate_mapping(std::vector{entry(32), entry(32), entry(8)}).error(),
            (PdoError{PdoErrorKind::too_many_bits, 2}));
  EXPECT_EQ(describe(PdoError{PdoErrorKind::too_many_bits, 2}), "the mapped objects exceed 64 bits (entry 3)");
}

TEST(PdoValidation, TypedMappingsAtRunTime) {
  const PdoEntry i32{{0x2000, 1}, PdoValueType::i32};
  const PdoEntry u8{{0x2000, 2}, PdoValueType::u8};
  EXPECT_EQ(PdoMapping::from_entries(std::vector{i32, i32}).value().bit_length(), 64u);
  EXPECT_EQ(PdoMapping::from_entries(std::vector{i32, i32, u8}).error(), (PdoError{PdoErrorKind::too_many_bits, 2}));
  EXPECT_EQ(PdoMapping::from_entries(std::vector<PdoEntry>(9, u8)).error(),
            (PdoError{PdoErrorKind::too_many_entries, 8}));
  EXPECT_EQ(PdoMapping::from_entries(std::vector<PdoEntry>(8, u8)).value().byte_length(), 8u);
}

constexpr PdoMapping kEveryType{
    {{0x2000, 1}, PdoValueType::u8},
    {{0x2000, 2}, PdoValueType::i8},
    {{0x2000, 3}, PdoValueType::u16},
    {{0x2000, 4}, PdoValueType::i16},
};
constexpr PdoMapping kWide{{{0x2001, 1}, PdoValueType::u32}, {{0x2001, 2}, PdoValueType::i32}};

TEST(PdoPack, GoldenBytesOfEveryType) {
  const auto packed = kEveryType.pack({0xAB, -2, 0x1234, -32768});
  EXPECT_EQ(bytes_of(packed.value()), (Bytes{0xAB, 0xFE, 0x34, 0x12, 0x00, 0x80}));
  EXPECT_EQ(bytes_of(kWide.pack({0xDEADBEEF, -1000}).value()), (Bytes{0xEF, 0xBE, 0xAD, 0xDE, 0x18, 0xFC, 0xFF, 0xFF}));
  const auto values = kEveryType.unpack(Bytes{0xAB, 0xFE, 0x34, 0x12, 0x00, 0x80});
  ASSERT_TRUE(values.has_value());
  EXPECT_EQ(std::vector(values->span().begin(), values->span().end()),
            (std::vector<std::int64_t>{0xAB, -2, 0x1234, -32768}));
  EXPECT_FALSE(values->length_exceeded());
}

TEST(PdoPack, RandomValuesOfRandomMappingsRoundTrip) {
  std::mt19937 random(1600);
  const PdoValueType types[] = {PdoValueType::u8,  PdoValueType::i8,  PdoValueType::u16,
                                PdoValueType::i16, PdoValueType::u32, PdoValueType::i32};
  std::uniform_int_distribution<int> pick(0, 5);
  for (int round = 0; round < 5000; ++round) {
    std::vector<PdoEntry> entries;
    std::size_t bits = 0;
    while (true) {
      const PdoValueType type = types[pick(random)];
      if (bits + bit_length(type) > 64 || (entries.size() > 1 && pick(random) == 0)) break;
      entries.push_back({{0x2000, static_cast<std::uint8_t>(entries.size())}, type});
      bits += bit_length(type);
    }
    const PdoMapping mapping = PdoMapping::from_entries(entries).value();
    std::vector<std::int64_t> values;
    for (const PdoEntry& entry : entries) {
      values.push_back(
          std::uniform_int_distribution<std::int64_t>(min_value(entry.type), max_value(entry.type))(random));
    }
    const auto payload = mapping.pack(values);
    ASSERT_TRUE(payload.has_value());
    ASSERT_EQ(payload->size(), bits / 8);
    const auto unpacked = mapping.unpack(CanFrame::data(0x181, IdFormat::standard, payload->span()));
    ASSERT_TRUE(unpacked.has_value());
    EXPECT_EQ(std::vector(unpacked->span().begin(), unpacked->span().end()), values);
  }
}

TEST(PdoPack, ValuesOutOfRangeAreRefusedWithTheirEntry) {
  EXPECT_EQ(kEveryType.pack({256, 0, 0, 0}).error(), (PdoError{PdoErrorKind::value_out_of_range, 0}));
  EXPECT_EQ(kEveryType.pack({0, -129, 0, 0}).error(), (PdoError{PdoErrorKind::value_out_of_range, 1}));
  EXPECT_EQ(kEveryType.pack({0, 0, -1, 0}).error(), (PdoError{PdoErrorKind::value_out_of_range, 2}));
  EXPECT_EQ(kEveryType.pack({0, 0, 0, 32768}).error(), (PdoError{PdoErrorKind::value_out_of_range, 3}));
  EXPECT_EQ(kWide.pack({0x100000000, 0}).error(), (PdoError{PdoErrorKind::value_out_of_range, 0}));
  EXPECT_EQ(kWide.pack({0, 0x80000000}).error(), (PdoError{PdoErrorKind::value_out_of_range, 1}));
  EXPECT_TRUE(kWide.pack({0xFFFFFFFF, -0x80000000LL}).has_value());
  EXPECT_EQ(kWide.pack({1}).error(), (PdoError{PdoErrorKind::value_count_mismatch, 0}));
}

TEST(PdoUnpack, ShortLongAndWrongFrames) {
  EXPECT_EQ(kWide.unpack(Bytes{1, 2, 3, 4, 5, 6, 7}).error(), (PdoError{PdoErrorKind::payload_too_short, 0}));
  const auto longer = kEveryType.unpack(Bytes{1, 2, 3, 4, 5, 6, 7, 8});
  ASSERT_TRUE(longer.has_value()) << "CiA 301: the first bytes are used";
  EXPECT_TRUE(longer->length_exceeded());
  EXPECT_EQ(kWide.unpack(CanFrame::remote(0x181, IdFormat::standard, 8)).error(),
            (PdoError{PdoErrorKind::wrong_frame_kind, 0}));
  EXPECT_TRUE(kWide.unpack(CanFrame::data(0x181, IdFormat::extended, {1, 2, 3, 4, 5, 6, 7, 8})).has_value())
      << "29-bit PDO identifiers are allowed (COB-ID bit 29)";
  EXPECT_EQ(PdoMapping{}.unpack(Bytes{}).value().size(), 0u);
}

TEST(PdoProcedure, WritesInTheOrderOfCia301) {
  constexpr PdoMapping mapping{{{0x6064, 0}, PdoValueType::i32}, {{0x6041, 0}, PdoValueType::u16}};
  const PdoCommunication communication{PdoCobId{0x182, true, false}, 1, std::nullopt, std::nullopt};
  const std::vector<SdoWrite> writes = pdo_configuration_writes(PdoDirection::transmit, 1, communication, mapping);
  const std::vector<SdoWrite> expected{
      {{0x1800, 1}, {0x82, 0x01, 0x00, 0xC0}},  // 1. COB-ID, bit 31 set: PDO invalid
      {{0x1800, 2}, {0x01}},                    // 2. transmission type: every SYNC
      {{0x1A00, 0}, {0x00}},                    // 3. mapping off
      {{0x1A00, 1}, {0x20, 0x00, 0x64, 0x60}},  // 4. 6064h:00, 32 bits
      {{0x1A00, 2}, {0x10, 0x00, 0x41, 0x60}},  //    6041h:00, 16 bits
      {{0x1A00, 0}, {0x02}},                    // 5. two objects mapped
      {{0x1800, 1}, {0x82, 0x01, 0x00, 0x40}},  // 6. COB-ID, bit 31 clear: PDO valid
  };
  EXPECT_EQ(writes, expected);
}

TEST(PdoProcedure, InhibitTimeAndEventTimerAreWrittenWhilstInvalid) {
  const PdoCommunication communication{PdoCobId{0x281}, kPdoEventProfile, 10, 100};
  const auto writes = pdo_configuration_writes(PdoDirection::transmit, 2, communication, PdoMapping{});
  ASSERT_EQ(writes.size(), 7u);
  EXPECT_EQ(writes[0], (SdoWrite{{0x1801, 1}, {0x81, 0x02, 0x00, 0x80}}));
  EXPECT_EQ(writes[1], (SdoWrite{{0x1801, 2}, {0xFF}}));
  EXPECT_EQ(writes[2], (SdoWrite{{0x1801, 3}, {0x0A, 0x00}}));
  EXPECT_EQ(writes[3], (SdoWrite{{0x1801, 5}, {0x64, 0x00}}));
  EXPECT_EQ(writes[4], (SdoWrite{{0x1A01, 0}, {0x00}}));
  EXPECT_EQ(writes[5], (SdoWrite{{0x1A01, 0}, {0x00}})) << "no objects mapped";
  EXPECT_EQ(writes[6], (SdoWrite{{0x1801, 1}, {0x81, 0x02, 0x00, 0x00}}));
}

TEST(PdoProcedure, RpdoCobIdsLeaveTheReservedRtrBitClear) {
  const PdoCommunication communication{PdoCobId{0x203, true, false}, 1, std::nullopt, std::nullopt};
  const auto writes = pdo_configuration_writes(PdoDirection::receive, 1, communication, PdoMapping{});
  EXPECT_EQ(writes.front(), (SdoWrite{{0x1400, 1}, {0x03, 0x02, 0x00, 0x80}}));
  EXPECT_EQ(writes.back(), (SdoWrite{{0x1400, 1}, {0x03, 0x02, 0x00, 0x00}}));
  EXPECT_EQ(pdo_disable_write(PdoDirection::receive, 3, PdoCobId{0x403}),
            (SdoWrite{{0x1402, 1}, {0x03, 0x04, 0x00, 0x80}}));
  EXPECT_EQ(pdo_disable_write(PdoDirection::transmit, 3, PdoCobId{0x383, true, false}),
            (SdoWrite{{0x1802, 1}, {0x83, 0x03, 0x00, 0xC0}}));
}

}  // namespace
}  // namespace legbench::canopen
