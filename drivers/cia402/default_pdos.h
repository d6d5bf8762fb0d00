#pragma once
// The PDOs legbench runs on every drive, shared by the CANopen master (which configures them on
// the drive by SDO and packs RPDO1 / unpacks TPDO1-2 every cycle) and the drive emulator (which
// does the opposite). All three are synchronous: the drive acts on RPDO1 at the next SYNC and
// sends TPDO1 and TPDO2 after every SYNC.
//
//   RPDO1  master -> drive  607Ah:00 target position (i32) | 60B2h:00 torque offset (i16) |
//                           6040h:00 controlword (u16)
//   TPDO1  drive -> master  6064h:00 position actual value (i32) | 6077h:00 torque actual value (i16) |
//                           6041h:00 statusword (u16)
//   TPDO2  drive -> master  606Ch:00 velocity actual value (i32) | 30D1h:02 current actual value (i32, mA)
//
// Each is exactly 64 bits. RPDO2-4 and TPDO3-4 are switched off, so that a drive's factory PDOs
// do not load the bus. The mapped objects, and their types, are those of objects.h.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <legbench/drivers/canopen/bus_load.h>
#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/drivers/canopen/object_dictionary.h>
#include <legbench/drivers/canopen/pdo.h>
#include <legbench/drivers/cia402/objects.h>

namespace legbench::cia402 {

// The PDO value type of a CiA 301 basic data type.
constexpr canopen::PdoValueType pdo_value_type(DataType type) {
  switch (type) {
    case DataType::integer8: return canopen::PdoValueType::i8;
    case DataType::integer16: return canopen::PdoValueType::i16;
    case DataType::integer32: return canopen::PdoValueType::i32;
    case DataType::unsigned8: return canopen::PdoValueType::u8;
    case DataType::unsigned16: return canopen::PdoValueType::u16;
    case DataType::unsigned32: return canopen::PdoValueType::u32;
  }
  return canopen::PdoValueType::u8;
}

// An object dictionary entry as a PDO mapping entry.
constexpr canopen::PdoEntry pdo_entry(const ObjectEntry& entry) { return {entry.address, pdo_value_type(entry.type)}; }

namespace default_pdos {

// ---- the mappings ------------------------------------------------------------------------------

// Units are the drive's (increments, velocity units, per mille of rated torque, mA): objects.h.
inline constexpr canopen::PdoMapping kRpdo1Mapping{
    pdo_entry(object::kTargetPosition),
    pdo_entry(object::kTorqueOffset),
    pdo_entry(object::kControlword),
};
inline constexpr canopen::PdoMapping kTpdo1Mapping{
    pdo_entry(object::kPositionActualValue),
    pdo_entry(object::kTorqueActualValue),
    pdo_entry(object::kStatusword),
};
// The current is the EPOS4's 30D1h:02 (mA). (Until it moved here, this mapping called it "current
// actual value averaged"; objects.h has the averaged value at 30D1h:01.)
inline constexpr canopen::PdoMapping kTpdo2Mapping{
    pdo_entry(object::kVelocityActualValue),
    pdo_entry(epos4::kCurrentActualValue),
};

// Where each value sits in pack() / unpack() order.
namespace rpdo1 {
inline constexpr std::size_t kTargetPosition = 0;
inline constexpr std::size_t kTorqueOffset = 1;
inline constexpr std::size_t kControlword = 2;
}  // namespace rpdo1
namespace tpdo1 {
inline constexpr std::size_t kPositionActualValue = 0;
inline constexpr std::size_t kTorqueActualValue = 1;
inline constexpr std::size_t kStatusword = 2;
}  // namespace tpdo1
namespace tpdo2 {
inline constexpr std::size_t kVelocityActualValue = 0;
inline constexpr std::size_t kCurrentActualValue = 1;
}  // namespace tpdo2

static_assert(kRpdo1Mapping.bit_length() == canopen::kPdoMaxBits);
static_assert(kTpdo1Mapping.bit_length() == canopen::kPdoMaxBits);
static_assert(kTpdo2Mapping.bit_length() == canopen::kPdoMaxBits);

// ---- communication parameters ------------------------------------------------------------------

// Every SYNC: RPDO1 takes effect at it, TPDO1/TPDO2 are sampled and sent after it.
inline constexpr std::uint8_t kTransmissionEverySync = canopen::kPdoSynchronousCyclicMin;
// TPDO2: synchronous, every Nth SYNC (transmission type N).
inline constexpr std::uint8_t kTpdo2EveryNthSync = canopen::kDefaultTpdo2EveryN;  // 5

// Pre-defined connection set COB-IDs. TPDOs do not answer RTRs (CiA AN 802 advises against RTR;
// EPOS4 does not support it for PDOs).
constexpr canopen::PdoCommunication rpdo1_communication(canopen::NodeId node) {
  return {.cob_id = {.can_id = canopen::kCobIdRpdo1Base + node.value()}, .transmission_type = kTransmissionEverySync};
}
constexpr canopen::PdoCommunication tpdo1_communication(canopen::NodeId node) {
  return {.cob_id = {.can_id = canopen::kCobIdTpdo1Base + node.value(), .rtr_allowed = false},
          .transmission_type = kTransmissionEverySync};
}
constexpr canopen::PdoCommunication tpdo2_communication(canopen::NodeId node) {
  return {.cob_id = {.can_id = canopen::kCobIdTpdo2Base + node.value(), .rtr_allowed = false},
          .transmission_type = kTpdo2EveryNthSync};
}

// The SDO writes that configure a drive's PDOs, in order: RPDO1, TPDO1, TPDO2 by the CiA 301
// procedure (pdo_configuration_writes), then RPDO2-4 and TPDO3-4 switched off. Sent in NMT
// pre-operational.
std::vector<canopen::SdoWrite> pdo_configuration(canopen::NodeId node);

}  // namespace default_pdos

}  // namespace legbench::cia402
