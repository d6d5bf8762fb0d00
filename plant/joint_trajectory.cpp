#include <legbench/plant/joint_trajectory.h>

#include <utility>

namespace legbench::plant {

JointTrajectory::JointTrajectory(ViaPointTrajectory knee, ViaPointTrajectory ankle_pf, ViaPointTrajectory ankle_ie)
    : joints_{std::move(knee), std::move(ankle_pf), std::move(ankle_ie)} {}

JointTrajectory::JointTrajectory(std::array<ViaPointTrajectory, kJointCount> joints) : joints_(std::move(joints)) {}

JointTrajectorySample JointTrajectory::sample(double t_s) const noexcept {
  JointTrajectorySample out;
  for (int i = 0; i < kJointCount; ++i) {
    const TrajectorySample s = joints_[i].sample(t_s);
    out.q[i] = s.value;
    out.qd[i] = s.rate;
    out.qdd[i] = s.acceleration;
  }
  return out;
}

}  // namespace legbench::plant
