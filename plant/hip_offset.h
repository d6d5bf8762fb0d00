#pragma once
// The bring-up's change of a scenario's hip state (docs/bring-up.md): the hip raised by `lift` above the
// scenario's height, the weight fraction scaled by `weight_scale` (0 = the axis carries the load). x and
// phi are the scenario's. The identity offset (0, 1) leaves the state as it is.

#include <legbench/plant/hip_motion.h>

namespace legbench::plant {

struct HipOffset {
  double lift_m = 0.0;
  double lift_mps = 0.0;
  double lift_mps2 = 0.0;
  double weight_scale = 1.0;
};

inline HipState offset_hip(HipState state, const HipOffset& offset) {
  state.position_m.y() += offset.lift_m;
  state.velocity_mps.y() += offset.lift_mps;
  state.acceleration_mps2.y() += offset.lift_mps2;
  return state;
}

}  // namespace legbench::plant
