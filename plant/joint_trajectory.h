#pragma once
// Desired joint motion: one via-point trajectory per joint (knee, ankle_pf, ankle_ie), in radians.

#include <array>

#include <legbench/plant/leg_parameters.h>
#include <legbench/plant/trajectory.h>

namespace legbench::plant {

struct JointTrajectorySample {
  JointVector q = JointVector::Zero();    // rad
  JointVector qd = JointVector::Zero();   // rad/s
  JointVector qdd = JointVector::Zero();  // rad/s^2
};

class JointTrajectory {
 public:
  // Each joint keeps its own mode and cycle (normally all share the gait cycle).
  JointTrajectory(ViaPointTrajectory knee, ViaPointTrajectory ankle_pf, ViaPointTrajectory ankle_ie);
  explicit JointTrajectory(std::array<ViaPointTrajectory, kJointCount> joints);

  // Allocation-free; the same time mapping as ViaPointTrajectory::sample.
  JointTrajectorySample sample(double t_s) const noexcept;

  const ViaPointTrajectory& joint(Joint j) const { return joints_[static_cast<int>(j)]; }
  const std::array<ViaPointTrajectory, kJointCount>& joints() const { return joints_; }

 private:
  std::array<ViaPointTrajectory, kJointCount> joints_;
};

}  // namespace legbench::plant
