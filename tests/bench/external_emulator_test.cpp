// `legbench emulate` is the embedded bench on a bus of its own: the daemon run against it (`legbench run
// --bus virtual:SOCK`) walks a scenario as it walks it on its embedded emulator. Real processes on
// virtual time: the emulator (`emulate --serve --lockstep`) a child of the test, the daemon as a user
// runs it; the figures compared are the run's summary.json.
//
// What may differ, and so the tolerances: the external leg stands in the home pose and is ramped to the
// start pose before the gait (docs/run.md, "Home pose"), where the embedded one stands in it already, so the
// gait starts with other integrator states and warmer windings (the motor duty and temperatures, over
// the whole run, differ; they are not compared); and the external bench has no hip encoder or force
// plate on its bus, so its model check takes the scenario's hip path (a ground scenario has no model
// check there at all).

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include <legbench/plant/leg_parameters.h>
#include "tests/support/legbench_child.h"
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace legbench {
namespace {

namespace fs = std::filesystem;
using test::CliRun;
using test::run_legbench;
using test::shell_quote;

constexpr const char* kRunFlags = " --lockstep --cycles 1 --no-dds --quiet";

struct RunResult {
  CliRun cli;
  nlohmann::json summary;                 // null when there is none
  std::map<std::string, double> measured;  // check name -> measured
};

RunResult read_run(const CliRun& cli, const fs::path& out) {
  RunResult result{cli, nullptr, {}};
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(out, ec)) {
    const std::string text = test::read_file(entry.path() / "summary.json");
    if (text.empty()) continue;
    result.summary = nlohmann::json::parse(text);
    // A check not judged measured nothing (measured null): not among the measurements.
    for (const auto& check : result.summary["verdict"]["checks"]) {
      if (!check["measured"].is_null()) result.measured[check["name"]] = check["measured"];
    }
  }
  return result;
}

std::string scenario_path(const std::string& name) { return std::string(LEGBENCH_SOURCE_DIR) + "/scenarios/" + name; }

// The daemon on its embedded emulator.
RunResult run_embedded(const test::TestDirectory& dir, const std::string& scenario, const std::string& extra = "") {
  const fs::path out = dir.dir() / "embedded";
  fs::create_directories(out);
  const CliRun cli = run_legbench("run " + shell_quote(scenario_path(scenario)) + kRunFlags + extra + " --out " +
                                      shell_quote(out.string()),
                                  out);
  return read_run(cli, out);
}

// The daemon against `legbench emulate --serve --lockstep --scenario S` in a process of its own; the
// emulator's exit code on SIGTERM into `emulator_exit`.
RunResult run_external(const test::TestDirectory& dir, const std::string& scenario, int& emulator_exit,
                       const std::string& bench_file = "") {
  const fs::path out = dir.dir() / "external";
  fs::create_directories(out);
  const std::string socket = "/tmp/lb-extemu-" + std::to_string(::getpid()) + ".sock";
  std::vector<std::string> args{"emulate", "--serve", "--lockstep", "--scenario", scenario_path(scenario), "--bus",
                                "virtual:" + socket};
  if (!bench_file.empty()) args.insert(args.end(), {"--config", bench_file});
  test::LegbenchChild emulator(args, dir.dir() / "emulate.err");
  RunResult result;
  if (!emulator.started() || !emulator.wait_for_stderr("emulating knee, ankle_pf, ankle_ie")) {
    ADD_FAILURE() << "legbench emulate did not come up:\n" << emulator.stderr_text();
    return result;
  }
  const CliRun cli = run_legbench("run " + shell_quote(scenario_path(scenario)) + " --bus " +
                                      shell_quote("virtual:" + socket) + kRunFlags +
                                      (bench_file.empty() ? "" : " --config " + shell_quote(bench_file)) + " --out " +
                                      shell_quote(out.string()),
                                  out);
  emulator_exit = emulator.terminate();
  result = read_run(cli, out);
  if (cli.exit_code != 0) std::cout << "[  EMULATOR ]\n" << emulator.stderr_text() << "\n";
  return result;
}

std::optional<double> measured(const RunResult& run, const std::string& check) {
  const auto it = run.measured.find(check);
  if (it == run.measured.end()) return std::nullopt;
  return it->second;
}

// Both runs have the check, and their figures agree within relative + absolute.
void expect_close(const RunResult& embedded, const RunResult& external, const std::string& check, double relative,
                  double absolute) {
  const std::optional<double> e = measured(embedded, check);
  const std::optional<double> x = measured(external, check);
  ASSERT_TRUE(e.has_value()) << check << " missing from the embedded run";
  ASSERT_TRUE(x.has_value()) << check << " missing from the external run";
  std::cout << "[  FIGURE  ] " << check << ": embedded " << *e << ", external " << *x << "\n";
  EXPECT_LE(std::abs(*x - *e), relative * std::abs(*e) + absolute) << check << ": embedded " << *e << ", external " << *x;
}

void expect_walked_to_the_end(const RunResult& run, const char* which) {
  ASSERT_EQ(run.cli.exit_code, 0) << which << ":\n" << run.cli.err;
  ASSERT_TRUE(run.summary.is_object()) << which << ": no summary.json";
  EXPECT_TRUE(run.summary["stop"].is_null()) << which << ": " << run.summary["stop"].dump();
  EXPECT_EQ(measured(run, "completed"), 1.0) << which;
  EXPECT_EQ(measured(run, "faults"), 0.0) << which;
}

// Following-error peaks: a peak is one worst row, and the gaits start from other integrator states and
// winding temperatures (above): 10 % of it, and 0.002 deg (1.4 encoder increments at ankle_ie's joint,
// 2.7 at the knee's) for the smallest. Measured: within 2.2 % (ankle_pf), the others equal.
void expect_following_errors_close(const RunResult& embedded, const RunResult& external) {
  for (const char* joint : plant::kJointNames) {
    expect_close(embedded, external, std::string("following_error_") + joint, 0.10, 0.002);
  }
}

TEST(ExternalEmulator, TheAcceptanceGaitWalksAsOnTheEmbeddedBench) {
  const test::TestDirectory dir("extemu-acceptance");
  const RunResult embedded = run_embedded(dir, "acceptance_gait.yaml");
  int emulator_exit = -1;
  const RunResult external = run_external(dir, "acceptance_gait.yaml", emulator_exit);
  expect_walked_to_the_end(embedded, "embedded");
  expect_walked_to_the_end(external, "external");
  EXPECT_EQ(emulator_exit, 0);
  EXPECT_EQ(external.summary["verdict"]["passed"], true) << external.summary["verdict"].dump(2);
  expect_following_errors_close(embedded, external);
}

TEST(ExternalEmulator, TheNaturalGaitReachesItsEndWithoutASafeStop) {
  const test::TestDirectory dir("extemu-natural");
  int emulator_exit = -1;
  const RunResult external = run_external(dir, "natural_gait.yaml", emulator_exit);
  expect_walked_to_the_end(external, "external");
  EXPECT_EQ(emulator_exit, 0);
}

// The model check, where the external bench has one (a hip-motion scenario without a ground): the
// residuals as on the embedded bench. What may differ: the embedded model check fits the hip robot's
// measured position, the external one (no hip encoder on the bus) takes the scenario's path, which a
// prescribed hip follows exactly but for the fit: 2 % of the residual RMS and 0.002 N m (measured:
// within 0.1 %). A hip that ran on a clock of its own would be a phase of the gait off, and its residual
// that of the whole hip-motion torque.
TEST(ExternalEmulator, TheModelCheckAgreesWithTheEmbeddedBench) {
  const test::TestDirectory dir("extemu-model-check");
  const RunResult embedded = run_embedded(dir, "seed_swing_hip.yaml");
  int emulator_exit = -1;
  const RunResult external = run_external(dir, "seed_swing_hip.yaml", emulator_exit);
  expect_walked_to_the_end(embedded, "embedded");
  expect_walked_to_the_end(external, "external");
  EXPECT_EQ(emulator_exit, 0);
  for (const char* joint : plant::kJointNames) {
    expect_close(embedded, external, std::string("torque_residual_rms_") + joint, 0.02, 0.002);
  }
  expect_close(embedded, external, "model_check_coverage", 0.0, 0.01);
  expect_following_errors_close(embedded, external);
}

// The bench file is the emulator's as it is the daemon's: other node-ids and another hip robot node.
TEST(ExternalEmulator, TakesTheNodesFromTheBenchFileAsTheDaemonDoes) {
  const test::TestDirectory dir("extemu-bench-file");
  const std::string bench = dir.write("bench.yaml", "nodes: {knee: 5, ankle_pf: 6, ankle_ie: 7}\nhip_node: 9\n");
  int emulator_exit = -1;
  const RunResult external = run_external(dir, "seed_swing_hip.yaml", emulator_exit, bench);
  expect_walked_to_the_end(external, "external");
  EXPECT_EQ(emulator_exit, 0);
  EXPECT_NE(test::read_file(dir.dir() / "emulate.err").find("as nodes 5, 6, 7 on"), std::string::npos);
}

}  // namespace
}  // namespace legbench
