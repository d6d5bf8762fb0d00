#pragma once
// THE conversion between joint quantities in SI units and the units of an EPOS4-class drive, shared by
// the master (set-points out, actual values in) and the drive emulator (which must answer in the same
// units), so that both sides round the same way. Built once from a drive train's numbers
// (DriveTrainNumbers, make_drive_units: plain numbers, so that the profile knows no plant model;
// bench/config/drive_data_units.h fills them from plant::DriveParameters); every conversion
// is then a pure, constexpr, allocation-free function.
//
//   quantity   drive unit (objects)                          joint side   drive value
//   position   increments at the motor (6064h 607Ah 30B0h)   rad          offset + q c N / (2 pi)
//   velocity   rpm at the motor (606Ch 60FFh 60B1h 6080h)    rad/s        qd N 60 / (2 pi) / u_v
//   torque     per mille of the motor rated torque           N m          1000 tau / (N tau_rated)
//              (6071h 6077h 60B2h 6072h)
//   current    mA (EPOS4 30D1h)                              A            1000 I
//
//   c = quadrature counts per motor turn (4 x encoder lines: the drive counts every edge of A and B),
//   N = total ratio motor : joint (gearhead x linkage, plant::total_ratio), u_v = one velocity unit in
//   rpm (EPOS4 default 1 rpm; 0.1 for its deci-rpm setting), tau_rated = the motor rated torque (6076h),
//   offset = the increments at joint angle 0 (set by homing, homing.h).
//
// The conversion is KINEMATIC: joint torque = motor torque x N, with no efficiency. A torque in per
// mille is a motor torque; what reaches the joint is less by the gearhead and linkage efficiency when
// the motor drives the joint, and more when the joint back-drives it. That is physics, and lives where
// the physics is (plant::motor_torque_Nm, the emulator's drive train): a controller that wants a joint
// torque through a lossy train computes the motor torque with plant::motor_torque_Nm and sends it with
// motor_torque_to_drive; torque_to_drive is the lossless reading.
//
// Rounding and saturation, the same for every conversion to the drive: the exact value is rounded to
// the nearest integer, halves away from zero (2.5 -> 3, -2.5 -> -3); a result outside the integer type's
// range is clamped to its end (status clamped_high / clamped_low), and NaN gives 0 (status
// not_a_number). Unsigned limits clamp negative inputs to 0. The master decides what a saturated
// set-point means (the supervisor treats it as a fault); the emulator reports clamped actual values as
// the real drive would: at the end of the range.

#include <cstdint>
#include <iosfwd>
#include <limits>
#include <numbers>
#include <string>
#include <string_view>

namespace legbench::cia402 {

inline constexpr double kTwoPi = 2.0 * std::numbers::pi;
inline constexpr double kSecondsPerMinute = 60.0;
inline constexpr double kPerMille = 1000.0;
inline constexpr double kMilliPerUnit = 1000.0;

// The drive-unit data of one joint.
struct DriveUnits {
  double increments_per_motor_turn = 0.0;  // quadrature counts: 4 x encoder lines
  double total_ratio = 1.0;                // motor : joint speed ratio
  double rated_torque_Nm = 0.0;            // motor rated torque: 1000 per mille
  double velocity_unit_rpm = 1.0;          // one drive velocity unit, motor rpm
  std::int32_t home_offset_increments = 0;  // position actual value at joint angle 0
  friend constexpr bool operator==(const DriveUnits&, const DriveUnits&) = default;

  // The same expression, in the same order, as plant::joint_counts_per_rad.
  constexpr double increments_per_joint_rad() const {
    return increments_per_motor_turn * total_ratio / kTwoPi;
  }
  constexpr double velocity_units_per_joint_radps() const {
    return total_ratio * kSecondsPerMinute / kTwoPi / velocity_unit_rpm;
  }
  constexpr double permille_per_motor_Nm() const { return kPerMille / rated_torque_Nm; }
  constexpr double permille_per_joint_Nm() const { return kPerMille / (rated_torque_Nm * total_ratio); }
};

// What the drive units of one joint follow from.
struct DriveTrainNumbers {
  std::string joint;                              // names the drive in errors
  double quadrature_counts_per_motor_turn = 0.0;  // 4 x encoder lines
  double total_ratio = 0.0;                       // motor : joint speed ratio (gearhead x linkage)
  double rated_torque_Nm = 0.0;                   // the motor's: 1000 per mille
};

// The drive units of a drive train: quadrature counts per turn, total ratio and, as the rated torque,
// the motor's nominal (max. continuous) torque from drives.yaml. A real drive reports its own rated
// torque in 6076h, which may differ (derived from torque constant x nominal current it would be
// 29.3 mNm/A x 4.26 A = 124.8 mNm for the DCX 35 L, not the catalogue's 120 mNm): set rated_torque_Nm
// from the drive to convert exactly as it does.
// Throws std::invalid_argument naming the joint, the field and the value when a factor is not a
// positive finite number.
DriveUnits make_drive_units(const DriveTrainNumbers& drive, std::int32_t home_offset_increments = 0);

enum class ConversionStatus : std::uint8_t {
  in_range,      // rounded to nearest, within the type
  clamped_high,  // above the type's maximum: the maximum
  clamped_low,   // below the type's minimum: the minimum
  not_a_number,  // NaN in: 0 out
};

std::string_view to_string(ConversionStatus status);
std::ostream& operator<<(std::ostream& out, ConversionStatus status);

// A value in drive units and how it was obtained.
template <class T>
struct Converted {
  T value{};
  ConversionStatus status = ConversionStatus::in_range;
  constexpr bool ok() const { return status == ConversionStatus::in_range; }
  constexpr bool saturated() const {
    return status == ConversionStatus::clamped_high || status == ConversionStatus::clamped_low;
  }
  friend constexpr bool operator==(const Converted&, const Converted&) = default;
};

// Round to nearest (halves away from zero) and clamp to T, as described above.
template <class T>
constexpr Converted<T> round_to_drive(double exact) {
  using Limits = std::numeric_limits<T>;
  if (exact != exact) return {T{0}, ConversionStatus::not_a_number};
  // The halfway points beyond the ends round out of range; both are exact doubles for 8-32-bit T.
  constexpr double kAboveMax = static_cast<double>(Limits::max()) + 0.5;
  constexpr double kBelowMin = static_cast<double>(Limits::min()) - 0.5;
  if (exact >= kAboveMax) return {Limits::max(), ConversionStatus::clamped_high};
  if (exact <= kBelowMin) return {Limits::min(), ConversionStatus::clamped_low};
  auto whole = static_cast<std::int64_t>(exact);               // toward zero
  const double fraction = exact - static_cast<double>(whole);  // exact: here |exact| < 2^32
  if (fraction >= 0.5) {
    ++whole;
  } else if (fraction <= -0.5) {
    --whole;
  }
  return {static_cast<T>(whole), ConversionStatus::in_range};
}

// --- Position: joint angle (rad) <-> increments at the motor (INTEGER32) ---
constexpr Converted<std::int32_t> position_to_drive(const DriveUnits& units, double joint_angle_rad) {
  return round_to_drive<std::int32_t>(static_cast<double>(units.home_offset_increments) +
                                      joint_angle_rad * units.increments_per_joint_rad());
}
constexpr double position_from_drive(const DriveUnits& units, std::int32_t increments) {
  const std::int64_t from_zero =
      static_cast<std::int64_t>(increments) - static_cast<std::int64_t>(units.home_offset_increments);
  return static_cast<double>(from_zero) / units.increments_per_joint_rad();
}
// A span of joint angle (no offset), e.g. the following error window 6065h (UNSIGNED32).
constexpr Converted<std::uint32_t> position_span_to_drive(const DriveUnits& units, double span_rad) {
  return round_to_drive<std::uint32_t>(span_rad * units.increments_per_joint_rad());
}

// --- Velocity: joint velocity (rad/s) <-> motor velocity units (INTEGER32, EPOS4 default rpm) ---
constexpr Converted<std::int32_t> velocity_to_drive(const DriveUnits& units, double joint_velocity_radps) {
  return round_to_drive<std::int32_t>(joint_velocity_radps * units.velocity_units_per_joint_radps());
}
constexpr double velocity_from_drive(const DriveUnits& units, std::int32_t velocity_units) {
  return static_cast<double>(velocity_units) / units.velocity_units_per_joint_radps();
}
// A speed limit, e.g. max. motor speed 6080h (UNSIGNED32).
constexpr Converted<std::uint32_t> velocity_limit_to_drive(const DriveUnits& units,
                                                           double joint_speed_radps) {
  return round_to_drive<std::uint32_t>(joint_speed_radps * units.velocity_units_per_joint_radps());
}

// --- Torque: joint torque (N m) <-> per mille of the motor rated torque (INTEGER16), kinematic ---
constexpr Converted<std::int16_t> torque_to_drive(const DriveUnits& units, double joint_torque_Nm) {
  return round_to_drive<std::int16_t>(joint_torque_Nm * units.permille_per_joint_Nm());
}
constexpr double torque_from_drive(const DriveUnits& units, std::int16_t permille) {
  return static_cast<double>(permille) / units.permille_per_joint_Nm();
}
// The same for a torque at the motor shaft (N m), e.g. from plant::motor_torque_Nm.
constexpr Converted<std::int16_t> motor_torque_to_drive(const DriveUnits& units, double motor_torque_Nm) {
  return round_to_drive<std::int16_t>(motor_torque_Nm * units.permille_per_motor_Nm());
}
constexpr double motor_torque_from_drive(const DriveUnits& units, std::int16_t permille) {
  return static_cast<double>(permille) / units.permille_per_motor_Nm();
}
// A torque limit at the joint, e.g. max. torque 6072h (UNSIGNED16).
constexpr Converted<std::uint16_t> torque_limit_to_drive(const DriveUnits& units, double joint_torque_Nm) {
  return round_to_drive<std::uint16_t>(joint_torque_Nm * units.permille_per_joint_Nm());
}

// --- Current: motor current (A) <-> mA (INTEGER32, EPOS4 30D1h) ---
constexpr Converted<std::int32_t> current_to_drive(double current_A) {
  return round_to_drive<std::int32_t>(current_A * kMilliPerUnit);
}
constexpr double current_from_drive(std::int32_t current_mA) {
  return static_cast<double>(current_mA) / kMilliPerUnit;
}

}  // namespace legbench::cia402
