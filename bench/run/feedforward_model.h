#pragma once
// The model feed-forward of the daemon's cyclic synchronous position control: the torque a joint
// reference (angle, speed, acceleration) needs, from the inverse dynamics of the free leg with the hip
// motion (plant::newton_euler_torques, on a model with the drives' reflected inertia: the motors must
// accelerate their rotors too), and that torque as the drive must be asked for it.
//
// Why two torques: the drive's torque offset 60B2h is a MOTOR torque (per mille of its rated torque),
// and the drive train between motor and joint loses power (gearhead and linkage efficiency eta): to put
// tau on the joint the motor must give tau / (N eta) when it drives the joint, and only tau eta / N when
// the joint back-drives it (plant::motor_torque_Nm; blended near standstill as the emulated train is,
// plant::blended_motor_torque_Nm). The blend is chosen for the feed-forward too, not only for the model
// check: holding a joint still, a real train's static friction leaves the holding motor torque anywhere
// between tau eta / N and tau / (N eta), and tau / N (what the blend gives at standstill) is inside that
// band, where the hard switch would take its upper end. The drive's own loops close the rest.
// The drive units module converts kinematically
// (cia402::torque_to_drive: joint torque / N), so the controller hands it drive_torque_Nm =
// N x motor torque, the joint torque a lossless train would need for the same motor torque.
// Contact forces are not in the feed-forward: the daemon does not know them on a real bench.
// No allocation; noexcept after construction.

#include <legbench/plant/drive_parameters.h>
#include <legbench/plant/hip_motion.h>
#include <legbench/plant/joint_trajectory.h>
#include <legbench/plant/leg_model.h>

namespace legbench::bench {

struct Feedforward {
  plant::JointVector joint_torque_Nm = plant::JointVector::Zero();  // what the joint needs
  plant::JointVector drive_torque_Nm = plant::JointVector::Zero();  // what to send (see above)
};

class FeedforwardModel {
 public:
  // Both are copied. Builds the model with `drives`' reflected inertia added to `leg`'s.
  FeedforwardModel(const plant::LegParameters& leg, const plant::DriveSet& drives);

  const Feedforward& compute(const plant::JointTrajectorySample& reference, const plant::HipState& hip) noexcept;
  // With known external joint torques (the ground's, plant::contact_joint_torques): the drives supply
  // only the rest of the inverse dynamics (the model check, which knows the contact forces).
  const Feedforward& compute(const plant::JointTrajectorySample& reference, const plant::HipState& hip,
                             const plant::JointVector& external_joint_torque_Nm) noexcept;
  const Feedforward& latest() const { return latest_; }
  const plant::LegModel& model() const { return model_; }

 private:
  plant::LegModel model_;
  plant::DriveSet drives_;
  Feedforward latest_;
};

// The torque to send for a joint torque at a joint speed (see above): N x plant::blended_motor_torque_Nm. The
// feed-forward's conversion, and the cyclic synchronous torque mode's (bench/run/mode_control.h).
double drive_torque_Nm(const plant::DriveParameters& drive, double joint_torque_Nm, double joint_speed_radps) noexcept;

// The leg with the drives' rotor and gearhead inertia as armature (what the emulator's plant is).
plant::LegParameters with_drive_armature(plant::LegParameters leg, const plant::DriveSet& drives);

}  // namespace legbench::bench
