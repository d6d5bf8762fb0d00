// The plotted series: see plot_streams.h.

#include <legbench/bench/dashboard/plot_streams.h>

#include <array>
#include <limits>
#include <numbers>
#include <string_view>

namespace legbench::dashboard {

namespace {

constexpr std::array<const char*, telemetry::kJointCount> kJoints = {"knee", "ankle_pf", "ankle_ie"};
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// The following error means something only while the drives follow set-points (ramp, load, gait, rest);
// before, the target is the scenario's start while the leg hangs where it was: no point to plot.
bool tracking_phase(std::string_view phase) { return phase == "ramp" || phase == "load" || phase == "gait" || phase == "rest"; }

void joint_values(double target_rad, double actual_rad, double torque_command_Nm, double torque_Nm, double current_A,
                  bool tracking, std::span<double> out) {
  out[0] = target_rad * kDegPerRad;
  out[1] = actual_rad * kDegPerRad;
  out[2] = tracking ? (target_rad - actual_rad) * kDegPerRad : std::numeric_limits<double>::quiet_NaN();
  out[3] = torque_command_Nm;
  out[4] = torque_Nm;
  out[5] = current_A;
}

}  // namespace

std::vector<std::string> joint_series_names() {
  std::vector<std::string> names;
  for (const char* joint : kJoints) {
    for (const char* series :
         {"target_deg", "actual_deg", "following_error_deg", "commanded_torque_Nm", "actual_torque_Nm", "current_A"}) {
      names.push_back(std::string(joint) + "." + series);
    }
  }
  return names;
}

std::vector<std::string> contact_series_names() { return {"heel_force_y_N", "toe_force_y_N", "total_force_y_N"}; }

void joint_series_values(const telemetry::JointStateSample& sample, std::span<double> out) {
  for (std::size_t j = 0; j < telemetry::kJointCount; ++j) {
    const telemetry::JointValues& v = sample.joints[j];
    joint_values(v.target_position_rad, v.actual_position_rad, v.commanded_torque_Nm, v.actual_torque_Nm, v.current_A,
                 tracking_phase(sample.phase.view()), out.subspan(j * kJointSeriesPerJoint, kJointSeriesPerJoint));
  }
}

void contact_series_values(const telemetry::ContactSample& sample, std::span<double> out) {
  out[0] = sample.heel_force_N[1];
  out[1] = sample.toe_force_N[1];
  out[2] = out[0] + out[1];
}

void joint_series_values(const bench::SamplesTable& table, std::size_t row, std::span<double> out) {
  for (std::size_t j = 0; j < telemetry::kJointCount; ++j) {
    const std::string joint = kJoints[j];
    joint_values(table.column(joint + "_target_rad")[row], table.column(joint + "_actual_rad")[row],
                 table.column(joint + "_feedforward_Nm")[row], table.column(joint + "_torque_Nm")[row],
                 table.column(joint + "_current_A")[row], tracking_phase(table.phases()[row]), out.subspan(j * kJointSeriesPerJoint, kJointSeriesPerJoint));
  }
}

void contact_series_values(const bench::SamplesTable& table, std::size_t row, std::span<double> out) {
  if (table.column("contact_known")[row] == 0.0) {
    out[0] = out[1] = out[2] = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  out[0] = table.column("heel_force_y_N")[row];
  out[1] = table.column("toe_force_y_N")[row];
  out[2] = out[0] + out[1];
}

}  // namespace legbench::dashboard
