// The bring-up plan (bench/run/bring_up.h) and its refusals (bring_up_check.h): the lift that clears
// the foot, the load blend continuous from the lifted state to the scenario's and jerk-bounded, the belt
// by where the cycle starts, and exit-2 messages that name the key at its place.
#include <legbench/bench/run/bring_up.h>

#include <cmath>
#include <numbers>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include <legbench/bench/config/config_error.h>
#include <legbench/bench/config/drive_data.h>
#include <legbench/bench/config/scenario.h>
#include <legbench/bench/config/yaml_location.h>
#include <legbench/bench/run/bring_up_check.h>
#include <legbench/bench/run/embedded_bench.h>
#include <legbench/bench/run/min_jerk.h>
#include <legbench/plant/hip_trajectory.h>

namespace {

namespace config = legbench::config;
using legbench::bench::BringUpPlan;
using legbench::bench::check_bring_up;
using legbench::bench::embedded_home_angles;
using legbench::bench::gait_set_point;
using legbench::bench::lifted_set_point;
using legbench::bench::load_offset;
using legbench::bench::load_set_point;
using legbench::bench::min_jerk;
using legbench::bench::plan_bring_up;
using legbench::bench::sole_height_m;
using legbench::plant::JointVector;

const std::string kSource = LEGBENCH_SOURCE_DIR;

config::Scenario shipped(const std::string& name) { return config::load_scenario(kSource + "/scenarios/" + name); }

BringUpPlan embedded_plan(const config::Scenario& s, const config::BenchConfig& bench = config::default_bench_config()) {
  return plan_bring_up(s, bench, embedded_home_angles(s));
}

TEST(MinJerk, RestToRestWithBoundedJerk) {
  EXPECT_EQ(min_jerk(0.0).s, 0.0);
  EXPECT_EQ(min_jerk(1.0).s, 1.0);
  EXPECT_EQ(min_jerk(-1.0).ds, 0.0);
  EXPECT_EQ(min_jerk(2.0).dds, 0.0);
  EXPECT_DOUBLE_EQ(min_jerk(0.5).s, 0.5);
  constexpr double kDu = 1e-6;
  double peak_jerk = 0.0;
  for (double u = 0.001; u < 1.0; u += 0.01) {
    EXPECT_NEAR((min_jerk(u + kDu).s - min_jerk(u).s) / kDu, min_jerk(u).ds, 1e-4);
    EXPECT_NEAR((min_jerk(u + kDu).ds - min_jerk(u).ds) / kDu, min_jerk(u).dds, 1e-3);
    peak_jerk = std::max(peak_jerk, std::abs((min_jerk(u + kDu).dds - min_jerk(u).dds) / kDu));
  }
  EXPECT_LE(peak_jerk, 60.0 + 1e-3);
}

// The heel-strike start: the foot on the belt at t = 0, so the hip is lifted by the margin and more,
// the belt runs on the gait clock, and the load phase has the bench's length.
TEST(BringUpPlan, AHeelStrikeStartIsLiftedAndItsBeltWaitsForTheClock) {
  const config::Scenario s = shipped("level_walk.yaml");
  const config::BenchConfig bench = config::default_bench_config();
  const BringUpPlan plan = embedded_plan(s, bench);
  EXPECT_LT(plan.start_clearance_m, 0.005);  // the heel on the belt (landing at 0.1 m/s)
  EXPECT_NEAR(plan.lift_m, bench.bring_up.foot_clearance_m - plan.min_ramp_clearance_m, 1e-12);
  EXPECT_GT(plan.lift_m, 0.025);
  EXPECT_TRUE(plan.belt_on_gait_clock);
  EXPECT_DOUBLE_EQ(plan.start_weight_fraction, 1.0);
  EXPECT_DOUBLE_EQ(plan.load_s, bench.bring_up.load_s);
  // Lifted, the sole clears the ground by the margin.
  const legbench::plant::LegModel model = legbench::plant::LegModel::build(s.parameters);
  legbench::plant::HipPose hip = s.hip_motion().at(0.0).pose();
  hip.position_m.y() += plan.lift_m;
  EXPECT_NEAR(sole_height_m(model, s.joints.sample(0.0).q, hip) - s.contact->ground_y_m, bench.bring_up.foot_clearance_m, 1e-9);
  // From the home pose (an external bench, the knee straight) the ramp reaches at least as low.
  EXPECT_GE(plan_bring_up(s, bench, JointVector::Zero()).lift_m, plan.lift_m);
}

TEST(BringUpPlan, ASwingStartHasATrivialLoadAndItsBeltSpeedsUpInIt) {
  for (const char* name : {"acceptance_gait.yaml", "natural_gait.yaml", "seed_swing.yaml", "seed_swing_hip.yaml"}) {
    SCOPED_TRACE(name);
    const BringUpPlan plan = embedded_plan(shipped(name));
    EXPECT_EQ(plan.lift_m, 0.0);
    EXPECT_EQ(plan.start_weight_fraction, 0.0);
    EXPECT_FALSE(plan.belt_on_gait_clock);
    EXPECT_DOUBLE_EQ(plan.load_s, legbench::bench::kTrivialLoad_s);
  }
  const BringUpPlan plan = embedded_plan(shipped("acceptance_gait.yaml"));
  EXPECT_EQ(lifted_set_point(plan).belt_mps, 0.0);
  EXPECT_NEAR(load_set_point(plan, 0.5 * plan.load_s).belt_mps, 0.5 * plan.belt_speed_mps, 1e-12);
  EXPECT_DOUBLE_EQ(load_set_point(plan, plan.load_s).belt_mps, plan.belt_speed_mps);
  EXPECT_DOUBLE_EQ(gait_set_point(plan, 0.0).belt_mps, plan.belt_speed_mps);
}

// No jump anywhere: ramp (lifted) -> load -> gait (the scenario's, rate 0 at its start), the lift's
// rate the derivative of the lift, the weight on only once the foot is down, jerk bounded.
TEST(BringUpPlan, TheLoadBlendIsContinuousAndJerkLimited) {
  const BringUpPlan plan = embedded_plan(shipped("level_walk.yaml"));
  EXPECT_EQ(load_set_point(plan, 0.0), lifted_set_point(plan));
  EXPECT_EQ(load_set_point(plan, plan.load_s), gait_set_point(plan, 0.0));
  const double half = 0.5 * plan.load_s;
  constexpr double kDt = 1e-5;
  double peak_jerk = 0.0;
  for (double t = 0.0; t < plan.load_s; t += 0.002) {
    const auto now = load_offset(plan, t);
    const auto next = load_offset(plan, t + kDt);
    EXPECT_NEAR((next.lift_m - now.lift_m) / kDt, now.lift_mps, 1e-3);
    EXPECT_NEAR((next.lift_mps - now.lift_mps) / kDt, now.lift_mps2, 1e-2);
    peak_jerk = std::max(peak_jerk, std::abs((next.lift_mps2 - now.lift_mps2) / kDt));
    if (t < half) {
      EXPECT_EQ(now.weight_scale, 0.0) << t;  // the foot still coming down
    } else if (t > half) {
      EXPECT_EQ(now.lift_m, 0.0) << t;  // the foot down before the weight
    }
    EXPECT_GE(now.lift_m, 0.0);
  }
  EXPECT_LE(peak_jerk, 60.0 * plan.lift_m / (half * half * half) * 1.01);
  // The belt: still in the load, then with the clock's rate.
  EXPECT_EQ(load_set_point(plan, 0.7 * plan.load_s).belt_mps, 0.0);
  EXPECT_NEAR(gait_set_point(plan, 0.5).belt_mps, 0.5 * plan.belt_speed_mps, 1e-12);
  EXPECT_DOUBLE_EQ(gait_set_point(plan, 1.0).belt_mps, plan.belt_speed_mps);
}

// The refusals, at the key's place in the file (FILE:LINE:COL).
config::Scenario level_walk_with(const std::string& from, const std::string& to) {
  std::string text = config::read_config_file(kSource + "/scenarios/level_walk.yaml", "level_walk.yaml");
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return config::parse_scenario(text, "level_walk.yaml", config::default_drive_data());
}

std::string refusal(const config::Scenario& s, const config::BenchConfig& bench) {
  try {
    check_bring_up(s, bench, plan_bring_up(s, bench, embedded_home_angles(s)));
  } catch (const config::ConfigError& error) {
    return error.what();
  }
  return "(accepted)";
}

TEST(BringUpCheck, TheShippedScenariosAreAccepted) {
  for (const char* name : {"acceptance_gait.yaml", "natural_gait.yaml", "seed_swing.yaml", "seed_swing_hip.yaml",
                           "level_walk.yaml"}) {
    EXPECT_EQ(refusal(shipped(name), config::default_bench_config()), "(accepted)") << name;
  }
}

TEST(BringUpCheck, AGroundAboveTheLiftedFootIsRefusedAtItsKey) {
  const config::Scenario s = level_walk_with("ground_y_m: -0.946", "ground_y_m: -0.6");
  const std::string error = refusal(s, config::default_bench_config());
  EXPECT_TRUE(std::regex_search(error, std::regex(R"(^level_walk\.yaml:\d+:15: contact\.ground_y_m: the ground is above the lifted foot)")))
      << error;
  EXPECT_NE(error.find("bring_up.hip_lift_max_m"), std::string::npos) << error;
  // The same ground with a robot that lifts far enough is accepted.
  config::BenchConfig tall = config::default_bench_config();
  tall.bring_up.hip_lift_max_m = 0.6;
  EXPECT_EQ(refusal(s, tall), "(accepted)");
}

TEST(BringUpCheck, ABeltFasterThanTheBenchsIsRefusedAtItsKey) {
  const config::Scenario s = level_walk_with("treadmill_speed_mps: 1.0980", "treadmill_speed_mps: 2.5");
  const std::string error = refusal(s, config::default_bench_config());
  EXPECT_TRUE(std::regex_search(error, std::regex(R"(^level_walk\.yaml:\d+:24: contact\.treadmill_speed_mps: the belt at 2\.5 m/s is beyond the bench's 2 m/s)")))
      << error;
}

TEST(BringUpCheck, AStartPoseBeyondAJointsRangeIsRefusedAtItsFirstViaPoint) {
  // The parser refuses such a file already (at the same via-point); a scenario made in code reaches the
  // bench's own check, which names the joint's place where it has one.
  config::Scenario s = shipped("seed_swing.yaml");
  using legbench::plant::ViaPoint;
  using legbench::plant::ViaPointTrajectory;
  const double deg = std::numbers::pi / 180.0;
  const auto path = [&](double start_deg) {
    return ViaPointTrajectory({ViaPoint{0.0, start_deg * deg}, ViaPoint{s.cycle_s, start_deg * deg}},
                              legbench::plant::TrajectoryMode::cubic_rest, s.cycle_s);
  };
  s.joints = legbench::plant::JointTrajectory(path(125.0), path(0.0), path(0.0));
  const std::string error = refusal(s, config::default_bench_config());
  EXPECT_TRUE(std::regex_search(error, std::regex(R"(/scenarios/seed_swing\.yaml:\d+:\d+: trajectory\.joints\.knee: the start pose \(t = 0\) 125 deg is beyond the knee's range -5 \.\. 120 deg)")))
      << error;
}

}  // namespace
