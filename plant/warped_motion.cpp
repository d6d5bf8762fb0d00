#include "plant/warped_motion.h"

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

HipState WarpedHipMotion::at(double t_s) const { return warped(source_, extrapolated(t_s)); }

double WarpedHipMotion::weight_fraction(double t_s) const { return source_.weight_fraction(extrapolated(t_s).tau_s); }

}  // namespace legbench::plant
