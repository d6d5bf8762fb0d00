#include <legbench/plant/warped_motion.h>

namespace legbench::plant {

JointTrajectorySample warped(const JointTrajectory& trajectory, const WarpSample& warp) noexcept {
  const JointTrajectorySample s = trajectory.sample(warp.tau_s);
  return {s.q, warp.rate * s.qd, warp.rate_per_s * s.qd + warp.rate * warp.rate * s.qdd};
}

HipState warped(const HipMotionSource& hip, const WarpSample& warp) {
  const HipState s = hip.at(warp.tau_s);
  const double r = warp.rate;
  const double rd = warp.rate_per_s;
  HipState out;
  out.position_m = s.position_m;
  out.velocity_mps = r * s.velocity_mps;
  out.acceleration_mps2 = rd * s.velocity_mps + r * r * s.acceleration_mps2;
  out.thigh_rad = s.thigh_rad;
  out.thigh_radps = r * s.thigh_radps;
  out.thigh_radps2 = rd * s.thigh_radps + r * r * s.thigh_radps2;
  return out;
}

WarpSample WarpedHipMotion::extrapolated(double t_s) const noexcept {
  const double dt = t_s - t_set_s_;
  WarpSample w = warp_;
  w.tau_s += warp_.rate * dt + 0.5 * warp_.rate_per_s * dt * dt;
  w.rate += warp_.rate_per_s * dt;
  if (w.rate < 0.0) w.rate = 0.0;  // the end of a lead-out: at rest, not backwards
  return w;
}

void WarpedHipMotion::set_offset(double t_s, const HipOffset& offset) noexcept {
  const double dt = t_s - t_offset_s_;
  HipOffset next = offset;
  next.lift_mps2 = dt > 0.0 ? (offset.lift_mps - offset_.lift_mps) / dt : 0.0;
  // Rest to rest: once the lift has stopped moving, no acceleration is left over from the last change.
  if (offset.lift_mps == 0.0 && offset_.lift_mps == 0.0) next.lift_mps2 = 0.0;
  offset_ = next;
  t_offset_s_ = t_s;
}

HipState WarpedHipMotion::at(double t_s) const {
  const double dt = t_s - t_offset_s_;
  HipOffset now = offset_;
  now.lift_m += offset_.lift_mps * dt + 0.5 * offset_.lift_mps2 * dt * dt;
  now.lift_mps += offset_.lift_mps2 * dt;
  return offset_hip(warped(source_, extrapolated(t_s)), now);
}

double WarpedHipMotion::weight_fraction(double t_s) const {
  const double w = offset_.weight_scale * source_.weight_fraction(extrapolated(t_s).tau_s);
  return w < 0.0 ? 0.0 : (w > 1.0 ? 1.0 : w);
}

}  // namespace legbench::plant
