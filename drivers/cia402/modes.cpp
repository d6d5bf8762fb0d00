#include <legbench/drivers/cia402/modes.h>

#include <ostream>

namespace legbench::cia402 {

std::string_view to_string(Mode mode) {
  switch (mode) {
    case Mode::no_mode:
      return "no mode";
    case Mode::profile_position:
      return "profile position (pp)";
    case Mode::velocity:
      return "velocity (vl)";
    case Mode::profile_velocity:
      return "profile velocity (pv)";
    case Mode::profile_torque:
      return "profile torque (tq)";
    case Mode::homing:
      return "homing (hm)";
    case Mode::interpolated_position:
      return "interpolated position (ip)";
    case Mode::cyclic_sync_position:
      return "cyclic synchronous position (csp)";
    case Mode::cyclic_sync_velocity:
      return "cyclic synchronous velocity (csv)";
    case Mode::cyclic_sync_torque:
      return "cyclic synchronous torque (cst)";
  }
  return "?";
}

std::ostream& operator<<(std::ostream& out, Mode mode) { return out << to_string(mode); }

}  // namespace legbench::cia402
