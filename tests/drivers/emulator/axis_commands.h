#pragma once
// The csp command the physics tests give an axis: enabled, target position, and the 60B1h / 60B2h
// feed-forwards, all in drive units.

#include <cstdint>

#include <legbench/drivers/emulator/drive_axis.h>

namespace legbench::emulator::test {

inline AxisCommand csp(std::int32_t target, std::int32_t velocity_offset = 0, std::int16_t torque_offset = 0) {
  AxisCommand c;
  c.enabled = true;
  c.set_points.mode = cia402::Mode::cyclic_sync_position;
  c.set_points.target_position = target;
  c.set_points.velocity_offset = velocity_offset;
  c.set_points.torque_offset = torque_offset;
  return c;
}

}  // namespace legbench::emulator::test
