#include <legbench/bench/run/bring_up_check.h>

#include <cmath>
#include <numbers>
#include <string>

#include <legbench/bench/config/config_error.h>
#include <legbench/plant/number_text.h>

namespace legbench::bench {

namespace {

[[noreturn]] void refuse(const config::Scenario& scenario, const config::KeyLocation& at, const std::string& fallback_key,
                         const std::string& message) {
  const std::string where = at.where.empty() ? scenario.source : at.where;
  const std::string key = at.key_path.empty() ? fallback_key : at.key_path;
  throw config::ConfigError(where + ": " + key + ": " + message);
}

std::string millimetres(double metres) { return plant::number_text(std::round(metres * 1e4) / 10.0) + " mm"; }

}  // namespace

void check_bring_up(const config::Scenario& scenario, const config::BenchConfig& bench, const BringUpPlan& plan) {
  const plant::JointVector start = scenario.joints.sample(0.0).q;
  for (int j = 0; j < plant::kJointCount; ++j) {
    const double deg = start[j] * 180.0 / std::numbers::pi;
    const config::JointRangeDeg range = config::kJointRangesDeg[j];
    if (!(deg >= range.min_deg - 1e-9 && deg <= range.max_deg + 1e-9)) {
      refuse(scenario, scenario.locations.joint_start[j], std::string("trajectory.joints.") + plant::kJointNames[j],
             "the start pose (t = 0) " + plant::number_text(std::round(deg * 1e3) / 1e3) + " deg is beyond the " + plant::kJointNames[j] +
                 "'s range " + plant::number_text(range.min_deg) + " .. " + plant::number_text(range.max_deg) +
                 " deg: the ramp would drive the joint there");
    }
  }
  if (plan.has_ground && plan.lift_m > bench.bring_up.hip_lift_max_m) {
    refuse(scenario, scenario.locations.ground_y_m, "contact.ground_y_m",
           "the ground is above the lifted foot: on the ramp to the start pose the sole comes " +
               (plan.min_ramp_clearance_m < 0.0 ? millimetres(-plan.min_ramp_clearance_m) + " into it"
                                                : "within " + millimetres(plan.min_ramp_clearance_m) + " of it") +
               ", so clearing it by " +
               millimetres(bench.bring_up.foot_clearance_m) + " (bring_up.foot_clearance_m) needs the hip " +
               millimetres(plan.lift_m) + " up; the hip robot lifts " + millimetres(bench.bring_up.hip_lift_max_m) +
               " (bring_up.hip_lift_max_m of " + bench.source + ")");
  }
  if (plan.has_ground && plan.belt_speed_mps > bench.bring_up.treadmill_speed_max_mps) {
    refuse(scenario, scenario.locations.treadmill_speed_mps, "contact.treadmill_speed_mps",
           "the belt at " + plant::number_text(plan.belt_speed_mps) + " m/s is beyond the bench's " +
               plant::number_text(bench.bring_up.treadmill_speed_max_mps) + " m/s (bring_up.treadmill_speed_max_mps of " +
               bench.source + ")");
  }
}

}  // namespace legbench::bench
