#pragma once
// The set-points of each joint in the cyclic synchronous mode the scenario chose for it
// (config::ControlScenario), from the same reference and model feed-forward in every mode:
//
//   csp  607Ah = q_ref(t + 2T)                    60B2h = the model's torque for t + 1.5T
//        the drive closes the position, velocity and current loops (the default)
//   csv  60FFh = qd_ref(t + 1.5T) + Kv e           60B2h as in csp
//        the velocity loop is the drive's, the position loop ours: the reference velocity moves the
//        joint, the P term only corrects the drift it leaves
//   cst  6071h = tau(tau_model(t + 1.5T) + Kp e + Kd de/dt), within +-6072h
//        every motion loop is ours: a PD on top of the inverse dynamics
//
// e is the following error the supervisor judges: the reference for the measurement's SYNC minus the
// measured angle. de/dt is the backward difference of e between two measurements of different SYNCs
// (so that a TPDO1 that came late repeats no sample into a zero speed: the last rate is kept). The
// velocity and torque set-points act over the period after the SYNC that latches them, hence the
// references for its middle (t + 1.5T) as for the feed-forward; the position is interpolated to the end
// of that period (bench_loop.h). e and de/dt are of now: the loop's delay (the measurement of SYNC k
// acts from SYNC k+1 on) is what bounds the gains (the defaults in config/scenario.h leave margin).
//
// cst's torque is a joint torque taken through the drive train as the feed-forward's is
// (drive_torque_Nm: N x the motor torque, efficiency by the direction of power flow), clamped to the
// drive's configured max torque (DriveConfig::max_torque_Nm, 6072h; 0 = no limit of ours), then
// converted to per mille by the shared conversion (cia402::torque_to_drive, in Cia402Drive::set_torque).
// No allocation; noexcept after construction.

#include <array>
#include <cstdint>

#include <legbench/bench/config/scenario.h>
#include <legbench/bench/run/feedforward_model.h>
#include <legbench/drivers/cia402/modes.h>
#include <legbench/plant/drive_parameters.h>
#include <legbench/plant/joint_trajectory.h>

namespace legbench::bench {

// 6060h of a scenario's control mode.
cia402::Mode cia402_mode(config::ControlMode mode);

struct JointSetPoint {
  double position_rad = 0.0;    // csp: 607Ah
  double velocity_radps = 0.0;  // csv: 60FFh
  // csp, csv: the torque offset 60B2h; cst: the target torque 6071h. Both "drive torques": N x motor
  // torque (feedforward_model.h).
  double torque_Nm = 0.0;
  bool clamped = false;  // cst: limited to the drive's max torque
};

class ModeControl {
 public:
  // max_torque_Nm: per joint, the drives' 6072h on the joint side (0: none). Throws std::invalid_argument
  // for a gain that is not a positive number or a period that is not positive.
  ModeControl(const config::ControlScenario& control, const plant::DriveSet& drives,
              const plant::JointVector& max_torque_Nm, double period_s);

  config::ControlMode mode(int joint) const { return control_.modes[joint]; }

  // Every cycle, after the measurement: each joint's following error and the SYNC its measurement
  // belongs to.
  void measure(const plant::JointVector& error_rad, const std::array<std::uint64_t, plant::kJointCount>& sync) noexcept;

  // target_rad: the joint's reference for t + 2T; acting: the reference for t + 1.5T; model: the
  // feed-forward computed for `acting`. Counts the clamped ones.
  JointSetPoint set_point(int joint, double target_rad, const plant::JointTrajectorySample& acting,
                          const Feedforward& model) noexcept;

  const plant::JointVector& error_rad() const { return error_rad_; }
  const plant::JointVector& error_rate_radps() const { return error_rate_radps_; }
  std::uint64_t clamped_set_points() const { return clamped_; }

 private:
  config::ControlScenario control_;
  plant::DriveSet drives_;
  plant::JointVector max_torque_Nm_;
  double period_s_;
  plant::JointVector error_rad_ = plant::JointVector::Zero();
  plant::JointVector error_rate_radps_ = plant::JointVector::Zero();
  std::array<std::uint64_t, plant::kJointCount> sync_{};
  std::array<bool, plant::kJointCount> measured_{};
  std::uint64_t clamped_ = 0;
};

}  // namespace legbench::bench
