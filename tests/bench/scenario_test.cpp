// The scenario, parameter and drive-data readers: every class of bad input gives its exact
// "FILE:LINE:COL: key.path: message"; good files give SI values.

#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include <legbench/bench/config/config_error.h>
#include <legbench/bench/config/drive_data.h>
#include <legbench/bench/config/scenario.h>
#include <legbench/bench/config/yaml_location.h>
#include <legbench/plant/drive_parameters.h>
#include "tests/support/test_directory.h"

namespace {

using legbench::config::ConfigError;
using legbench::config::load_scenario;
using legbench::config::Scenario;

constexpr double kDeg = std::numbers::pi / 180.0;

const std::string kSource = LEGBENCH_SOURCE_DIR;
std::string data_file(const std::string& name) { return kSource + "/tests/data/scenarios/" + name; }

// The message of the ConfigError that loading `path` throws ("" if it loads).
std::string load_error(const std::string& path) {
  try {
    (void)load_scenario(path);
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

// A fresh per-test temporary directory; write() puts a file in it and returns its path.
struct TempFiles : legbench::test::TestDirectory {
  TempFiles() : TestDirectory("legbench_scenario_test_") {}
};

// A valid scenario head; tests append blocks to it. Lines 1-6.
const std::string kJoints =
    "cycle_s: 2.5\n"
    "trajectory:\n"
    "  joints:\n"
    "    knee:     [[0, 0], [1.25, 60], [2.5, 0]]\n"
    "    ankle_pf: [[0, 0], [1.25, -20], [2.5, 0]]\n"
    "    ankle_ie: [[0, 0], [1.25, 5], [2.5, 0]]\n";

struct BadFile {
  const char* file;
  const char* message;  // everything after "PATH:"
};

class BadScenarioFile : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadScenarioFile, GivesFileLineColumnKeyAndMessage) {
  const BadFile& bad = GetParam();
  const std::string path = data_file(bad.file);
  EXPECT_EQ(load_error(path), path + ":" + bad.message);
}

INSTANTIATE_TEST_SUITE_P(
    EachClassOfBadInput, BadScenarioFile,
    ::testing::Values(
        BadFile{"bad_syntax.yaml", "6:5: (syntax): invalid YAML: end of sequence flow not found"},
        BadFile{"unknown_key.yaml", "5:3: trajectory.jionts: unknown key 'jionts' (did you mean 'joints'?)"},
        BadFile{"wrong_type.yaml", "2:10: cycle_s: expected a number, got 'fast'"},
        BadFile{"missing_key.yaml", "4:3: trajectory.joints: missing required key"},
        BadFile{"times_not_increasing.yaml", "14:10: trajectory.joints.knee: times must increase (1.25 after 1.3)"},
        BadFile{"first_time_not_zero.yaml",
                "5:17: trajectory.joints.ankle_pf: first via-point must be at t = 0 (got 0.1)"},
        BadFile{"last_time_not_cycle.yaml",
                "6:36: trajectory.joints.ankle_ie: last via-point must be at t = cycle_s = 2.5 (got 2.4)"},
        BadFile{"missing_joint.yaml",
                "4:5: trajectory.joints.ankle_ie: missing required key (every joint needs a trajectory)"},
        BadFile{"out_of_range.yaml",
                "5:31: trajectory.joints.knee: angle 130 deg at t = 1.25 is outside the knee's range -5 .. 120 deg"},
        BadFile{"weight_fraction_range.yaml",
                "10:36: hip.weight_fraction: weight fraction 1.5 at t = 1.25 is outside the range 0 .. 1"},
        BadFile{"loaded_without_mass.yaml",
                "8:3: hip.load_mass_kg: missing required key (hip mode loaded needs the mass the bench puts on the leg)"},
        BadFile{"negative_mass.yaml", "8:21: parameters.masses_kg: must be > 0 (got -1.34)"},
        BadFile{"bad_control_mode.yaml",
                "9:31: control.mode.ankle_pf: unknown control mode 'velocity' (expected csp, csv or cst: cyclic "
                "synchronous position, velocity or torque)"}),
    [](const ::testing::TestParamInfo<BadFile>& info) {
      std::string name = info.param.file;
      return name.substr(0, name.find('.'));
    });

TEST(ScenarioErrors, MissingFileSaysCannotOpen) {
  EXPECT_EQ(load_error("no/such/scenario.yaml"), "no/such/scenario.yaml: cannot open: No such file or directory");
}

TEST(ScenarioErrors, DirectorySaysCannotOpen) {
  EXPECT_EQ(load_error(kSource + "/tests"), kSource + "/tests: cannot open: a directory, not a regular file");
}

TEST(ScenarioErrors, EmptyFileIsNotAMap) {
  TempFiles files;
  const std::string path = files.write("empty.yaml", "# nothing here\n");
  EXPECT_EQ(load_error(path), path + ":1:1: (root): expected a map, got nothing (null)");
}

TEST(ScenarioErrors, UnknownTopLevelKeyWithoutCloseMatchListsTheKnownKeys) {
  TempFiles files;
  const std::string path = files.write("x.yaml", kJoints + "operator: {}\n");
  EXPECT_EQ(load_error(path), path + ":7:1: operator: unknown key 'operator' (known keys: name, cycle_s, cycles, "
                                     "sample_period_s, trajectory, hip, contact, parameters, acceptance, control)");
}

TEST(ScenarioErrors, UnknownKeysAreCaughtAtEveryLevel) {
  TempFiles files;
  const std::string a = files.write("a.yaml", kJoints + "hip:\n  thigh_rad: [[0, 0], [2.5, 0]]\n");
  EXPECT_EQ(load_error(a), a + ":8:3: hip.thigh_rad: unknown key 'thigh_rad' (did you mean 'thigh_deg'?)");
  const std::string b = files.write("b.yaml", kJoints + "parameters:\n  mass_kg: [1, 1, 1]\n");
  EXPECT_EQ(load_error(b), b + ":8:3: parameters.mass_kg: unknown key 'mass_kg' (did you mean 'masses_kg'?)");
  const std::string c = files.write("c.yaml", kJoints + "parameters:\n  contact:\n    stifness_N_per_m1_5: 1e6\n");
  EXPECT_EQ(load_error(c), c + ":9:5: parameters.contact.stifness_N_per_m1_5: unknown key 'stifness_N_per_m1_5' "
                               "(did you mean 'stiffness_N_per_m1_5'?)");
  const std::string d = files.write("d.yaml", kJoints + "contact:\n  ground_m: -0.9\n");
  EXPECT_EQ(load_error(d), d + ":8:3: contact.ground_m: unknown key 'ground_m' (did you mean 'ground_y_m'?)");
}

TEST(ScenarioErrors, DuplicateKey) {
  TempFiles files;
  const std::string path = files.write("dup.yaml", kJoints + "cycle_s: 3\n");
  EXPECT_EQ(load_error(path), path + ":7:1: cycle_s: duplicate key (first given at line 1)");
}

TEST(ScenarioErrors, WrongTypes) {
  TempFiles files;
  const std::string a = files.write("a.yaml", kJoints + "parameters:\n  masses_kg: 1.74\n");
  EXPECT_EQ(load_error(a), a + ":8:14: parameters.masses_kg: expected a list of 3 items, got '1.74'");
  const std::string b = files.write("b.yaml", kJoints + "cycles: 1.5\n");
  EXPECT_EQ(load_error(b), b + ":7:9: cycles: expected an integer, got '1.5'");
  const std::string c = files.write("c.yaml", kJoints + "hip: prescribed\n");
  EXPECT_EQ(load_error(c), c + ":7:6: hip: expected a map, got 'prescribed'");
  const std::string d = files.write("d.yaml", kJoints + "parameters:\n  reflected_inertia: yes please\n");
  EXPECT_EQ(load_error(d), d + ":8:22: parameters.reflected_inertia: expected true or false, got 'yes please'");
  const std::string e = files.write(
      "e.yaml", "cycle_s: 2.5\ntrajectory:\n  joints:\n    knee: [[0, 0], [1.25], [2.5, 0]]\n"
                "    ankle_pf: [[0, 0], [2.5, 0]]\n    ankle_ie: [[0, 0], [2.5, 0]]\n");
  EXPECT_EQ(load_error(e), e + ":4:20: trajectory.joints.knee: each via-point is [t_s, value], got a list of 1 items");
}

TEST(ScenarioErrors, UnknownModes) {
  TempFiles files;
  const std::string a =
      files.write("a.yaml", "cycle_s: 2.5\ntrajectory:\n  mode: cubic\n  joints: {}\n");
  EXPECT_EQ(load_error(a), a + ":3:9: trajectory.mode: unknown trajectory mode 'cubic' (expected cubic_rest or "
                               "periodic_spline; did you mean 'cubic_rest'?)");
  const std::string b = files.write("b.yaml", kJoints + "hip:\n  mode: load\n");
  EXPECT_EQ(load_error(b),
            b + ":8:9: hip.mode: unknown hip mode 'load' (expected prescribed or loaded; did you mean 'loaded'?)");
}

TEST(ScenarioErrors, PeriodicSplineNeedsEqualEndsAndMustStayInRange) {
  TempFiles files;
  const std::string a = files.write(
      "a.yaml", "cycle_s: 2.5\ntrajectory:\n  mode: periodic_spline\n  joints:\n"
                "    knee:     [[0, 0], [1.25, 60], [2.5, 1]]\n"
                "    ankle_pf: [[0, 0], [1.25, -20], [2.5, 0]]\n"
                "    ankle_ie: [[0, 0], [1.25, 5], [2.5, 0]]\n");
  EXPECT_EQ(load_error(a),
            a + ":5:42: trajectory.joints.knee: periodic_spline needs the last value equal to the first (0 vs 1)");
  // A spline through 0, 118, 118, 0 overshoots 120 deg between the two 118s.
  const std::string b = files.write(
      "b.yaml", "cycle_s: 2.5\ntrajectory:\n  joints:\n"
                "    knee: {mode: periodic_spline, points: [[0, 0], [1.0, 118], [1.5, 118], [2.5, 0]]}\n"
                "    ankle_pf: [[0, 0], [1.25, -20], [2.5, 0]]\n"
                "    ankle_ie: [[0, 0], [1.25, 5], [2.5, 0]]\n");
  const std::string message = load_error(b);
  EXPECT_EQ(message.rfind(b + ":4:43: trajectory.joints.knee: the periodic_spline between the via-points leaves the "
                              "knee's range -5 .. 120 deg: it reaches 1",
                          0),
            0u)
      << message;
}

TEST(ScenarioErrors, TopLevelNumbers) {
  TempFiles files;
  const std::string a = files.write("a.yaml", "cycle_s: -1\n");
  EXPECT_EQ(load_error(a), a + ":1:10: cycle_s: must be > 0 s (got -1)");
  const std::string b = files.write("b.yaml", kJoints + "sample_period_s: 0\n");
  EXPECT_EQ(load_error(b), b + ":7:18: sample_period_s: must be > 0 s (got 0)");
  const std::string c = files.write("c.yaml", kJoints + "cycles: 0\n");
  EXPECT_EQ(load_error(c), c + ":7:9: cycles: must be an integer from 1 to 100000 (got 0)");
  const std::string d = files.write("d.yaml", "trajectory: {}\n");
  EXPECT_EQ(load_error(d), d + ":1:1: cycle_s: missing required key");
}

TEST(ScenarioErrors, HipKeysOfTheLoadedModeAreRejectedWhenPrescribed) {
  TempFiles files;
  const std::string a = files.write("a.yaml", kJoints + "hip:\n  load_mass_kg: 40\n");
  EXPECT_EQ(load_error(a), a + ":8:3: hip.load_mass_kg: only used with hip mode: loaded (this hip is prescribed)");
  const std::string b = files.write("b.yaml", kJoints + "hip:\n  mode: loaded\n  load_mass_kg: -3\n");
  EXPECT_EQ(load_error(b), b + ":9:17: hip.load_mass_kg: must be > 0 and at most 200 kg (got -3)");
}

TEST(ScenarioErrors, ContactAndParameterRanges) {
  TempFiles files;
  const std::string a = files.write("a.yaml", kJoints + "contact:\n  ground_y_m: -0.95\n  treadmill_speed_mps: -1\n");
  EXPECT_EQ(load_error(a),
            a + ":9:24: contact.treadmill_speed_mps: must be from 0 to 10 m/s (the belt moves backward, world -X, at this speed)");
  const std::string b = files.write("b.yaml", kJoints + "contact: {treadmill_speed_mps: 1}\n");
  EXPECT_EQ(load_error(b), b + ":7:10: contact.ground_y_m: missing required key");
  const std::string c = files.write(
      "c.yaml", kJoints + "parameters:\n  inertias_kgm2: [[1, 1, 3], [0.1, 0.1, 0.01], [0.1, 0.1, 0.01]]\n");
  EXPECT_EQ(load_error(c), c + ":8:19: parameters.inertias_kgm2: principal moments must obey the triangle inequality "
                               "(a rigid body has I1 <= I2 + I3): 1, 1, 3");
  const std::string d = files.write(
      "d.yaml", kJoints + "parameters:\n  inertias_kgm2:\n    - [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]\n"
                          "    - [0.1, 0.1, 0.01]\n    - [0.1, 0.1, 0.01]\n");
  EXPECT_EQ(load_error(d), d + ":9:7: parameters.inertias_kgm2: inertia matrix must be symmetric");
  const std::string e = files.write(
      "e.yaml", kJoints + "parameters:\n  contact: {static_friction: 0.5, dynamic_friction: 0.8}\n");
  EXPECT_EQ(load_error(e), e + ":8:53: parameters.contact.dynamic_friction: dynamic_friction (0.8) must not exceed "
                               "static_friction (0.5)");
  const std::string f =
      files.write("f.yaml", kJoints + "parameters:\n  reflected_inertia: true\n  reflected_inertia_kgm2: [0, 0, 0]\n");
  EXPECT_EQ(load_error(f), f + ":9:3: parameters.reflected_inertia_kgm2: give either reflected_inertia (from "
                               "drives.yaml) or reflected_inertia_kgm2, not both");
}

TEST(ScenarioErrors, AcceptanceLimits) {
  TempFiles files;
  const std::string a = files.write("a.yaml", kJoints + "acceptance:\n  following_error_max_deg: 0\n");
  EXPECT_EQ(load_error(a), a + ":8:28: acceptance.following_error_max_deg: must be > 0 deg (got 0)");
  const std::string b = files.write("b.yaml", kJoints + "acceptance:\n  following_error_max_deg: {knee: 1, ankle_pf: 1}\n");
  EXPECT_EQ(load_error(b), b + ":8:28: acceptance.following_error_max_deg.ankle_ie: missing required key");
  const std::string c = files.write("c.yaml", kJoints + "acceptance:\n  overruns_max: -1\n");
  EXPECT_EQ(load_error(c), c + ":8:17: acceptance.overruns_max: must be an integer >= 0 (got -1)");
  const std::string d = files.write("d.yaml", kJoints + "acceptance:\n  overrun_max: 1\n");
  EXPECT_EQ(load_error(d), d + ":8:3: acceptance.overrun_max: unknown key 'overrun_max' (did you mean 'overruns_max'?)");
  const std::string e = files.write("e.yaml", kJoints + "acceptance:\n  drive_temperature_max_C: -300\n");
  EXPECT_EQ(load_error(e), e + ":8:28: acceptance.drive_temperature_max_C: must be > -273.15 degC (got -300)");
  const std::string f = files.write("f.yaml", kJoints + "acceptance:\n  drive_temperature_max_C: hot\n");
  EXPECT_NE(load_error(f).find(f + ":8:28: acceptance.drive_temperature_max_C: "), std::string::npos) << load_error(f);
  const std::string g = files.write("g.yaml", kJoints + "acceptance:\n  model_check_coverage_min: 1.5\n");
  EXPECT_EQ(load_error(g), g + ":8:29: acceptance.model_check_coverage_min: must be in [0, 1]");
}

TEST(ScenarioErrors, ControlModesAndGains) {
  TempFiles files;
  const std::string a = files.write("a.yaml", kJoints + "control:\n  mode: csx\n");
  EXPECT_EQ(load_error(a), a + ":8:9: control.mode: unknown control mode 'csx' (expected csp, csv or cst: cyclic "
                               "synchronous position, velocity or torque; did you mean 'csp'?)");
  const std::string b = files.write("b.yaml", kJoints + "control:\n  mode: {knee: cst, ankle_pf: cst}\n");
  EXPECT_EQ(load_error(b), b + ":8:9: control.mode.ankle_ie: missing required key (a per-joint mode names every joint)");
  const std::string c = files.write("c.yaml", kJoints + "control:\n  mode: csp\n  cst_kp_Nm_per_deg: 30\n");
  EXPECT_EQ(load_error(c), c + ":9:3: control.cst_kp_Nm_per_deg: only used with control mode cst (no joint runs cst)");
  const std::string d = files.write("d.yaml", kJoints + "control:\n  mode: cst\n  cst_kd_Nms_per_deg: 0\n");
  EXPECT_EQ(load_error(d), d + ":9:23: control.cst_kd_Nms_per_deg: must be > 0 N m s/deg (got 0)");
  const std::string e = files.write("e.yaml", kJoints + "control:\n  csv_kp_per_s: 20\n");
  EXPECT_EQ(load_error(e), e + ":8:3: control.csv_kp_per_s: only used with control mode csv (no joint runs csv)");
  const std::string f = files.write("f.yaml", kJoints + "control:\n  mode: csv\n  csv_kp_per_s: {knee: 20, ankle_pf: -1, ankle_ie: 20}\n");
  EXPECT_EQ(load_error(f), f + ":9:38: control.csv_kp_per_s.ankle_pf: must be > 0 1/s (got -1)");
  const std::string g = files.write("g.yaml", kJoints + "control:\n  modes: csv\n");
  EXPECT_EQ(load_error(g), g + ":8:3: control.modes: unknown key 'modes' (did you mean 'mode'?)");
}

TEST(GoodScenario, ControlModesPerJointAndGainsInSi) {
  TempFiles files;
  const Scenario defaults = load_scenario(files.write("a.yaml", kJoints));
  for (const legbench::config::ControlMode mode : defaults.control.modes) {
    EXPECT_EQ(mode, legbench::config::ControlMode::csp);
  }
  const Scenario all = load_scenario(files.write("b.yaml", kJoints + "control:\n  mode: cst\n"));
  for (const legbench::config::ControlMode mode : all.control.modes) EXPECT_EQ(mode, legbench::config::ControlMode::cst);
  EXPECT_EQ(all.control.cst_kp_Nm_per_rad, legbench::config::ControlScenario{}.cst_kp_Nm_per_rad);
  const Scenario set = load_scenario(files.write(
      "c.yaml", kJoints + "control:\n  mode: {knee: cst, ankle_pf: csv, ankle_ie: csp}\n  csv_kp_per_s: 30\n"
                          "  cst_kp_Nm_per_deg: {knee: 40, ankle_pf: 30, ankle_ie: 10}\n  cst_kd_Nms_per_deg: 1\n"));
  EXPECT_EQ(set.control.modes[0], legbench::config::ControlMode::cst);
  EXPECT_EQ(set.control.modes[1], legbench::config::ControlMode::csv);
  EXPECT_EQ(set.control.modes[2], legbench::config::ControlMode::csp);
  EXPECT_EQ(set.control.csv_kp_per_s[2], 30.0);  // (deg/s)/deg = (rad/s)/rad
  EXPECT_NEAR(set.control.cst_kp_Nm_per_rad[0], 40.0 / kDeg, 1e-9);
  EXPECT_NEAR(set.control.cst_kp_Nm_per_rad[2], 10.0 / kDeg, 1e-9);
  EXPECT_NEAR(set.control.cst_kd_Nms_per_rad[1], 1.0 / kDeg, 1e-9);
}

TEST(GoodScenario, AcceptanceLimitsInSiWithDefaults) {
  TempFiles files;
  const Scenario defaults = load_scenario(files.write("a.yaml", kJoints));
  EXPECT_NEAR(defaults.acceptance.following_error_max_rad[2], 1.0 * kDeg, 1e-15);
  EXPECT_FALSE(defaults.acceptance.current_max_A.has_value());
  EXPECT_EQ(defaults.acceptance.overruns_max, 0);
  EXPECT_EQ(defaults.acceptance.telemetry_loss_max, 0);
  EXPECT_EQ(defaults.acceptance.drive_temperature_max_C, (std::array<double, 3>{100.0, 100.0, 100.0}));
  EXPECT_EQ(defaults.acceptance.model_check_coverage_min, 0.1);
  const Scenario warm = load_scenario(files.write(
      "w.yaml", kJoints + "acceptance:\n  drive_temperature_max_C: {knee: 80, ankle_pf: 90, ankle_ie: 70.5}\n"));
  EXPECT_EQ(warm.acceptance.drive_temperature_max_C, (std::array<double, 3>{80.0, 90.0, 70.5}));
  const Scenario set = load_scenario(files.write(
      "b.yaml", kJoints + "acceptance:\n  following_error_max_deg: {knee: 2, ankle_pf: 1.5, ankle_ie: 0.5}\n"
                          "  current_max_A: 6\n  overruns_max: 3\n  wakeup_latency_p999_max_us: 250\n"
                          "  telemetry_loss_max: 1\n"));
  EXPECT_NEAR(set.acceptance.following_error_max_rad[0], 2.0 * kDeg, 1e-15);
  EXPECT_NEAR(set.acceptance.following_error_max_rad[1], 1.5 * kDeg, 1e-15);
  EXPECT_NEAR(set.acceptance.following_error_max_rad[2], 0.5 * kDeg, 1e-15);
  ASSERT_TRUE(set.acceptance.current_max_A.has_value());
  EXPECT_EQ((*set.acceptance.current_max_A)[1], 6.0);
  EXPECT_EQ(set.acceptance.overruns_max, 3);
  EXPECT_DOUBLE_EQ(set.acceptance.wakeup_latency_p999_max_s, 250e-6);
  EXPECT_EQ(set.acceptance.telemetry_loss_max, 1);
}

TEST(GoodScenario, SeedSwingParsesToSiValues) {
  const Scenario s = load_scenario(kSource + "/scenarios/seed_swing.yaml");
  EXPECT_EQ(s.name, "seed_swing");
  EXPECT_DOUBLE_EQ(s.cycle_s, 2.5);
  EXPECT_EQ(s.cycles, 1);
  EXPECT_DOUBLE_EQ(s.sample_period_s, 0.001);
  EXPECT_EQ(s.sample_count(), 2501u);
  EXPECT_EQ(s.trajectory_mode, legbench::plant::TrajectoryMode::cubic_rest);
  EXPECT_FALSE(s.hip.has_value());
  EXPECT_FALSE(s.contact.has_value());
  EXPECT_FALSE(s.reflected_inertia);
  // Degrees became radians.
  const auto mid = s.joints.sample(1.25);
  EXPECT_NEAR(mid.q[0], 60.0 * kDeg, 1e-15);
  EXPECT_NEAR(mid.q[1], -20.0 * kDeg, 1e-15);
  EXPECT_NEAR(mid.q[2], 5.0 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(s.joints.joint(legbench::plant::Joint::knee).points()[1].value, 60.0 * kDeg);
  // Rest-to-rest cubic: the peak speed is 1.5 x 60 deg / 1.25 s at t = 0.625 s.
  EXPECT_NEAR(s.joints.sample(0.625).qd[0], 1.5 * 60.0 * kDeg / 1.25, 1e-12);
  // No hip block: a fixed socket at the origin, thigh vertical.
  const auto hip = s.hip_motion().at(0.7);
  EXPECT_EQ(hip.position_m, Eigen::Vector2d::Zero());
  EXPECT_EQ(hip.thigh_rad, 0.0);
  // Default parameters.
  EXPECT_DOUBLE_EQ(s.parameters.masses_kg[0], 1.74);
  EXPECT_EQ(s.parameters.reflected_inertia_kgm2, legbench::plant::JointVector::Zero());
}

TEST(GoodScenario, SeedSwingHipHasThePrescribedHipInSi) {
  const Scenario s = load_scenario(kSource + "/scenarios/seed_swing_hip.yaml");
  ASSERT_TRUE(s.hip.has_value());
  EXPECT_EQ(s.hip->mode, legbench::config::HipMode::prescribed);
  ASSERT_TRUE(s.hip->trajectories.thigh_rad.has_value());
  EXPECT_NEAR(s.hip->trajectories.thigh_rad->points()[0].value, 20.0 * kDeg, 1e-15);
  const auto hip = s.hip_motion();
  EXPECT_NEAR(hip.at(0.0).thigh_rad, 20.0 * kDeg, 1e-15);
  EXPECT_NEAR(hip.at(1.25).thigh_rad, -10.0 * kDeg, 1e-15);
  EXPECT_NEAR(hip.at(0.625).position_m.y(), -0.04, 1e-15);
  EXPECT_NEAR(hip.at(1.875).position_m.y(), -0.04, 1e-15);
  EXPECT_NEAR(hip.at(0.3).position_m.x(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(hip.weight_fraction(1.0), 1.0);
}

TEST(GoodScenario, LoadedHipDefaultsAndOwnModes) {
  TempFiles files;
  const std::string path = files.write(
      "loaded.yaml",
      "cycle_s: 2\ncycles: 3\nsample_period_s: 0.002\n"
      "trajectory:\n  mode: periodic_spline\n  joints:\n"
      "    knee:     {mode: cubic_rest, points: [[0, 0], [1, 60], [2, 10]]}\n"
      "    ankle_pf: [[0, 0], [1, -10], [2, 0]]\n"
      "    ankle_ie: [[0, 0], [2, 0]]\n"
      "hip:\n  mode: loaded\n  trajectory_mode: cubic_rest\n  load_mass_kg: 40\n"
      "  y_m: [[0, 0], [1, -0.04], [2, -0.01]]\n"
      "  weight_fraction: {mode: periodic_spline, points: [[0, 1], [1, 0], [2, 1]]}\n"
      "contact:\n  ground_y_m: -0.95\n  treadmill_speed_mps: 1.2\n");
  const Scenario s = load_scenario(path);
  EXPECT_EQ(s.name, "loaded");
  EXPECT_EQ(s.cycles, 3);
  EXPECT_EQ(s.sample_count(), 3001u);
  EXPECT_DOUBLE_EQ(s.duration_s(), 6.0);
  EXPECT_EQ(s.joints.joint(legbench::plant::Joint::knee).mode(), legbench::plant::TrajectoryMode::cubic_rest);
  EXPECT_EQ(s.joints.joint(legbench::plant::Joint::ankle_pf).mode(), legbench::plant::TrajectoryMode::periodic_spline);
  ASSERT_TRUE(s.hip.has_value());
  EXPECT_EQ(s.hip->mode, legbench::config::HipMode::loaded);
  EXPECT_DOUBLE_EQ(s.hip->load_mass_kg, 40.0);
  EXPECT_DOUBLE_EQ(s.hip->axis_stiffness_N_per_m, 2.0e4);
  EXPECT_DOUBLE_EQ(s.hip->axis_damping_Ns_per_m, 2.0 * std::sqrt(2.0e4 * 40.0));
  EXPECT_EQ(s.hip->trajectories.y_m->mode(), legbench::plant::TrajectoryMode::cubic_rest);
  EXPECT_EQ(s.hip->trajectories.weight_fraction->mode(), legbench::plant::TrajectoryMode::periodic_spline);
  EXPECT_DOUBLE_EQ(s.hip_motion().weight_fraction(1.0), 0.0);
  ASSERT_TRUE(s.contact.has_value());
  EXPECT_DOUBLE_EQ(s.contact->ground_y_m, -0.95);
  EXPECT_DOUBLE_EQ(s.contact->treadmill_speed_mps, 1.2);
  const legbench::plant::SimulationOptions options = s.simulation_options();
  EXPECT_EQ(options.hip_mode, legbench::plant::HipMode::loaded);
  EXPECT_DOUBLE_EQ(options.dt_s, 0.002);
  EXPECT_DOUBLE_EQ(options.load_mass_kg, 40.0);
  EXPECT_DOUBLE_EQ(*options.axis_damping_Ns_per_m, 2.0 * std::sqrt(2.0e4 * 40.0));
  EXPECT_TRUE(options.ground);
  EXPECT_DOUBLE_EQ(options.ground_y_m, -0.95);
  EXPECT_DOUBLE_EQ(options.treadmill_speed_mps, 1.2);
}

TEST(GoodScenario, ParameterOverridesAreApplied) {
  TempFiles files;
  const std::string path = files.write(
      "params.yaml",
      kJoints +
          "parameters:\n"
          "  l1_m: 0.40\n  d3_m: 0.22\n  thigh_length_m: 0.44\n"
          "  masses_kg: [2.0, 1.0, 0.9]\n  link_radius_m: 0.025\n"
          "  coms_m: [[0.2, 0, 0], [0, -0.1, 0.01], [0.01, 0, 0.1]]\n"
          "  inertias_kgm2:\n"
          "    - [0.03, 0.03, 0.0006]\n"
          "    - [[0.006, 0.0001, 0], [0.0001, 0.0004, 0], [0, 0, 0.006]]\n"
          "    - [0.005, 0.005, 0.0004]\n"
          "  viscous_friction_Nms_per_rad: [0.1, 0.2, 0.3]\n"
          "  coulomb_friction_Nm: [0.5, 0.4, 0.3]\n"
          "  friction_velocity_scale_radps: 0.02\n"
          "  gravity_mps2: 9.80665\n"
          "  reflected_inertia: true\n"
          "  contact:\n"
          "    sphere_radius_m: 0.012\n    heel_center_frame3_m: [0.08, 0, -0.06]\n"
          "    toe_center_frame3_m: [0.08, 0, 0.21]\n    stiffness_N_per_m1_5: 4e6\n"
          "    dissipation_s_per_m: 0.8\n    static_friction: 1.0\n    dynamic_friction: 0.8\n"
          "    viscous_friction_s_per_m: 0.1\n    transition_velocity_mps: 0.03\n");
  const Scenario s = load_scenario(path);
  const auto& p = s.parameters;
  EXPECT_DOUBLE_EQ(p.l1_m, 0.40);
  EXPECT_DOUBLE_EQ(p.d3_m, 0.22);
  EXPECT_DOUBLE_EQ(p.thigh_length_m, 0.44);
  EXPECT_DOUBLE_EQ(p.masses_kg[0], 2.0);
  EXPECT_DOUBLE_EQ(p.masses_kg[2], 0.9);
  EXPECT_DOUBLE_EQ(p.link_radius_m, 0.025);
  ASSERT_TRUE(p.coms_m.has_value());
  EXPECT_EQ((*p.coms_m)[1], Eigen::Vector3d(0, -0.1, 0.01));
  ASSERT_TRUE(p.inertias_kgm2.has_value());
  EXPECT_DOUBLE_EQ((*p.inertias_kgm2)[0](2, 2), 0.0006);
  EXPECT_DOUBLE_EQ((*p.inertias_kgm2)[0](0, 1), 0.0);
  EXPECT_DOUBLE_EQ((*p.inertias_kgm2)[1](1, 0), 0.0001);
  EXPECT_EQ(p.viscous_friction_Nms_per_rad, legbench::plant::JointVector(0.1, 0.2, 0.3));
  EXPECT_EQ(p.coulomb_friction_Nm, legbench::plant::JointVector(0.5, 0.4, 0.3));
  EXPECT_DOUBLE_EQ(p.friction_velocity_scale_radps, 0.02);
  EXPECT_DOUBLE_EQ(p.gravity_mps2, 9.80665);
  EXPECT_TRUE(s.reflected_inertia);
  EXPECT_EQ(p.reflected_inertia_kgm2,
            legbench::plant::reflected_inertias_kgm2(legbench::config::default_drive_data()));
  EXPECT_GT(p.reflected_inertia_kgm2[0], 0.1);
  EXPECT_DOUBLE_EQ(p.contact.sphere_radius_m, 0.012);
  EXPECT_EQ(p.contact.heel_center_frame3_m, Eigen::Vector3d(0.08, 0, -0.06));
  EXPECT_EQ(p.contact.toe_center_frame3_m, Eigen::Vector3d(0.08, 0, 0.21));
  EXPECT_DOUBLE_EQ(p.contact.stiffness_N_per_m1_5, 4e6);
  EXPECT_DOUBLE_EQ(p.contact.dissipation_s_per_m, 0.8);
  EXPECT_DOUBLE_EQ(p.contact.static_friction, 1.0);
  EXPECT_DOUBLE_EQ(p.contact.dynamic_friction, 0.8);
  EXPECT_DOUBLE_EQ(p.contact.viscous_friction_s_per_m, 0.1);
  EXPECT_DOUBLE_EQ(p.contact.transition_velocity_mps, 0.03);
}

TEST(GoodScenario, ExplicitReflectedInertia) {
  TempFiles files;
  const Scenario s =
      load_scenario(files.write("r.yaml", kJoints + "parameters:\n  reflected_inertia_kgm2: [0.1, 0.2, 0.05]\n"));
  EXPECT_FALSE(s.reflected_inertia);
  EXPECT_EQ(s.parameters.reflected_inertia_kgm2, legbench::plant::JointVector(0.1, 0.2, 0.05));
}

// ---- drive data ----

TEST(DriveData, BuiltInFileParsesWithTheDocumentedChoices) {
  using namespace legbench::plant;
  const DriveSet& drives = legbench::config::default_drive_data();
  const DriveParameters& knee = drives[0];
  EXPECT_EQ(knee.joint, "knee");
  EXPECT_EQ(knee.motor.id, "dcx35l_gb_kl_24v");
  EXPECT_DOUBLE_EQ(knee.motor.nominal_voltage_V, 24.0);
  EXPECT_DOUBLE_EQ(knee.motor.torque_constant_Nm_per_A, 0.0293);
  EXPECT_NEAR(knee.motor.speed_constant_radps_per_V * knee.motor.torque_constant_Nm_per_A, 1.0, 0.01);
  EXPECT_DOUBLE_EQ(knee.motor.rotor_inertia_kgm2, 99.5e-7);
  EXPECT_NEAR(knee.motor.max_speed_radps, 10000 * 2 * std::numbers::pi / 60, 1e-9);
  EXPECT_DOUBLE_EQ(knee.gearhead.ratio, 16.0);
  EXPECT_DOUBLE_EQ(drives[2].gearhead.ratio, 15.0);
  EXPECT_EQ(knee.encoder.quadrature_counts_per_turn, 4096);
  EXPECT_EQ(knee.linkage.type, LinkageType::ball_screw_lever);
  EXPECT_EQ(drives[2].linkage.type, LinkageType::gear_stage);
  // N = 16 x 2 pi x 12 mm / 10 mm.
  EXPECT_NEAR(total_ratio(knee), 16.0 * 2.0 * std::numbers::pi * 1.2, 1e-12);
  EXPECT_NEAR(total_ratio(drives[2]), 60.0, 1e-12);
  // ~7 rad/s at the gearhead's 8000 rpm input limit.
  EXPECT_NEAR(drive_speed_limit_radps(knee) / total_ratio(knee), 6.95, 0.01);
  // Reflected inertia (J_rotor + J_gear) N^2.
  const double n = total_ratio(knee);
  EXPECT_NEAR(reflected_inertia_kgm2(knee), (99.5e-7 + 15e-7) * n * n, 1e-15);
}

TEST(DriveData, MotorSideTorqueFollowsThePowerFlow) {
  using namespace legbench::plant;
  const DriveParameters& knee = legbench::config::default_drive_data()[0];
  const double n = total_ratio(knee), eta = total_efficiency(knee);
  EXPECT_NEAR(motor_torque_Nm(knee, 10.0, 1.0), 10.0 / (n * eta), 1e-12);   // motor drives the joint
  EXPECT_NEAR(motor_torque_Nm(knee, 10.0, -1.0), 10.0 * eta / n, 1e-12);   // joint back-drives the motor
  EXPECT_NEAR(motor_torque_Nm(knee, -10.0, 0.0), -10.0 / (n * eta), 1e-12);  // holding: the motor supplies it
  EXPECT_NEAR(motor_speed_radps(knee, 2.0), 2.0 * n, 1e-12);
  EXPECT_NEAR(gearhead_output_torque_Nm(knee, 10.0, 1.0), 10.0 / (linkage_ratio(knee.linkage) * 0.9), 1e-12);
  EXPECT_NEAR(joint_counts_per_rad(knee), 4096 * n / (2 * std::numbers::pi), 1e-9);
  // Voltage: R i + omega / k_n; at stall torque and standstill it is the nominal voltage.
  EXPECT_NEAR(motor_voltage_V(knee.motor, knee.motor.stall_torque_Nm, 0.0), 24.0, 0.05);
}

// Blended near standstill as the emulator's train is (s = sign(tau) tanh(qd / 0.05 rad/s)): no loss
// counted when still, the hard switch's values from ~5 x 0.05 rad/s on, odd in (torque, speed), and the hard
// switch again with a blend speed of 0.
TEST(DriveData, BlendedMotorTorqueCountsNoLossAtStandstill) {
  using namespace legbench::plant;
  const DriveParameters& knee = legbench::config::default_drive_data()[0];
  const double n = total_ratio(knee), eta = total_efficiency(knee);
  EXPECT_NEAR(blended_motor_torque_Nm(knee, 10.0, 0.0), 10.0 / n, 1e-12);
  EXPECT_NEAR(blended_motor_torque_Nm(knee, 10.0, 0.5), motor_torque_Nm(knee, 10.0, 0.5), 1e-6);
  EXPECT_NEAR(blended_motor_torque_Nm(knee, 10.0, -0.5), motor_torque_Nm(knee, 10.0, -0.5), 1e-6);
  EXPECT_NEAR(blended_motor_torque_Nm(knee, 10.0, 0.05), 10.0 / (n * std::pow(eta, std::tanh(1.0))), 1e-12);
  EXPECT_NEAR(blended_motor_torque_Nm(knee, -10.0, -0.05), -blended_motor_torque_Nm(knee, 10.0, 0.05), 1e-12);
  EXPECT_NEAR(blended_motor_torque_Nm(knee, -10.0, 0.05), -10.0 * std::pow(eta, std::tanh(1.0)) / n, 1e-12);  // back-driven
  EXPECT_NEAR(blended_motor_torque_Nm(knee, 10.0, 0.0, 0.0), motor_torque_Nm(knee, 10.0, 0.0), 1e-12);
  EXPECT_EQ(power_flow_exponent(0.0, 1.0, kEfficiencyBlendSpeed_radps), 0.0);
}

// The servo's output current limit (EPOS4 3001h:02): knee and ankle_pf at 19 A for the swing's short
// peaks, ankle_ie at the factory 2 x nominal; below the nominal current it is refused with its place.
TEST(DriveData, OutputCurrentLimitIsReadPerDriveAndDefaultsToTwiceNominal) {
  const auto& drives = legbench::config::default_drive_data();
  EXPECT_DOUBLE_EQ(drives[0].output_current_limit_A, 19.0);
  EXPECT_DOUBLE_EQ(drives[1].output_current_limit_A, 19.0);
  EXPECT_DOUBLE_EQ(drives[2].output_current_limit_A, 0.0);
  EXPECT_DOUBLE_EQ(legbench::plant::output_current_limit_A(drives[0]), 19.0);
  EXPECT_DOUBLE_EQ(legbench::plant::output_current_limit_A(drives[2]), 2.0 * 4.26);

  TempFiles files;
  std::string text = legbench::config::kEmbeddedDriveData;
  const std::string key = "output_current_limit_A: 19 ";
  const std::size_t at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, key.size(), "output_current_limit_A: 3  ");
  const std::string low = files.write("low.yaml", text);
  try {
    (void)legbench::config::load_drive_data(low);
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(low + ":"), std::string::npos) << message;
    EXPECT_NE(message.find("drives.knee.output_current_limit_A: must not be below the motor's nominal current (3 A < 4.26 A)"),
              std::string::npos)
        << message;
  }
}

TEST(DriveData, ErrorsNameFileLineAndKey) {
  TempFiles files;
  const std::string missing = "no/drives.yaml";
  try {
    (void)legbench::config::load_drive_data(missing);
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_STREQ(error.what(), "no/drives.yaml: cannot open: No such file or directory");
  }
  // The built-in file with one typo in a key and one motor unit slip.
  const std::string built_in = legbench::config::kEmbeddedDriveData;
  std::string with_typo = built_in;
  with_typo.replace(with_typo.find("    stall_torque_mNm"), 20, "    stal_torque_mNm ");
  const std::string a = files.write("a.yaml", with_typo);
  try {
    (void)legbench::config::load_drive_data(a);
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(a + ":"), std::string::npos) << message;
    EXPECT_NE(message.find(": motors.dcx35l_gb_kl_24v.stal_torque_mNm: unknown key 'stal_torque_mNm' (did you mean "
                           "'stall_torque_mNm'?)"),
              std::string::npos)
        << message;
  }
  std::string with_slip = built_in;
  with_slip.replace(with_slip.find("torque_constant_mNm_per_A: 29.3"), 31, "torque_constant_mNm_per_A: 2.93");  // in range, 10 x off
  const std::string b = files.write("b.yaml", with_slip);
  try {
    (void)legbench::config::load_drive_data(b);
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("motors.dcx35l_gb_kl_24v.speed_constant_rpm_per_V: disagrees with "
                                             "torque_constant_mNm_per_A"),
              std::string::npos)
        << error.what();
  }
  const std::string c = files.write("c.yaml", "motors: {}\ngearheads: {}\nencoders: {}\nlinkages: {}\ndrives:\n"
                                              "  knee: {motor: m, gearhead: g, linkage: l, encoder: e}\n");
  try {
    (void)legbench::config::load_drive_data(c);
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_EQ(std::string(error.what()), c + ":6:17: drives.knee.motor: no motor named 'm'");
  }
}

// ---- helpers ----

TEST(YamlLocation, ClosestKeySuggestsOnlyPlausibleTypos) {
  using legbench::config::closest_key;
  EXPECT_EQ(closest_key("jionts", {"mode", "joints"}), "joints");
  EXPECT_EQ(closest_key("sample_period", {"sample_period_s", "cycle_s"}), "sample_period_s");
  EXPECT_EQ(closest_key("acceleration", {"mode", "joints"}), std::nullopt);
  EXPECT_EQ(legbench::config::edit_distance("kitten", "sitting"), 3u);
}

}  // namespace
