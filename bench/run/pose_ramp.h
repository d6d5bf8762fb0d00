#pragma once
// A rest-to-rest move of the three joints from one pose to another: the ramp of the daemon's "ramp"
// phases (from wherever the leg stands after enabling to the scenario's start pose, so that nothing
// jumps). All joints share one duration, set by the joint that needs longest at its speed limit, and
// follow the quintic s(u) = 10 u^3 - 15 u^4 + 6 u^5 (zero velocity and acceleration at both ends; peak
// speed 15/8 of the mean).

#include <array>

#include <legbench/plant/joint_trajectory.h>
#include <legbench/plant/leg_parameters.h>

namespace legbench::bench {

// What the loop's targets are made of: angles, speeds and accelerations of the three joints.
using JointReference = plant::JointTrajectorySample;

class PoseRamp {
 public:
  // max_speed_radps: per joint, > 0. The duration is at least min_duration_s (> 0).
  // std::invalid_argument for a limit <= 0 or a non-finite pose.
  PoseRamp(const plant::JointVector& from, const plant::JointVector& to, const plant::JointVector& max_speed_radps,
           double min_duration_s);

  JointReference at(double t_s) const noexcept;  // clamped to [0, duration]
  double duration_s() const { return duration_s_; }
  const plant::JointVector& from() const { return from_; }
  const plant::JointVector& to() const { return to_; }

 private:
  plant::JointVector from_;
  plant::JointVector to_;
  double duration_s_ = 0.0;
};

inline constexpr double kQuinticPeakSpeedFactor = 15.0 / 8.0;

}  // namespace legbench::bench
