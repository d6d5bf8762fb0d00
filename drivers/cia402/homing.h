#pragma once
// Homing by setting the current position: the joint stands at a known angle (a fixture or a mechanical
// stop of the bench) and the encoder count there is made to mean that angle. Two ways, same result:
//
//   (a) in the master only: keep the drive's count as it is and compute the offset of DriveUnits
//       (increments at joint angle 0) from the position actual value read now: home_offset_for;
//   (b) in the drive: homing method 37 ("homing on the current position", CiA 402-2; 35 in older
//       editions) sets position actual value 6064h := home position where the motor stands. On the
//       EPOS4 the home position is 30B0h (epos4::kHomePosition); write home_position_for(units, angle)
//       there, run homing (mode 6, Operation enabled, a rising edge of controlword bit 4), and the
//       reading afterwards maps to `angle` through `units`. A drive that takes the value from 607Ch
//       (home offset) instead: check its manual for the sign, CiA 402's wording has been read both ways.
//
// (b) gives the drive's own position (and its software position limits) joint meaning, and survives a
// restart of the master, not of the drive (the encoder is incremental); (a) needs no SDO write and no
// mode change.

#include <cstdint>

#include <legbench/drivers/cia402/controlword.h>
#include <legbench/drivers/cia402/drive_units.h>
#include <legbench/drivers/cia402/statusword.h>

namespace legbench::cia402 {

// Homing methods (6098h) for homing on the current position.
inline constexpr std::int8_t kHomingOnCurrentPosition = 37;
inline constexpr std::int8_t kHomingOnCurrentPositionLegacy = 35;  // CiA 402 up to v3; deprecated

// The controlword that starts homing in Operation enabled, mode homing: enable operation + bit 4
// (its rising edge starts; the master sends enable operation without bit 4 first).
inline constexpr Controlword kStartHoming =
    controlword::kEnableOperation | controlword::kHomingOperationStartBit;
static_assert(kStartHoming == 0x001F);

// (a) The DriveUnits offset (increments at joint angle 0) that makes `position_actual` read as
// `joint_angle_rad`. Rounded to the nearest increment, so afterwards
// |position_from_drive(position_actual) - joint_angle_rad| <= half an increment. Saturates when the
// offset does not fit in an INTEGER32.
constexpr Converted<std::int32_t> home_offset_for(const DriveUnits& units, std::int32_t position_actual,
                                                  double joint_angle_rad) {
  return round_to_drive<std::int32_t>(static_cast<double>(position_actual) -
                                      joint_angle_rad * units.increments_per_joint_rad());
}

// (a) `units` homed: the offset from home_offset_for, or `units` unchanged when it saturates.
constexpr Converted<DriveUnits> homed(DriveUnits units, std::int32_t position_actual,
                                      double joint_angle_rad) {
  const Converted<std::int32_t> offset = home_offset_for(units, position_actual, joint_angle_rad);
  if (offset.ok()) units.home_offset_increments = offset.value;
  return {units, offset.status};
}

// (b) The home position (EPOS4 30B0h) for homing method 37: after homing, position actual value reads
// this where the joint stands, which `units` (with its offset) maps to `joint_angle_rad`. With a zero
// offset this puts the drive's zero at the joint's zero.
constexpr Converted<std::int32_t> home_position_for(const DriveUnits& units, double joint_angle_rad) {
  return position_to_drive(units, joint_angle_rad);
}

// Homing status in the statusword (CiA 402-2 homing mode, bits 13 homing error, 12 homing attained,
// 10 target reached).
enum class HomingStatus : std::uint8_t {
  in_progress,                  // 0 0 0
  interrupted_or_not_started,   // 0 0 1
  attained_target_not_reached,  // 0 1 0
  completed,                    // 0 1 1
  error_velocity_not_zero,      // 1 0 0
  error_velocity_zero,          // 1 0 1
  reserved,                     // 1 1 x
};

constexpr HomingStatus decode_homing_status(Statusword statusword) {
  const bool error = (statusword & statusword::kHomingErrorBit) != 0;
  const bool attained = (statusword & statusword::kHomingAttainedBit) != 0;
  const bool target_reached = (statusword & statusword::kTargetReachedBit) != 0;
  if (error) {
    if (attained) return HomingStatus::reserved;
    return target_reached ? HomingStatus::error_velocity_zero : HomingStatus::error_velocity_not_zero;
  }
  if (attained) return target_reached ? HomingStatus::completed : HomingStatus::attained_target_not_reached;
  return target_reached ? HomingStatus::interrupted_or_not_started : HomingStatus::in_progress;
}

}  // namespace legbench::cia402
