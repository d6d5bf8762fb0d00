// The legbench default PDOs: their mappings, golden frames, round trips at the limits of every
// value, and their configuration carried by SdoClient to an SdoServer whose object dictionary
// enforces the CiA 301 mapping rules the way a drive does.

#include <legbench/drivers/cia402/default_pdos.h>

#include <gtest/gtest.h>

#include <limits>
#include <map>
#include <random>

#include "tests/drivers/canopen/canopen_test_support.h"

namespace legbench::canopen {
namespace {

using namespace std::chrono_literals;
using testing::bytes_of;
using testing::frame;
using Bytes = std::vector<std::uint8_t>;
namespace d = cia402::default_pdos;
namespace object = cia402::object;
namespace epos4 = cia402::epos4;

TEST(PdoDefaults, Mappings) {
  const std::vector<PdoEntry> rpdo1{
      {{0x607A, 0}, PdoValueType::i32}, {{0x60B2, 0}, PdoValueType::i16}, {{0x6040, 0}, PdoValueType::u16}};
  const std::vector<PdoEntry> tpdo1{
      {{0x6064, 0}, PdoValueType::i32}, {{0x6077, 0}, PdoValueType::i16}, {{0x6041, 0}, PdoValueType::u16}};
  const std::vector<PdoEntry> tpdo2{{{0x606C, 0}, PdoValueType::i32}, {{0x30D1, 2}, PdoValueType::i32}};
  EXPECT_EQ(std::vector(d::kRpdo1Mapping.entries().begin(), d::kRpdo1Mapping.entries().end()), rpdo1);
  EXPECT_EQ(std::vector(d::kTpdo1Mapping.entries().begin(), d::kTpdo1Mapping.entries().end()), tpdo1);
  EXPECT_EQ(std::vector(d::kTpdo2Mapping.entries().begin(), d::kTpdo2Mapping.entries().end()), tpdo2);
  EXPECT_EQ(d::kRpdo1Mapping.entries()[d::rpdo1::kControlword].object, object::kControlword.address);
  EXPECT_EQ(d::kTpdo1Mapping.entries()[d::tpdo1::kStatusword].object, object::kStatusword.address);
  EXPECT_EQ(d::kTpdo2Mapping.entries()[d::tpdo2::kCurrentActualValue].object, epos4::kCurrentActualValue.address);
}

TEST(PdoDefaults, GoldenRpdo1AndTpdo1Frames) {
  // target 100000 inc, torque offset -50 per mille, controlword 000Fh (enable operation)
  std::array<std::int64_t, 3> command{};
  command[d::rpdo1::kTargetPosition] = 100000;
  command[d::rpdo1::kTorqueOffset] = -50;
  command[d::rpdo1::kControlword] = 0x000F;
  const auto payload = d::kRpdo1Mapping.pack(command);
  EXPECT_EQ(CanFrame::data(d::rpdo1_communication(3).cob_id.can_id, IdFormat::standard, payload.value().span()),
            frame(0x203, {0xA0, 0x86, 0x01, 0x00, 0xCE, 0xFF, 0x0F, 0x00}));

  const auto state = d::kTpdo1Mapping.unpack(frame(0x183, {0x60, 0x79, 0xFE, 0xFF, 0x2C, 0x01, 0x37, 0x16}));
  ASSERT_TRUE(state.has_value());
  EXPECT_EQ((*state)[d::tpdo1::kPositionActualValue], -100000);
  EXPECT_EQ((*state)[d::tpdo1::kTorqueActualValue], 300);
  EXPECT_EQ((*state)[d::tpdo1::kStatusword], 0x1637);
}

TEST(PdoDefaults, RoundTripsAtTheLimitsAndInBetween) {
  const PdoMapping* mappings[] = {&d::kRpdo1Mapping, &d::kTpdo1Mapping, &d::kTpdo2Mapping};
  std::mt19937 random(402);
  for (const PdoMapping* mapping : mappings) {
    std::vector<std::int64_t> low;
    std::vector<std::int64_t> high;
    for (const PdoEntry& entry : mapping->entries()) {
      low.push_back(min_value(entry.type));
      high.push_back(max_value(entry.type));
    }
    for (const auto& values : {low, high}) {
      const auto payload = mapping->pack(values);
      ASSERT_TRUE(payload.has_value());
      EXPECT_EQ(payload->size(), 8u);
      const auto back = mapping->unpack(payload->span());
      EXPECT_EQ(std::vector(back->span().begin(), back->span().end()), values);
    }
    for (int i = 0; i < 10000; ++i) {
      std::vector<std::int64_t> values;
      for (const PdoEntry& entry : mapping->entries()) {
        values.push_back(
            std::uniform_int_distribution<std::int64_t>(min_value(entry.type), max_value(entry.type))(random));
      }
      const auto back = mapping->unpack(mapping->pack(values).value().span());
      ASSERT_EQ(std::vector(back->span().begin(), back->span().end()), values);
    }
  }
}

TEST(PdoDefaults, CommunicationParameters) {
  EXPECT_EQ(d::rpdo1_communication(3).cob_id.to_u32(), 0x00000203u);
  EXPECT_EQ(d::tpdo1_communication(3).cob_id.to_u32(), 0x40000183u);
  EXPECT_EQ(d::tpdo2_communication(3).cob_id.to_u32(), 0x40000283u);
  EXPECT_EQ(d::tpdo1_communication(3).transmission_type, 1);
  EXPECT_EQ(d::tpdo2_communication(3).transmission_type, 5);  // every 5th SYNC, as bus_load's default
  EXPECT_TRUE(is_synchronous(d::rpdo1_communication(1).transmission_type));
}

// An object dictionary holding the PDO records of a node, with the rules of CiA 301 7.2.2 a drive
// enforces: a valid PDO's COB-ID and mapping cannot change; entries change only while sub 0 is 0;
// sub 0 checks the mapping (06040042h).
class PdoRecordDictionary : public SdoObjectAccess {
 public:
  PdoRecordDictionary() {
    for (unsigned n = 1; n <= 4; ++n) {
      cob_ids_[pdo_communication_index(PdoDirection::receive, n)] = 0x80000000u;
      cob_ids_[pdo_communication_index(PdoDirection::transmit, n)] = 0xC0000000u;
    }
  }

  Result<std::vector<std::uint8_t>, AbortCode> read(ObjectAddress object) override {
    if (const auto it = values_.find(object); it != values_.end()) return it->second;
    return fail(AbortCode::object_does_not_exist);
  }

  Result<void, AbortCode> write(ObjectAddress object, std::span<const std::uint8_t> data) override {
    const bool communication = object.index >= 0x1400 && object.index < 0x1600;
    const bool communication_t = object.index >= 0x1800 && object.index < 0x1A00;
    const bool mapping = (object.index >= 0x1600 && object.index < 0x1800) || object.index >= 0x1A00;
    if (communication || communication_t) {
      const bool valid = (cob_ids_[object.index] & kPdoCobIdInvalidBit) == 0;
      if (object.sub == kPdoCobIdSub) {
        const auto value = read_le<std::uint32_t>(data);
        if (!value) return fail(AbortCode::length_mismatch);
        const std::uint32_t id_bits = ~(kPdoCobIdInvalidBit | kPdoCobIdNoRtrBit);
        if (valid && (*value & kPdoCobIdInvalidBit) == 0 && (*value & id_bits) != (cob_ids_[object.index] & id_bits)) {
          return fail(AbortCode::value_range_exceeded);  // a valid PDO's identifier cannot change
        }
        cob_ids_[object.index] = *value;
      } else if (valid) {
        return fail(AbortCode::data_not_stored_device_state);
      }
    } else if (mapping) {
      const std::uint16_t record = static_cast<std::uint16_t>(object.index - 0x200);  // its communication record
      if ((cob_ids_[record] & kPdoCobIdInvalidBit) == 0) return fail(AbortCode::data_not_stored_device_state);
      std::uint8_t& count = counts_[object.index];
      if (object.sub == kPdoMappingCountSub) {
        if (data.size() != 1) return fail(AbortCode::length_mismatch);
        std::vector<PdoMappingEntry> entries;
        for (std::uint8_t i = 1; i <= data[0]; ++i) {
          const auto it = values_.find({object.index, i});
          if (it == values_.end()) return fail(AbortCode::mapping_exceeds_pdo_length);
          entries.push_back(PdoMappingEntry::from_u32(read_le<std::uint32_t>(it->second).value()));
        }
        if (!validate_mapping(entries)) return fail(AbortCode::mapping_exceeds_pdo_length);
        count = data[0];
      } else if (count != 0) {
        return fail(AbortCode::data_not_stored_device_state);  // entries change only while sub 0 is 0
      }
    }
    values_[object].assign(data.begin(), data.end());
    return {};
  }

  std::uint32_t cob_id(std::uint16_t index) const { return cob_ids_.at(index); }

 private:
  std::map<ObjectAddress, std::vector<std::uint8_t>> values_;
  std::map<std::uint16_t, std::uint32_t> cob_ids_;
  std::map<std::uint16_t, std::uint8_t> counts_;
};

// Each write goes out as one SDO download, one after the other, as the master will send them.
std::optional<SdoAborted> send_all(SdoClient& client, SdoServer& server, const std::vector<SdoWrite>& writes) {
  for (const SdoWrite& write : writes) {
    const auto exchange =
        testing::run_transfer(client, server, client.start_download(write.object, write.data, 0ms).value());
    EXPECT_EQ(exchange.requests.size(), 1u) << "every configuration write is expedited: " << write;
    if (const auto* abort = std::get_if<SdoAborted>(&exchange.outcome)) return *abort;
    EXPECT_TRUE(std::holds_alternative<SdoCompleted>(exchange.outcome)) << write;
  }
  return std::nullopt;
}

TEST(PdoDefaults, ConfigurationIsAcceptedByANodeThatEnforcesTheRules) {
  PdoRecordDictionary node;
  SdoServer server{NodeId{3}, node};
  SdoClient client{NodeId{3}};
  const std::vector<SdoWrite> writes = d::pdo_configuration(3);
  EXPECT_EQ(writes.size(), (5 + 3) + (5 + 3) + (5 + 2) + 5u) << "5 + n per PDO, then 5 PDOs off";
  const auto abort = send_all(client, server, writes);
  EXPECT_FALSE(abort.has_value()) << describe(abort->code) << " at " << abort->object;

  EXPECT_EQ(node.cob_id(0x1400), 0x00000203u);
  EXPECT_EQ(node.cob_id(0x1800), 0x40000183u);
  EXPECT_EQ(node.cob_id(0x1801), 0x40000283u);
  for (const std::uint16_t unused : {0x1401, 0x1402, 0x1403, 0x1802, 0x1803}) {
    EXPECT_NE(node.cob_id(unused) & kPdoCobIdInvalidBit, 0u) << std::hex << unused;
  }
  EXPECT_EQ(node.read({0x1600, 0}).value(), (Bytes{3}));
  EXPECT_EQ(node.read({0x1600, 1}).value(), (Bytes{0x20, 0x00, 0x7A, 0x60}));
  EXPECT_EQ(node.read({0x1A01, 2}).value(), (Bytes{0x20, 0x02, 0xD1, 0x30}));

  // Done again on a node already configured (a bench restart without power cycle): still fine.
  EXPECT_FALSE(send_all(client, server, writes).has_value());
}

TEST(PdoDefaults, TheNodeRefusesAnOrderOtherThanCia301s) {
  PdoRecordDictionary node;
  SdoServer server{NodeId{3}, node};
  SdoClient client{NodeId{3}};
  std::vector<SdoWrite> writes =
      pdo_configuration_writes(PdoDirection::transmit, 1, d::tpdo1_communication(3), d::kTpdo1Mapping);
  ASSERT_FALSE(send_all(client, server, writes).has_value());
  // Changing the mapping of the now valid PDO without invalidating it first:
  std::vector<SdoWrite> skipped(writes.begin() + 1, writes.end());
  const auto abort = send_all(client, server, skipped);
  ASSERT_TRUE(abort.has_value());
  EXPECT_EQ(abort->code, AbortCode::data_not_stored_device_state);
  EXPECT_EQ(abort->origin, AbortOrigin::server);
}

}  // namespace
}  // namespace legbench::canopen
