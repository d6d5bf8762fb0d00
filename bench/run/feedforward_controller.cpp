#include "bench/run/feedforward_controller.h"

#include "plant/newton_euler.h"

namespace legbench::bench {

DriveUnitSet make_drive_unit_set(const plant::DriveSet& drives) {
  DriveUnitSet units;
  for (int j = 0; j < plant::kJointCount; ++j) units[j] = cia402::make_drive_units(drives[j]);
  return units;
}

FeedforwardController::FeedforwardController(const plant::LegModel& model, const plant::DriveSet& drives,
                                             const DriveUnitSet& units)
    : model_(model), drives_(drives), units_(units) {}

const DriveSetPoints& FeedforwardController::compute(const JointReference& reference, const plant::HipState& hip,
                                                     bool feedforward) noexcept {
  joint_torque_Nm_ = feedforward ? plant::newton_euler_torques(model_, reference.q, reference.qd, reference.qdd, hip)
                                 : plant::JointVector::Zero();
  for (int j = 0; j < plant::kJointCount; ++j) {
    const auto position = cia402::position_to_drive(units_[j], reference.q[j]);
    const double motor_Nm = plant::motor_torque_Nm(drives_[j], joint_torque_Nm_[j], reference.qd[j]);
    const auto torque = cia402::motor_torque_to_drive(units_[j], motor_Nm);
    set_points_[j] = {position.value, torque.value, !position.ok() || !torque.ok()};
  }
  return set_points_;
}

const DriveSetPoints& FeedforwardController::hold(const plant::JointVector& q_rad) noexcept {
  JointReference still;
  still.q = q_rad;
  return compute(still, plant::HipState{}, false);
}

}  // namespace legbench::bench
