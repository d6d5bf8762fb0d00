#pragma once
// A scenario's motion seen through a warped clock (time_warp.h): the joint reference and the hip state
// at scenario time tau, with velocities and accelerations by the chain rule
//   x' = rate x_s'(tau),   x'' = rate_per_s x_s'(tau) + rate^2 x_s''(tau).
// The daemon uses it for its targets and feed-forward; the drive emulator's hip (a hip-motion robot
// that follows the scenario time the daemon sends it) uses WarpedHipMotion. Allocation-free.

#include <legbench/plant/hip_motion.h>
#include <legbench/plant/hip_offset.h>
#include <legbench/plant/joint_trajectory.h>
#include <legbench/plant/time_warp.h>

namespace legbench::plant {

JointTrajectorySample warped(const JointTrajectory& trajectory, const WarpSample& warp) noexcept;
HipState warped(const HipMotionSource& hip, const WarpSample& warp);

// A HipMotionSource whose clock is set from outside: at(t) is the source at scenario time
// tau + rate (t - t_set) (extrapolated within a period at the last rate), the derivatives scaled as
// above. Before the first set() it holds the source's pose at tau = 0, at rest.
class WarpedHipMotion final : public HipMotionSource {
 public:
  explicit WarpedHipMotion(const HipMotionSource& source) : source_(source) {}  // referenced

  // At time t_s (the simulation's clock) the scenario time is warp.tau_s, advancing at warp.rate.
  void set(double t_s, const WarpSample& warp) noexcept {
    t_set_s_ = t_s;
    warp_ = warp;
  }
  const WarpSample& warp() const { return warp_; }
  // The bring-up's offset (hip_offset.h) from time t_s on, its lift extrapolated with its rate; the
  // acceleration is the change of rate since the last set, over the time between (the robot has no
  // other). Before the first set: none (the identity), unless the owner sets one before the plant starts.
  void set_offset(double t_s, const HipOffset& offset) noexcept;
  const HipOffset& offset() const { return offset_; }

  HipState at(double t_s) const override;
  double weight_fraction(double t_s) const override;

 private:
  WarpSample extrapolated(double t_s) const noexcept;

  const HipMotionSource& source_;
  double t_set_s_ = 0.0;
  WarpSample warp_{};
  double t_offset_s_ = 0.0;
  HipOffset offset_{};
};

}  // namespace legbench::plant
