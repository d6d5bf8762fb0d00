#include <legbench/bench/run/feedforward_model.h>

#include <legbench/plant/newton_euler.h>

namespace legbench::bench {

plant::LegParameters with_drive_armature(plant::LegParameters leg, const plant::DriveSet& drives) {
  leg.reflected_inertia_kgm2 = plant::reflected_inertias_kgm2(drives);
  return leg;
}

double drive_torque_Nm(const plant::DriveParameters& drive, double joint_torque_Nm, double joint_speed_radps) noexcept {
  return plant::total_ratio(drive) * plant::blended_motor_torque_Nm(drive, joint_torque_Nm, joint_speed_radps);
}

FeedforwardModel::FeedforwardModel(const plant::LegParameters& leg, const plant::DriveSet& drives)
    : model_(plant::LegModel::build(with_drive_armature(leg, drives))), drives_(drives) {}

const Feedforward& FeedforwardModel::compute(const plant::JointTrajectorySample& reference,
                                             const plant::HipState& hip) noexcept {
  return compute(reference, hip, plant::JointVector::Zero());
}

const Feedforward& FeedforwardModel::compute(const plant::JointTrajectorySample& reference, const plant::HipState& hip,
                                             const plant::JointVector& external_joint_torque_Nm) noexcept {
  latest_.joint_torque_Nm =
      plant::newton_euler_torques(model_, reference.q, reference.qd, reference.qdd, hip) - external_joint_torque_Nm;
  for (int j = 0; j < plant::kJointCount; ++j) {
    latest_.drive_torque_Nm[j] = drive_torque_Nm(drives_[j], latest_.joint_torque_Nm[j], reference.qd[j]);
  }
  return latest_;
}

}  // namespace legbench::bench
