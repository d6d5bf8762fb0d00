// The scenarios the repository ships: each loads, and `legbench plant` finds every drive within its
// ratings; the acceptance gait's stance keeps the promise of its generator (the foot moves with the
// belt and rests on the ground), checked with the C++ kinematics, not the generator's own.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "bench/config/scenario.h"
#include "plant/kinematics.h"
#include "plant/leg_model.h"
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

// From foot flat (10 % of the cycle) to the lift (45 %), with the hip at its scenario path y_m: both
// spheres touch the ground and the heel moves at the belt speed, within the error of resampling the
// solved paths as via-points (0.7 mm, 2 % when this was written).
TEST(AcceptanceGait, StanceFootRestsOnTheBeltAndMovesWithIt) {
  const Scenario scenario = load_scenario(kSource + "/scenarios/acceptance_gait.yaml");
  ASSERT_TRUE(scenario.contact.has_value());
  const legbench::plant::LegModel model = legbench::plant::LegModel::build(scenario.parameters);
  const double ground = scenario.contact->ground_y_m;
  const double belt = scenario.contact->treadmill_speed_mps;
  const double radius = scenario.parameters.contact.sphere_radius_m;
  ASSERT_GT(belt, 0.3);
  constexpr double kDt = 0.001;
  double worst_height_m = 0.0;
  double worst_speed_mps = 0.0;
  for (double phase = 0.10; phase <= 0.45; phase += 0.01) {
    const double t = phase * scenario.cycle_s;
    const SoleContact now = sole_at(scenario, model, t);
    const SoleContact next = sole_at(scenario, model, t + kDt);
    worst_height_m = std::max({worst_height_m, std::abs(now.heel_m.y() - radius - ground),
                               std::abs(now.toe_m.y() - radius - ground)});
    worst_speed_mps = std::max(worst_speed_mps, std::abs((next.heel_m.x() - now.heel_m.x()) / kDt + belt));
  }
  EXPECT_LT(worst_height_m, 1e-3);  // the via-point spline vs the solved path; a loaded sphere sinks ~1.6 mm
  EXPECT_LT(worst_speed_mps, 0.03 * belt);  // a drawn gait misses by 50-100 %
  // And in swing the foot clears the ground (with the hip at y_m; the loaded axis follows y_m in swing).
  double lowest_clearance_m = 1.0;
  for (double phase = 0.50; phase <= 0.97; phase += 0.01) {
    const SoleContact now = sole_at(scenario, model, phase * scenario.cycle_s);
    lowest_clearance_m = std::min({lowest_clearance_m, now.heel_m.y() - radius - ground, now.toe_m.y() - radius - ground});
  }
  EXPECT_GT(lowest_clearance_m, 0.004);
}

}  // namespace
