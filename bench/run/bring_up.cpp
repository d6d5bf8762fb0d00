#include <legbench/bench/run/bring_up.h>

#include <algorithm>
#include <cmath>

#include <legbench/bench/run/min_jerk.h>
#include <legbench/plant/kinematics.h>

namespace legbench::bench {

namespace {

// The ramp is a straight line in joint space; the sole's height along it is smooth, so a sample every
// 1/64 of the way finds its lowest point to well under a millimetre.
constexpr int kRampSamples = 64;

}  // namespace

double sole_height_m(const plant::LegModel& model, const plant::JointVector& q, const plant::HipPose& hip) {
  const plant::LegFrames frames = plant::forward_kinematics(model, q, hip);
  const plant::ContactParameters& c = model.parameters.contact;
  const double heel = (frames.world_from[3] * c.heel_center_frame3_m).y();
  const double toe = (frames.world_from[3] * c.toe_center_frame3_m).y();
  return std::min(heel, toe) - c.sphere_radius_m;
}

BringUpPlan plan_bring_up(const config::Scenario& scenario, const config::BenchConfig& bench,
                          const plant::JointVector& from_q) {
  BringUpPlan plan;
  const plant::HipTrajectory hip = scenario.hip_motion();
  if (scenario.hip && scenario.hip->mode == config::HipMode::loaded) plan.start_weight_fraction = hip.weight_fraction(0.0);
  if (scenario.contact) {
    plan.has_ground = true;
    plan.belt_speed_mps = scenario.contact->treadmill_speed_mps;
    const plant::LegModel model = plant::LegModel::build(scenario.parameters);
    const plant::HipPose start_hip = hip.at(0.0).pose();
    const plant::JointVector start_q = scenario.joints.sample(0.0).q;
    const double ground = scenario.contact->ground_y_m;
    plan.start_clearance_m = sole_height_m(model, start_q, start_hip) - ground;
    plan.min_ramp_clearance_m = plan.start_clearance_m;
    for (int k = 0; k < kRampSamples; ++k) {
      const double u = static_cast<double>(k) / kRampSamples;
      const plant::JointVector q = from_q + u * (start_q - from_q);
      plan.min_ramp_clearance_m = std::min(plan.min_ramp_clearance_m, sole_height_m(model, q, start_hip) - ground);
    }
    plan.lift_m = std::max(0.0, bench.bring_up.foot_clearance_m - plan.min_ramp_clearance_m);
    plan.belt_on_gait_clock = plan.start_clearance_m < bench.bring_up.foot_clearance_m;
  }
  const bool trivial = plan.lift_m == 0.0 && plan.start_weight_fraction == 0.0;
  plan.load_s = trivial ? kTrivialLoad_s : bench.bring_up.load_s;
  return plan;
}

hip::BringUpSetPoint lifted_set_point(const BringUpPlan& plan) { return {plan.lift_m, 0.0, 0.0, 0.0}; }

plant::HipOffset load_offset(const BringUpPlan& plan, double t_s) {
  const double half = 0.5 * plan.load_s;
  const BlendSample down = min_jerk(t_s / half);
  const BlendSample weight = min_jerk((t_s - half) / half);
  return {plan.lift_m * (1.0 - down.s), -plan.lift_m * down.ds / half, -plan.lift_m * down.dds / (half * half), weight.s};
}

hip::BringUpSetPoint load_set_point(const BringUpPlan& plan, double t_s) {
  const plant::HipOffset offset = load_offset(plan, t_s);
  const double belt = plan.belt_on_gait_clock ? 0.0 : plan.belt_speed_mps * min_jerk(t_s / plan.load_s).s;
  return {offset.lift_m, offset.lift_mps, offset.weight_scale, belt};
}

hip::BringUpSetPoint gait_set_point(const BringUpPlan& plan, double clock_rate) {
  const double belt = plan.belt_speed_mps * (plan.belt_on_gait_clock ? std::clamp(clock_rate, 0.0, 1.0) : 1.0);
  return {0.0, 0.0, 1.0, belt};
}

plant::HipOffset to_offset(const hip::BringUpSetPoint& s) { return {s.lift_m, s.lift_mps, 0.0, s.weight_scale}; }

}  // namespace legbench::bench
