#include <legbench/bench/run/mode_control.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace legbench::bench {

namespace {

void require_positive(const char* what, int joint, double value) {
  if (std::isfinite(value) && value > 0.0) return;
  throw std::invalid_argument(std::string("ModeControl: ") + what + " of " + plant::kJointNames[joint] +
                              " must be a positive number (got " + std::to_string(value) + ")");
}

}  // namespace

cia402::Mode cia402_mode(config::ControlMode mode) {
  switch (mode) {
    case config::ControlMode::csp: return cia402::Mode::cyclic_sync_position;
    case config::ControlMode::csv: return cia402::Mode::cyclic_sync_velocity;
    case config::ControlMode::cst: return cia402::Mode::cyclic_sync_torque;
  }
  return cia402::Mode::cyclic_sync_position;
}

ModeControl::ModeControl(const config::ControlScenario& control, const plant::DriveSet& drives,
                         const plant::JointVector& max_torque_Nm, double period_s)
    : control_(control), drives_(drives), max_torque_Nm_(max_torque_Nm), period_s_(period_s) {
  if (!(period_s > 0.0)) throw std::invalid_argument("ModeControl: the period must be positive");
  for (int j = 0; j < plant::kJointCount; ++j) {
    require_positive("csv_kp_per_s", j, control.csv_kp_per_s[j]);
    require_positive("cst_kp_Nm_per_rad", j, control.cst_kp_Nm_per_rad[j]);
    require_positive("cst_kd_Nms_per_rad", j, control.cst_kd_Nms_per_rad[j]);
    if (!(max_torque_Nm[j] >= 0.0)) throw std::invalid_argument("ModeControl: a max torque must be >= 0");
  }
}

void ModeControl::measure(const plant::JointVector& error_rad,
                          const std::array<std::uint64_t, plant::kJointCount>& sync) noexcept {
  for (int j = 0; j < plant::kJointCount; ++j) {
    if (measured_[j] && sync[j] > sync_[j]) {
      error_rate_radps_[j] = (error_rad[j] - error_rad_[j]) / (static_cast<double>(sync[j] - sync_[j]) * period_s_);
    }
    if (!measured_[j] || sync[j] > sync_[j]) {
      error_rad_[j] = error_rad[j];
      sync_[j] = sync[j];
      measured_[j] = true;
    }
  }
}

JointSetPoint ModeControl::set_point(int joint, double target_rad, const plant::JointTrajectorySample& acting,
                                     const Feedforward& model) noexcept {
  const int j = joint;
  JointSetPoint out;
  switch (control_.modes[j]) {
    case config::ControlMode::csp:
      out.position_rad = target_rad;
      out.torque_Nm = model.drive_torque_Nm[j];
      break;
    case config::ControlMode::csv:
      out.velocity_radps = acting.qd[j] + control_.csv_kp_per_s[j] * error_rad_[j];
      out.torque_Nm = model.drive_torque_Nm[j];
      break;
    case config::ControlMode::cst: {
      const double joint_torque = model.joint_torque_Nm[j] + control_.cst_kp_Nm_per_rad[j] * error_rad_[j] +
                                  control_.cst_kd_Nms_per_rad[j] * error_rate_radps_[j];
      out.torque_Nm = drive_torque_Nm(drives_[j], joint_torque, acting.qd[j]);
      const double limit = max_torque_Nm_[j];
      if (limit > 0.0 && std::abs(out.torque_Nm) > limit) {
        out.torque_Nm = std::clamp(out.torque_Nm, -limit, limit);
        out.clamped = true;
        ++clamped_;
      }
      break;
    }
  }
  return out;
}

}  // namespace legbench::bench
