#pragma once
// The object dictionary entries of the CiA 402 drive profile that legbench reads and writes, each as
// (index, sub-index, data type), and the few maxon EPOS4 manufacturer-specific objects (2000h-5FFFh) it
// uses instead of, or beside, the profile ones.
//
// Source: CiA 402-2 / IEC 61800-7-201 (drive profile, "object dictionary" of the first logical device,
// 6000h-67FFh) for the indices and data types; the maxon "EPOS4 Firmware Specification" for the 3xxxh
// objects and for what the EPOS4 actually implements. Where the EPOS4 is known or suspected to differ
// from the profile, the entry says so ("EPOS4: verify" = not confirmed against the firmware
// specification while this was written: read the drive's object dictionary before relying on it).
//
// Units are those of the drive (see drive_units.h for the conversion to SI): positions in increments
// (quadrature encoder edges at the motor shaft), velocities in velocity units (EPOS4 default: rpm at the
// motor), torques in per mille of the motor rated torque (6076h), EPOS4 currents in mA.

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include <legbench/drivers/canopen/object_dictionary.h>

namespace legbench::cia402 {

// The CiA 301 basic data types that occur here (CiA 301, "Data types", static data types 0002h-0007h).
enum class DataType : std::uint8_t {
  integer8,
  integer16,
  integer32,
  unsigned8,
  unsigned16,
  unsigned32,
};

constexpr std::size_t size_in_bytes(DataType type) {
  switch (type) {
    case DataType::integer8:
    case DataType::unsigned8:
      return 1;
    case DataType::integer16:
    case DataType::unsigned16:
      return 2;
    case DataType::integer32:
    case DataType::unsigned32:
      return 4;
  }
  return 0;
}

constexpr bool is_signed(DataType type) {
  return type == DataType::integer8 || type == DataType::integer16 || type == DataType::integer32;
}

// The data type of a C++ integer type, as CiA 301 names it.
template <canopen::CanopenInteger T>
inline constexpr DataType kDataTypeOf = std::is_same_v<T, std::int8_t>    ? DataType::integer8
                                        : std::is_same_v<T, std::int16_t> ? DataType::integer16
                                        : std::is_same_v<T, std::int32_t> ? DataType::integer32
                                        : std::is_same_v<T, std::uint8_t> ? DataType::unsigned8
                                        : std::is_same_v<T, std::uint16_t> ? DataType::unsigned16
                                                                           : DataType::unsigned32;

// One entry of the object dictionary: what an SDO addresses and a PDO maps (its bit length is
// 8 x size_in_bytes(type)).
struct ObjectEntry {
  canopen::ObjectAddress address;
  DataType type = DataType::unsigned8;
  friend constexpr bool operator==(const ObjectEntry&, const ObjectEntry&) = default;
};

// CiA 402-2 profile objects.
namespace object {

// --- Device control (CiA 402-2, "device control": the PDS finite state automaton and its options) ---
// The last error of the drive, as the CiA 301 EMCY error code (e.g. 3220h under-voltage).
inline constexpr ObjectEntry kErrorCode{{0x603F, 0x00}, DataType::unsigned16};
inline constexpr ObjectEntry kControlword{{0x6040, 0x00}, DataType::unsigned16};  // controlword.h
inline constexpr ObjectEntry kStatusword{{0x6041, 0x00}, DataType::unsigned16};   // statusword.h
// How the drive stops on a quick stop command and where it goes afterwards (state_machine.h,
// QuickStopOption).
inline constexpr ObjectEntry kQuickStopOptionCode{{0x605A, 0x00}, DataType::integer16};
// How the drive stops on transition 8 (Operation enabled -> Ready to switch on, "shutdown"):
// 0 = disable the drive function (the motor coasts), 1 = slow down on the slow-down ramp, then disable.
inline constexpr ObjectEntry kShutdownOptionCode{{0x605B, 0x00}, DataType::integer16};
// How the drive stops on transition 5 (Operation enabled -> Switched on, "disable operation"):
// 0 = disable the drive function, 1 = slow down on the slow-down ramp, then disable.
inline constexpr ObjectEntry kDisableOperationOptionCode{{0x605C, 0x00}, DataType::integer16};
// How the drive stops while controlword bit 8 (halt) is set.
inline constexpr ObjectEntry kHaltOptionCode{{0x605D, 0x00}, DataType::integer16};
// How the drive stops during Fault reaction active (transition 13 -> 14).
inline constexpr ObjectEntry kFaultReactionOptionCode{{0x605E, 0x00}, DataType::integer16};
// Requested and actual mode of operation (modes.h, Mode). The display follows the request once the
// drive has switched; the master checks it before sending set-points of the new mode.
inline constexpr ObjectEntry kModesOfOperation{{0x6060, 0x00}, DataType::integer8};
inline constexpr ObjectEntry kModesOfOperationDisplay{{0x6061, 0x00}, DataType::integer8};

// --- Actual values ---
inline constexpr ObjectEntry kPositionActualValue{{0x6064, 0x00}, DataType::integer32};  // increments
inline constexpr ObjectEntry kVelocityActualValue{{0x606C, 0x00}, DataType::integer32};  // velocity units
inline constexpr ObjectEntry kTorqueActualValue{{0x6077, 0x00}, DataType::integer16};    // per mille of 6076h
// CiA 402: per mille of the motor rated current (6075h). EPOS4: verify; it reports its currents in mA
// in 30D1h (epos4::kCurrentActualValue below), which legbench uses.
inline constexpr ObjectEntry kCurrentActualValue{{0x6078, 0x00}, DataType::integer16};
inline constexpr ObjectEntry kFollowingErrorActualValue{{0x60F4, 0x00}, DataType::integer32};  // increments

// --- Set-points (which mode uses which: modes.h, set_point_objects) ---
inline constexpr ObjectEntry kTargetPosition{{0x607A, 0x00}, DataType::integer32};  // increments
inline constexpr ObjectEntry kTargetVelocity{{0x60FF, 0x00}, DataType::integer32};  // velocity units
inline constexpr ObjectEntry kTargetTorque{{0x6071, 0x00}, DataType::integer16};    // per mille of 6076h
// Feed-forward added by the drive to its own velocity / torque command in the cyclic synchronous modes.
inline constexpr ObjectEntry kVelocityOffset{{0x60B1, 0x00}, DataType::integer32};  // velocity units
inline constexpr ObjectEntry kTorqueOffset{{0x60B2, 0x00}, DataType::integer16};    // per mille of 6076h

// --- Cyclic synchronous modes: the set-point period, value x 10^index s (modes.h, InterpolationPeriod).
// Sub-index 0 holds the number of sub-indices (2), UNSIGNED8.
inline constexpr ObjectEntry kInterpolationTimePeriodValue{{0x60C2, 0x01}, DataType::unsigned8};
inline constexpr ObjectEntry kInterpolationTimeIndex{{0x60C2, 0x02}, DataType::integer8};

// --- Supervision and limits ---
// A following error is reported (statusword bit 13 in pp/csp) when |position demand - actual| exceeds
// the window (increments) for longer than the time-out (ms; EPOS4: verify the time-out).
inline constexpr ObjectEntry kFollowingErrorWindow{{0x6065, 0x00}, DataType::unsigned32};
inline constexpr ObjectEntry kFollowingErrorTimeOut{{0x6066, 0x00}, DataType::unsigned16};
// EPOS4: verify; the EPOS4 limits torque through its output current limit 3001h:02.
inline constexpr ObjectEntry kMaxTorque{{0x6072, 0x00}, DataType::unsigned16};  // per mille of 6076h
inline constexpr ObjectEntry kMotorRatedCurrent{{0x6075, 0x00}, DataType::unsigned32};  // mA
// The reference of every per-mille torque value. CiA 402-2 gives it in mNm; the EPOS4 derives it from
// its motor data (nominal current x torque constant), so read it from the drive to convert exactly.
inline constexpr ObjectEntry kMotorRatedTorque{{0x6076, 0x00}, DataType::unsigned32};
inline constexpr ObjectEntry kMaxMotorSpeed{{0x6080, 0x00}, DataType::unsigned32};  // velocity units
inline constexpr ObjectEntry kQuickStopDeceleration{{0x6085, 0x00}, DataType::unsigned32};

// --- Profile modes (pp, pv) ---
inline constexpr ObjectEntry kProfileVelocity{{0x6081, 0x00}, DataType::unsigned32};
inline constexpr ObjectEntry kProfileAcceleration{{0x6083, 0x00}, DataType::unsigned32};
inline constexpr ObjectEntry kProfileDeceleration{{0x6084, 0x00}, DataType::unsigned32};

// --- Homing (homing.h) ---
// CiA 402: the offset between the home position found by homing and the application's zero.
// EPOS4: verify; the EPOS4 assigns the position at the home position from 30B0h (epos4::kHomePosition).
inline constexpr ObjectEntry kHomeOffset{{0x607C, 0x00}, DataType::integer32};  // increments
inline constexpr ObjectEntry kHomingMethod{{0x6098, 0x00}, DataType::integer8};
inline constexpr ObjectEntry kHomingSpeedSwitchSearch{{0x6099, 0x01}, DataType::unsigned32};
inline constexpr ObjectEntry kHomingSpeedZeroSearch{{0x6099, 0x02}, DataType::unsigned32};
inline constexpr ObjectEntry kHomingAcceleration{{0x609A, 0x00}, DataType::unsigned32};

// --- Device ---
// One bit per mode the drive implements (modes.h, supported_drive_modes_bit).
inline constexpr ObjectEntry kSupportedDriveModes{{0x6502, 0x00}, DataType::unsigned32};

}  // namespace object

// maxon EPOS4 manufacturer-specific objects (EPOS4 Firmware Specification).
namespace epos4 {

// Motor data: nominal (max. continuous) current and output current limit, mA.
inline constexpr ObjectEntry kMotorNominalCurrent{{0x3001, 0x01}, DataType::unsigned32};
inline constexpr ObjectEntry kMotorOutputCurrentLimit{{0x3001, 0x02}, DataType::unsigned32};
// The value position actual value (6064h) takes at the home position; with homing method 37 ("homing on
// the current position") the drive sets 6064h := 30B0h where the motor stands (homing.h).
inline constexpr ObjectEntry kHomePosition{{0x30B0, 0x00}, DataType::integer32};  // increments
// A move the drive makes after the home position is found (not used by homing on the current position).
inline constexpr ObjectEntry kHomeOffsetMoveDistance{{0x30B1, 0x00}, DataType::integer32};  // increments
// Current actual values, mA: averaged, and the instantaneous value.
inline constexpr ObjectEntry kCurrentActualAverageValue{{0x30D1, 0x01}, DataType::integer32};
inline constexpr ObjectEntry kCurrentActualValue{{0x30D1, 0x02}, DataType::integer32};
// Temperatures, INTEGER16 in 0.1 degC (kTemperatureUnit_C), read-only, PDO-mappable: :01 the power stage,
// :02 the motor winding as the drive's thermal motor model estimates it (the I^2 t protection's state).
// Source: the maxon_epos_ethercat_sdk (ETH RSL, EPOS4 firmware) reads exactly these (OD_INDEX_TEMPERATURE
// 0x3201, INT16, x 0.1 degC; 3200h holds the I^2 t levels). The EPOS4 Firmware Specification itself could
// not be consulted when this was written: verify index, sub-index and scaling on the bench's firmware
// before a decision rests on them. legbench judges the winding (:02): that is what a gait's duty heats
// and what limits it; the power stage protects itself (EPOS4 hardware reference: off at 100 degC).
inline constexpr std::uint16_t kTemperatureIndex = 0x3201;
inline constexpr ObjectEntry kPowerStageTemperature{{kTemperatureIndex, 0x01}, DataType::integer16};
inline constexpr ObjectEntry kMotorTemperature{{kTemperatureIndex, 0x02}, DataType::integer16};
inline constexpr std::uint8_t kTemperatureHighestSub = 2;
inline constexpr double kTemperatureUnit_C = 0.1;

}  // namespace epos4

}  // namespace legbench::cia402
