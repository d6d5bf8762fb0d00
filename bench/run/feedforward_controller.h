#pragma once
// The daemon's controller, cyclic synchronous position with model feed-forward: each cycle the joint
// reference (angle, speed, acceleration) becomes, per drive,
//   607Ah target position  = the reference angle in increments (cia402/drive_units.h, with the homing
//                            offset of each drive's units);
//   60B2h torque offset    = the inverse dynamics of the free leg at the reference, with the hip motion
//                            (plant::newton_euler_torques on the model with the drives' reflected
//                            inertia), taken to the motor through the drive train by power flow
//                            (plant::motor_torque_Nm: / eta when the motor drives, x eta when the joint
//                            back-drives it) and sent in per mille of the rated torque.
// The drive closes its own loops around these (position -> velocity -> current): the feed-forward
// carries the torque the motion needs, the loops only the disturbance (ground contact, model error).
// Contact forces are not in the feed-forward: the daemon does not know them on a real bench.
//
// Saturation: a value that does not fit its object is clamped and reported (the supervisor's soft
// limits keep targets in range; a clamped torque offset is a sign of a trajectory the drive cannot do).
// No allocation; noexcept after construction.

#include <array>

#include "bench/run/pose_ramp.h"
#include "drivers/cia402/drive_units.h"
#include "plant/drive_parameters.h"
#include "plant/hip_motion.h"
#include "plant/leg_model.h"

namespace legbench::bench {

struct DriveSetPoint {
  std::int32_t target_position = 0;  // 607Ah, increments
  std::int16_t torque_offset = 0;    // 60B2h, per mille of the rated torque
  bool saturated = false;            // either value was clamped
};
using DriveSetPoints = std::array<DriveSetPoint, plant::kJointCount>;
using DriveUnitSet = std::array<cia402::DriveUnits, plant::kJointCount>;

// The units of each drive of `drives`, not homed (offset 0).
DriveUnitSet make_drive_unit_set(const plant::DriveSet& drives);

class FeedforwardController {
 public:
  // `model` and `drives` are copied. The model should carry the drives' reflected inertia (armature),
  // which the motors must accelerate too.
  FeedforwardController(const plant::LegModel& model, const plant::DriveSet& drives, const DriveUnitSet& units);

  void set_units(int joint, const cia402::DriveUnits& units) { units_[joint] = units; }
  const cia402::DriveUnits& units(int joint) const { return units_[joint]; }
  const DriveUnitSet& units() const { return units_; }

  // feedforward false: torque offsets 0 (position loops alone, e.g. while holding a pose).
  const DriveSetPoints& compute(const JointReference& reference, const plant::HipState& hip, bool feedforward) noexcept;
  // Holding a measured pose: targets at the angles, no feed-forward.
  const DriveSetPoints& hold(const plant::JointVector& q_rad) noexcept;

  const DriveSetPoints& set_points() const { return set_points_; }
  // The joint torques of the latest compute() (N m at the joint, before the drive train).
  const plant::JointVector& joint_torque_Nm() const { return joint_torque_Nm_; }
  const plant::LegModel& model() const { return model_; }

 private:
  plant::LegModel model_;
  plant::DriveSet drives_;
  DriveUnitSet units_;
  DriveSetPoints set_points_{};
  plant::JointVector joint_torque_Nm_ = plant::JointVector::Zero();
};

}  // namespace legbench::bench
