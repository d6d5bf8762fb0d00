// A plant that diverges mid-gait, end to end: the emulated drives trip with a position sensor error
// (EMCY 7320h) and the daemon stops the leg safely and says why — on the embedded bench and on
// `legbench emulate` alike. The divergence is the emulator's plant-divergence fault (a non-finite joint
// torque into the plant from then on: drivers/emulator/fault_spec.h); the drives' side of it is
// tests/drivers/emulator/plant_divergence_test.cpp. Real processes on virtual time.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <legbench/drivers/cia402/state_machine.h>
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

const std::string kScenario = std::string(LEGBENCH_SOURCE_DIR) + "/scenarios/acceptance_gait.yaml";
constexpr const char* kRunFlags = " --lockstep --cycles 1 --no-dds --quiet";
constexpr const char* kFault = "knee:plant-divergence@1.0";  // emulator time: 1 s into the run, in the gait


std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
  return out;
}

// The run stopped safely on the divergence: exit 3, the stop named in summary.json and report.md, every
// drive's 7320h in events.log, and every drive in Fault at the end of samples.csv (so disabled).
void expect_a_safe_stop_on_the_divergence(const CliRun& run, const fs::path& out) {
  ASSERT_EQ(run.exit_code, 3) << run.err;
  const fs::path folder = test::only_folder(out);
  const nlohmann::json summary = nlohmann::json::parse(test::read_file(folder / "summary.json"));
  ASSERT_TRUE(summary["stop"].is_object()) << summary.dump(2);
  EXPECT_EQ(summary["stop"]["reason"], "drive_fault");
  const std::string detail = summary["stop"]["detail"];
  EXPECT_NE(detail.find("EMCY 7320h position sensor error"), std::string::npos) << detail;
  EXPECT_EQ(summary["verdict"]["passed"], false);
  EXPECT_NE(test::read_file(folder / "report.md").find("7320h"), std::string::npos);

  const std::string events = test::read_file(folder / "events.log");
  for (const char* joint : plant::kJointNames) {
    EXPECT_NE(events.find(std::string("drive.") + joint + ": emcy: EMCY 0x7320 position sensor error"), std::string::npos)
        << joint << "\n" << events;
  }

  std::stringstream samples(test::read_file(folder / "samples.csv"));
  std::string header_line, line, last;
  std::getline(samples, header_line);
  while (std::getline(samples, line)) {
    if (!line.empty()) last = line;
  }
  const std::vector<std::string> header = cells(header_line), row = cells(last);
  ASSERT_EQ(header.size(), row.size()) << last;
  for (const char* joint : plant::kJointNames) {
    const auto column = std::find(header.begin(), header.end(), std::string(joint) + "_statusword");
    ASSERT_NE(column, header.end()) << joint;
    const auto statusword = static_cast<cia402::Statusword>(std::stoul(row[static_cast<std::size_t>(column - header.begin())]));
    EXPECT_EQ(cia402::decode_state(statusword), cia402::State::fault) << joint << " at the end of the run";
  }
}

TEST(PlantDivergenceRun, TheEmbeddedBenchStopsSafelyOnAPositionSensorError) {
  const test::TestDirectory dir("divergence-embedded");
  const fs::path out = dir.dir() / "out";
  const CliRun run = run_legbench("run " + shell_quote(kScenario) + kRunFlags + " --fault " + kFault + " --out " +
                                      shell_quote(out.string()),
                                  dir.dir());
  expect_a_safe_stop_on_the_divergence(run, out);
  EXPECT_NE(run.err.find("emulator: the plant diverged, every drive trips with 7320h: the plant's"), std::string::npos)
      << run.err;
}

TEST(PlantDivergenceRun, LegbenchEmulateStopsTheDaemonSafelyOnAPositionSensorError) {
  const test::TestDirectory dir("divergence-external");
  const fs::path out = dir.dir() / "out";
  const std::string socket = "/tmp/lb-divergence-" + std::to_string(::getpid()) + ".sock";
  test::LegbenchChild emulator({"emulate", "--serve", "--lockstep", "--scenario", kScenario, "--bus", "virtual:" + socket,
                                "--fault", kFault},
                               dir.dir() / "emulate.err");
  ASSERT_TRUE(emulator.started());
  ASSERT_TRUE(emulator.wait_for_stderr("emulating knee, ankle_pf, ankle_ie")) << emulator.stderr_text();
  const CliRun run = run_legbench("run " + shell_quote(kScenario) + " --bus " + shell_quote("virtual:" + socket) +
                                      kRunFlags + " --out " + shell_quote(out.string()),
                                  dir.dir());
  EXPECT_EQ(emulator.terminate(), 0);
  expect_a_safe_stop_on_the_divergence(run, out);
  const std::string log = emulator.stderr_text();
  for (const char* joint : plant::kJointNames) {
    EXPECT_NE(log.find(std::string(joint) + " (node"), std::string::npos);
  }
  EXPECT_NE(log.find("FAULT, EMCY 0x7320"), std::string::npos) << log;
  EXPECT_NE(log.find("the plant diverged, every drive trips with 7320h: the plant's"), std::string::npos) << log;
}

}  // namespace
}  // namespace legbench
