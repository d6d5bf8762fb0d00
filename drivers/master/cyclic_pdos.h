#pragma once
// The cyclic PDO set the master runs on one node: RPDO1 (set-points), TPDO1 (every SYNC) and TPDO2
// (every Nth SYNC), with the mapping of RPDO1 chosen by the mode of operation. TPDO1 and TPDO2 are
// always those of drivers/cia402/default_pdos.h; RPDO1 is, per mode, 8 bytes:
//
//   mode  RPDO1 (master -> drive)                                                     why
//   csp   607Ah target position i32 | 60B2h torque offset i16 | 6040h controlword u16  = default_pdos
//   csv   60FFh target velocity i32 | 60B2h torque offset i16 | 6040h controlword u16  velocity loop the drive's,
//                                                                                      torque feed-forward ours
//   cst   6071h target torque  i16 | 60B2h torque offset i16 | 6040h controlword u16 | 6072h max torque u16
//         (the limit travels with the set-point: a torque-mode bench can tighten it per phase of the gait)
//
// Velocity offset 60B1h is written by SDO where it is wanted (CSP); it is not mapped, to keep RPDO1 at
// one 8-byte frame. configuration_writes() is the CiA 301 procedure for the set (and for the default
// set exactly default_pdos::pdo_configuration(node), which a test pins).

#include <cstddef>
#include <optional>
#include <vector>

#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/drivers/canopen/pdo.h>
#include <legbench/drivers/cia402/default_pdos.h>
#include <legbench/drivers/cia402/modes.h>

namespace legbench::master {

inline constexpr canopen::PdoMapping kCsvRpdo1Mapping{
    cia402::pdo_entry(cia402::object::kTargetVelocity),
    cia402::pdo_entry(cia402::object::kTorqueOffset),
    cia402::pdo_entry(cia402::object::kControlword),
};
inline constexpr canopen::PdoMapping kCstRpdo1Mapping{
    cia402::pdo_entry(cia402::object::kTargetTorque),
    cia402::pdo_entry(cia402::object::kTorqueOffset),
    cia402::pdo_entry(cia402::object::kControlword),
    cia402::pdo_entry(cia402::object::kMaxTorque),
};
static_assert(kCsvRpdo1Mapping.bit_length() == canopen::kPdoMaxBits);
static_assert(kCstRpdo1Mapping.bit_length() == canopen::kPdoMaxBits);

struct CyclicPdoSet {
  canopen::PdoMapping rpdo1 = cia402::default_pdos::kRpdo1Mapping;
  canopen::PdoMapping tpdo1 = cia402::default_pdos::kTpdo1Mapping;
  canopen::PdoMapping tpdo2 = cia402::default_pdos::kTpdo2Mapping;  // empty: TPDO2 switched off
  unsigned tpdo2_every_n = cia402::default_pdos::kTpdo2EveryNthSync;  // 1..240
  // RPDO1 event timer (1400h:05): the drive faults (EMCY 8250h) when no RPDO1 came within it, so a
  // master that stops sending cannot leave a drive enabled on its last set-point. Not written when
  // empty (the default PDOs leave it to the drive's default).
  std::optional<std::uint16_t> rpdo1_event_timer_ms{};
};

// RPDO1 of a cyclic synchronous mode (the table above); csp for every other mode (homing and the
// profile modes take their set-points by SDO).
canopen::PdoMapping rpdo1_mapping_for(cia402::Mode mode);
CyclicPdoSet cyclic_pdos_for(cia402::Mode mode);

// The SDO writes that configure the set on `node` (NMT pre-operational): RPDO1, TPDO1, TPDO2 (or
// TPDO2 off), then RPDO2-4 and TPDO3-4 off, in the order of default_pdos::pdo_configuration.
std::vector<canopen::SdoWrite> configuration_writes(canopen::NodeId node, const CyclicPdoSet& pdos);

// Where `object` sits in the mapping's values (pack/unpack order); nothing when it is not mapped.
std::optional<std::size_t> find_entry(const canopen::PdoMapping& mapping, canopen::ObjectAddress object);

}  // namespace legbench::master
