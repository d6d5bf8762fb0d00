#pragma once
// Modes of operation (6060h / 6061h, CiA 402-2 / IEC 61800-7-201 "Modes of operation"), the objects
// each mode takes its set-points from, the supported-drive-modes bits (6502h), and the coding of the
// interpolation time period (60C2h) of the cyclic synchronous modes.

#include <array>
#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <span>
#include <string_view>

#include <legbench/drivers/cia402/objects.h>

namespace legbench::cia402 {

// 6060h values (INTEGER8; negative values are manufacturer-specific). The EPOS4 implements pp, pv, hm,
// csp, csv and cst.
enum class Mode : std::int8_t {
  no_mode = 0,
  profile_position = 1,        // pp
  velocity = 2,                // vl
  profile_velocity = 3,        // pv
  profile_torque = 4,          // tq
  homing = 6,                  // hm
  interpolated_position = 7,   // ip
  cyclic_sync_position = 8,    // csp: the master sends a position every SYNC; the drive closes all loops
  cyclic_sync_velocity = 9,    // csv: ... a velocity; the position loop is the master's
  cyclic_sync_torque = 10,     // cst: ... a torque; all motion loops are the master's
};

std::string_view to_string(Mode mode);
std::ostream& operator<<(std::ostream& out, Mode mode);

// A 6060h / 6061h value as a mode this profile defines; nullopt for reserved and manufacturer-specific
// values.
constexpr std::optional<Mode> mode_from_raw(std::int8_t raw) {
  switch (raw) {
    case 0:
    case 1:
    case 2:
    case 3:
    case 4:
    case 6:
    case 7:
    case 8:
    case 9:
    case 10:
      return static_cast<Mode>(raw);
    default:
      return std::nullopt;
  }
}

constexpr bool is_cyclic_synchronous(Mode mode) {
  return mode == Mode::cyclic_sync_position || mode == Mode::cyclic_sync_velocity ||
         mode == Mode::cyclic_sync_torque;
}

// Supported drive modes (6502h, UNSIGNED32): one bit per mode (CiA 402-2: bit 0 pp, 1 vl, 2 pv, 3 tq,
// 4 reserved, 5 hm, 6 ip, 7 csp, 8 csv, 9 cst; 16-31 manufacturer-specific). 0 for no_mode.
constexpr std::uint32_t supported_drive_modes_bit(Mode mode) {
  switch (mode) {
    case Mode::no_mode:
      return 0;
    case Mode::profile_position:
      return 1u << 0;
    case Mode::velocity:
      return 1u << 1;
    case Mode::profile_velocity:
      return 1u << 2;
    case Mode::profile_torque:
      return 1u << 3;
    case Mode::homing:
      return 1u << 5;
    case Mode::interpolated_position:
      return 1u << 6;
    case Mode::cyclic_sync_position:
      return 1u << 7;
    case Mode::cyclic_sync_velocity:
      return 1u << 8;
    case Mode::cyclic_sync_torque:
      return 1u << 9;
  }
  return 0;
}

constexpr bool supports(std::uint32_t supported_drive_modes, Mode mode) {
  const std::uint32_t bit = supported_drive_modes_bit(mode);
  return bit != 0 && (supported_drive_modes & bit) != 0;
}

// --- Set-points per mode ---
// The first object is the mode's target; the others are feed-forward offsets the drive adds to its own
// command (CiA 402-2 csp / csv / cst: the velocity offset 60B1h and the torque offset 60B2h). In csp the
// drive's position loop sees target position 607Ah, its velocity loop gets 60B1h as velocity
// feed-forward and its current loop 60B2h as torque feed-forward: the plant model's inverse dynamics
// go into 60B2h.
namespace detail {
inline constexpr std::array<ObjectEntry, 3> kCspSetPoints{object::kTargetPosition, object::kVelocityOffset,
                                                           object::kTorqueOffset};
inline constexpr std::array<ObjectEntry, 3> kCsvSetPoints{object::kTargetVelocity, object::kVelocityOffset,
                                                           object::kTorqueOffset};
inline constexpr std::array<ObjectEntry, 2> kCstSetPoints{object::kTargetTorque, object::kTorqueOffset};
inline constexpr std::array<ObjectEntry, 1> kPpSetPoints{object::kTargetPosition};
inline constexpr std::array<ObjectEntry, 1> kVelocitySetPoints{object::kTargetVelocity};
inline constexpr std::array<ObjectEntry, 1> kTqSetPoints{object::kTargetTorque};
}  // namespace detail

// The objects a mode takes its set-points from; empty for no_mode and homing (homing is configured by
// 6098h and started by controlword bit 4, see homing.h). Not modelled, empty: vl (target 6042h) and ip
// (interpolation data record 60C1h).
constexpr std::span<const ObjectEntry> set_point_objects(Mode mode) {
  switch (mode) {
    case Mode::cyclic_sync_position:
      return detail::kCspSetPoints;
    case Mode::cyclic_sync_velocity:
      return detail::kCsvSetPoints;
    case Mode::cyclic_sync_torque:
      return detail::kCstSetPoints;
    case Mode::profile_position:
      return detail::kPpSetPoints;
    case Mode::profile_velocity:
      return detail::kVelocitySetPoints;
    case Mode::profile_torque:
      return detail::kTqSetPoints;
    case Mode::no_mode:
    case Mode::velocity:
    case Mode::homing:
    case Mode::interpolated_position:
      return {};
  }
  return {};
}

// --- Interpolation time period (60C2h) ---
// The period of the cyclic set-points is value x 10^index seconds: sub-index 1 the value (UNSIGNED8),
// sub-index 2 the index (INTEGER8). 2 ms = {2, -3}. The EPOS4 works in milliseconds (index -3), so
// whole milliseconds are always coded with index -3; other periods with the coarsest index that codes
// them exactly.
struct InterpolationPeriod {
  std::uint8_t value = 0;
  std::int8_t index = 0;
  friend constexpr bool operator==(const InterpolationPeriod&, const InterpolationPeriod&) = default;
};

inline constexpr std::int8_t kMillisecondIndex = -3;
inline constexpr std::int8_t kFinestIndex = -9;  // nanoseconds: the finest a std::chrono::nanoseconds holds
inline constexpr std::int8_t kCoarsestIndex = 2;  // 255 x 100 s: far beyond any SYNC period

namespace detail {
constexpr std::int64_t nanoseconds_per_unit(std::int8_t index) {  // 10^(index + 9), index in [-9, 2]
  std::int64_t unit = 1;
  for (int i = kFinestIndex; i < index; ++i) unit *= 10;
  return unit;
}
}  // namespace detail

// The 60C2h coding of `period`; nullopt when no value 1-255 with an index in [-9, 2] codes it exactly
// (zero, negative, or e.g. 256 ms).
constexpr std::optional<InterpolationPeriod> encode_interpolation_period(std::chrono::nanoseconds period) {
  const std::int64_t ns = period.count();
  if (ns <= 0) return std::nullopt;
  const auto try_index = [ns](std::int8_t index) -> std::optional<InterpolationPeriod> {
    const std::int64_t unit = detail::nanoseconds_per_unit(index);
    if (ns % unit != 0 || ns / unit > 255) return std::nullopt;
    return InterpolationPeriod{static_cast<std::uint8_t>(ns / unit), index};
  };
  if (const auto ms = try_index(kMillisecondIndex)) return ms;
  for (int index = kCoarsestIndex; index >= kFinestIndex; --index) {
    if (const auto coded = try_index(static_cast<std::int8_t>(index))) return coded;
  }
  return std::nullopt;
}

// The period a 60C2h pair codes; nullopt for an index outside [-9, 2] (not representable in
// nanoseconds, or not a plausible period).
constexpr std::optional<std::chrono::nanoseconds> decode_interpolation_period(InterpolationPeriod coded) {
  if (coded.index < kFinestIndex || coded.index > kCoarsestIndex) return std::nullopt;
  return std::chrono::nanoseconds{coded.value * detail::nanoseconds_per_unit(coded.index)};
}

}  // namespace legbench::cia402
