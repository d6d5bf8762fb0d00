#pragma once
// The `legbench plant` computation: a scenario's trajectory sampled over all its cycles, the joint
// torques of the free leg by all three inverse-dynamics methods (Newton-Euler, Lagrange-Euler, Simbody)
// with the scenario's hip motion as prescribed (y_m nominal, also in loaded mode), the toe in frame 0;
// and the figures the paper's motor selection asks for: per-joint torque, speed and power, the methods'
// disagreement, and each drive's motor-side demands against its data sheet.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <legbench/bench/config/scenario.h>
#include <legbench/plant/drive_parameters.h>
#include <legbench/plant/leg_parameters.h>

namespace legbench::bench {

struct PlantSample {
  double t_s = 0.0;
  plant::JointVector q = plant::JointVector::Zero();
  plant::JointVector qd = plant::JointVector::Zero();
  plant::JointVector qdd = plant::JointVector::Zero();
  plant::JointVector tau_ne = plant::JointVector::Zero();
  plant::JointVector tau_le = plant::JointVector::Zero();
  plant::JointVector tau_sb = plant::JointVector::Zero();
  Eigen::Vector3d toe_frame0_m = Eigen::Vector3d::Zero();
};

// Samples at t = k T, k = 0 .. scenario.sample_count() - 1. Throws std::invalid_argument if the model
// cannot be built (the scenario loader has checked the parameters already).
std::vector<PlantSample> compute_plant_samples(const config::Scenario& scenario);

// Per joint, from the Newton-Euler torques. RMS values are time averages over [0, duration] (trapezoid
// rule over the samples).
struct JointStats {
  double peak_abs_torque_Nm = 0.0;
  double rms_torque_Nm = 0.0;
  double peak_abs_speed_radps = 0.0;
  double peak_abs_power_W = 0.0;  // max |tau qd|
};

struct MethodDisagreement {
  double max_abs_Nm = 0.0;  // largest |difference| over joints, samples and method pairs
  double t_s = 0.0;         // where it occurs
  int joint = 0;
  double ne_le_Nm = 0.0;    // the largest of each pair
  double ne_sb_Nm = 0.0;
  double le_sb_Nm = 0.0;
};

struct DriveCheck {
  double ratio = 0.0;
  double efficiency = 0.0;
  double rms_motor_torque_Nm = 0.0;
  double peak_motor_torque_Nm = 0.0;  // max |tau_m|
  double peak_motor_speed_radps = 0.0;
  double speed_limit_radps = 0.0;
  double rms_gearhead_torque_Nm = 0.0;
  double peak_gearhead_torque_Nm = 0.0;
  double peak_voltage_V = 0.0;  // max |R tau_m / k_M + omega / k_n|: information, not a check
  bool continuous_ok = false;   // RMS motor torque <= nominal torque
  bool peak_ok = false;         // peak motor torque <= stall torque
  bool speed_ok = false;        // peak motor speed <= min(motor max speed, gearhead max input speed)
  bool gearhead_ok = false;     // RMS / peak gearhead torque <= max continuous / intermittent
  bool pass() const { return continuous_ok && peak_ok && speed_ok && gearhead_ok; }
};

struct PlantSummary {
  std::array<JointStats, plant::kJointCount> joints;
  MethodDisagreement disagreement;
  std::array<DriveCheck, plant::kJointCount> drives;
  bool all_drives_pass() const;
};

PlantSummary summarize(const std::vector<PlantSample>& samples, const plant::DriveSet& drives);

}  // namespace legbench::bench
