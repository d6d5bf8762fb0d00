// The scenarios the repository ships: each loads, and `legbench plant` finds every drive within its
// ratings; each keeps its verdict in a whole lockstep `legbench run` (none safe-stops); the acceptance gait's stance keeps the promise of its generator (the foot moves with the
// belt and rests on the ground), checked with the C++ kinematics, not the generator's own.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include <legbench/bench/config/scenario.h>
#include <legbench/plant/hip_trajectory.h>
#include <legbench/plant/kinematics.h>
#include <legbench/plant/leg_model.h>
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace {

using legbench::config::load_scenario;
using legbench::config::Scenario;
using legbench::test::CliRun;
using legbench::test::run_legbench;

const std::string kSource = LEGBENCH_SOURCE_DIR;

std::vector<std::string> shipped_scenarios() {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(kSource + "/scenarios")) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

TEST(ShippedScenarios, EveryOneLoadsAndItsDrivesPass) {
  const std::vector<std::string> names = shipped_scenarios();
  ASSERT_GE(names.size(), 3u);
  const legbench::test::TestDirectory capture("legbench_shipped_scenarios_");
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const CliRun run = run_legbench("plant scenarios/" + name, capture.dir());
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.out.find("Motor selection: PASS"), std::string::npos) << run.out;
  }
}

// The verdict of each shipped scenario's whole run (exit 0 PASS, 1 FAIL; never 3, a safe stop), as
// measured before the load phase came in (level_walk could not run then: exit 3 in the ramp). natural_gait
// and level_walk fail on the drives' continuous rating only (README, docs/bring-up.md).
TEST(ShippedScenarios, EachRunKeepsItsVerdict) {
  const std::map<std::string, int> expected{{"acceptance_gait.yaml", 0}, {"level_walk.yaml", 1}, {"natural_gait.yaml", 1},
                                            {"seed_swing.yaml", 0},      {"seed_swing_hip.yaml", 0}};
  const legbench::test::TestDirectory dir("legbench_shipped_runs_");
  for (const std::string& name : shipped_scenarios()) {
    SCOPED_TRACE(name);
    const auto it = expected.find(name);
    ASSERT_NE(it, expected.end()) << "a new shipped scenario: add its verdict here";
    const CliRun run = run_legbench("run scenarios/" + name + " --lockstep --no-dds --quiet --out " +
                                        legbench::test::shell_quote((dir.dir() / "runs").string()),
                                    dir.dir());
    EXPECT_EQ(run.exit_code, it->second) << run.err;
  }
}

struct SoleContact {
  Eigen::Vector3d heel_m;  // sphere centres, world
  Eigen::Vector3d toe_m;
};

SoleContact sole_at(const Scenario& scenario, const legbench::plant::LegModel& model, double t_s) {
  const auto& contact = scenario.parameters.contact;
  const legbench::plant::LegFrames frames =
      legbench::plant::forward_kinematics(model, scenario.joints.sample(t_s).q, scenario.hip_motion().at(t_s).pose());
  return {frames.world_from[3] * contact.heel_center_frame3_m, frames.world_from[3] * contact.toe_center_frame3_m};
}

// Through stance (where the bench puts full weight on the leg: weight_fraction 1), with the hip at its
// scenario path: the sole touches the ground and rolls on the belt without slipping (the lowest
// sphere's centre moves at the belt speed less its radius times the foot's pitch rate: heel rocker,
// foot flat, then over the toe ball), within the error of resampling the solved paths as via-points.
TEST(AcceptanceGait, StanceFootRestsOnTheBeltAndMovesWithIt) {
  const Scenario scenario = load_scenario(kSource + "/scenarios/acceptance_gait.yaml");
  ASSERT_TRUE(scenario.contact.has_value());
  const legbench::plant::LegModel model = legbench::plant::LegModel::build(scenario.parameters);
  const legbench::plant::HipTrajectory hip = scenario.hip_motion();
  const double ground = scenario.contact->ground_y_m;
  const double belt = scenario.contact->treadmill_speed_mps;
  const double radius = scenario.parameters.contact.sphere_radius_m;
  ASSERT_GT(belt, 0.3);
  constexpr double kDt = 0.001;
  double worst_height_m = 0.0;
  double worst_speed_mps = 0.0;
  int stance_samples = 0;
  double lowest_clearance_m = 1.0;
  int swing_samples = 0;
  const double margin = 0.1 * scenario.cycle_s;  // swing: well away from any weight on the leg
  for (double t = 0.0; t < scenario.cycle_s; t += 0.01 * scenario.cycle_s) {
    const SoleContact now = sole_at(scenario, model, t);
    if (hip.weight_fraction(t) >= 0.999) {
      ++stance_samples;
      const SoleContact next = sole_at(scenario, model, t + kDt);
      // The lowest sphere carries the foot: the heel after heel strike, the toe ball after heel-off.
      const bool on_heel = now.heel_m.y() <= now.toe_m.y();
      const Eigen::Vector3d& centre = on_heel ? now.heel_m : now.toe_m;
      const Eigen::Vector3d& centre_next = on_heel ? next.heel_m : next.toe_m;
      worst_height_m = std::max(worst_height_m, std::abs(centre.y() - radius - ground));
      const auto pitch = [](const SoleContact& c) { return std::atan2(c.toe_m.y() - c.heel_m.y(), c.toe_m.x() - c.heel_m.x()); };
      const double pitch_rate = (pitch(next) - pitch(now)) / kDt;
      const double slip = (centre_next.x() - centre.x()) / kDt + radius * pitch_rate + belt;
      worst_speed_mps = std::max(worst_speed_mps, std::abs(slip));
    } else if (hip.weight_fraction(t) == 0.0 && hip.weight_fraction(t - margin) == 0.0 &&
               hip.weight_fraction(t + margin) == 0.0) {
      ++swing_samples;
      lowest_clearance_m = std::min({lowest_clearance_m, now.heel_m.y() - radius - ground, now.toe_m.y() - radius - ground});
    }
  }
  EXPECT_GE(stance_samples, 20);
  EXPECT_LT(worst_height_m, 1e-3);          // a loaded sphere sinks ~1.6 mm
  EXPECT_LT(worst_speed_mps, 0.03 * belt);  // a drawn gait misses by 50-100 %
  // In swing the foot clears the ground (with the hip at y_m; the loaded axis follows y_m in swing).
  EXPECT_GE(swing_samples, 20);
  EXPECT_GT(lowest_clearance_m, 0.004);
  // And the cycle starts with the foot in the air, so that the daemon ramps the leg up and down there.
  const SoleContact start = sole_at(scenario, model, 0.0);
  EXPECT_GT(std::min(start.heel_m.y(), start.toe_m.y()) - radius - ground, 0.03);
}

}  // namespace
