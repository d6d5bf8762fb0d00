#include <legbench/bench/report/plant_analysis.h>

#include <algorithm>
#include <cmath>

#include <legbench/plant/joint_trajectory.h>
#include <legbench/plant/kinematics.h>
#include <legbench/plant/lagrange_euler.h>
#include <legbench/plant/leg_model.h>
#include <legbench/plant/newton_euler.h>
#include <legbench/plant/simbody_inverse_dynamics.h>

namespace legbench::bench {

std::vector<PlantSample> compute_plant_samples(const config::Scenario& scenario) {
  const plant::LegModel model = plant::LegModel::build(scenario.parameters);
  const plant::HipTrajectory hip = scenario.hip_motion();
  plant::SimbodyInverseDynamics simbody(model);

  const std::size_t count = scenario.sample_count();
  std::vector<PlantSample> samples(count);
  for (std::size_t k = 0; k < count; ++k) {
    PlantSample& s = samples[k];
    s.t_s = scenario.sample_time(k);
    const plant::JointTrajectorySample joint = scenario.joints.sample(s.t_s);
    const plant::HipState hip_state = hip.at(s.t_s);
    s.q = joint.q;
    s.qd = joint.qd;
    s.qdd = joint.qdd;
    s.tau_ne = plant::newton_euler_torques(model, s.q, s.qd, s.qdd, hip_state);
    s.tau_le = plant::lagrange_euler_torques(model, s.q, s.qd, s.qdd, hip_state);
    s.tau_sb = simbody.torques(s.q, s.qd, s.qdd, hip_state);
    const plant::LegFrames frames = plant::forward_kinematics(model, s.q, hip_state.pose());
    s.toe_frame0_m = (frames.world_from[0].inverse() * frames.world_from[4]).translation();
  }
  return samples;
}

bool PlantSummary::all_drives_pass() const {
  return std::all_of(drives.begin(), drives.end(), [](const DriveCheck& d) { return d.pass(); });
}

PlantSummary summarize(const std::vector<PlantSample>& samples, const plant::DriveSet& drives) {
  PlantSummary summary;
  if (samples.empty()) return summary;
  const std::size_t n = samples.size();
  // Trapezoid weights over [t_0, t_{n-1}]; a single sample is its own average.
  auto weight = [n](std::size_t k) { return n == 1 ? 1.0 : ((k == 0 || k + 1 == n) ? 0.5 : 1.0); };
  const double total_weight = n == 1 ? 1.0 : static_cast<double>(n - 1);

  for (int j = 0; j < plant::kJointCount; ++j) {
    JointStats& stats = summary.joints[j];
    const plant::DriveParameters& drive = drives[j];
    DriveCheck& check = summary.drives[j];
    check.ratio = plant::total_ratio(drive);
    check.efficiency = plant::total_efficiency(drive);
    check.speed_limit_radps = plant::drive_speed_limit_radps(drive);
    double sum_tau2 = 0.0, sum_motor2 = 0.0, sum_gear2 = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const PlantSample& s = samples[k];
      const double tau = s.tau_ne[j];
      const double qd = s.qd[j];
      stats.peak_abs_torque_Nm = std::max(stats.peak_abs_torque_Nm, std::abs(tau));
      stats.peak_abs_speed_radps = std::max(stats.peak_abs_speed_radps, std::abs(qd));
      stats.peak_abs_power_W = std::max(stats.peak_abs_power_W, std::abs(tau * qd));
      sum_tau2 += weight(k) * tau * tau;

      const double motor_torque = plant::motor_torque_Nm(drive, tau, qd);
      const double motor_speed = plant::motor_speed_radps(drive, qd);
      const double gear_torque = plant::gearhead_output_torque_Nm(drive, tau, qd);
      check.peak_motor_torque_Nm = std::max(check.peak_motor_torque_Nm, std::abs(motor_torque));
      check.peak_motor_speed_radps = std::max(check.peak_motor_speed_radps, std::abs(motor_speed));
      check.peak_gearhead_torque_Nm = std::max(check.peak_gearhead_torque_Nm, std::abs(gear_torque));
      check.peak_voltage_V =
          std::max(check.peak_voltage_V, std::abs(plant::motor_voltage_V(drive.motor, motor_torque, motor_speed)));
      sum_motor2 += weight(k) * motor_torque * motor_torque;
      sum_gear2 += weight(k) * gear_torque * gear_torque;

      const double ne_le = std::abs(s.tau_ne[j] - s.tau_le[j]);
      const double ne_sb = std::abs(s.tau_ne[j] - s.tau_sb[j]);
      const double le_sb = std::abs(s.tau_le[j] - s.tau_sb[j]);
      MethodDisagreement& d = summary.disagreement;
      d.ne_le_Nm = std::max(d.ne_le_Nm, ne_le);
      d.ne_sb_Nm = std::max(d.ne_sb_Nm, ne_sb);
      d.le_sb_Nm = std::max(d.le_sb_Nm, le_sb);
      const double worst = std::max({ne_le, ne_sb, le_sb});
      if (worst > d.max_abs_Nm) {
        d.max_abs_Nm = worst;
        d.t_s = s.t_s;
        d.joint = j;
      }
    }
    stats.rms_torque_Nm = std::sqrt(sum_tau2 / total_weight);
    check.rms_motor_torque_Nm = std::sqrt(sum_motor2 / total_weight);
    check.rms_gearhead_torque_Nm = std::sqrt(sum_gear2 / total_weight);
    check.continuous_ok = check.rms_motor_torque_Nm <= drive.motor.nominal_torque_Nm;
    check.peak_ok = check.peak_motor_torque_Nm <= drive.motor.stall_torque_Nm;
    check.speed_ok = check.peak_motor_speed_radps <= check.speed_limit_radps;
    check.gearhead_ok = check.rms_gearhead_torque_Nm <= drive.gearhead.max_continuous_torque_Nm &&
                        check.peak_gearhead_torque_Nm <= drive.gearhead.max_intermittent_torque_Nm;
  }
  return summary;
}

}  // namespace legbench::bench
