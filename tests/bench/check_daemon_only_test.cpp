// `legbench check` on a run folder whose daemon knew something of its recording that no file of it
// shows, and agrees with the daemon on it: what the run folder could not write (recording_complete),
// and that the daemon could not read its samples.csv back to judge it (recording_judged). Both are taken
// from the daemon's verdict and said in a note; before, either made the check report a disagreement
// (exit 4) on a run whose verdict it shares.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace legbench {
namespace {

namespace fs = std::filesystem;
using test::CliRun;
using test::run_legbench;
using test::shell_quote;

constexpr const char* kRun = "run scenarios/acceptance_gait.yaml --lockstep --cycles 1 --no-dds --quiet";


// A run whose files may not grow beyond `limit_blocks` x 512 bytes (dash's `ulimit -f`), SIGXFSZ ignored,
// so that its writes fail with EFBIG as on a full disk.
CliRun run_with_file_size_limit(const std::string& args, int limit_blocks, const fs::path& capture_dir) {
  const std::string command = "cd " + shell_quote(LEGBENCH_SOURCE_DIR) + " && (ulimit -f " + std::to_string(limit_blocks) +
                              " && trap '' XFSZ && " + shell_quote(LEGBENCH_CLI) + " " + args +
                              "; echo \"legbench-exit=$?\") 2>&1 | cat";
  CliRun run = test::run_command(command, capture_dir);
  const std::size_t at = run.out.rfind("legbench-exit=");
  run.exit_code = at == std::string::npos ? -1 : std::stoi(run.out.substr(at + 14));
  return run;
}

bool has_check(const nlohmann::json& summary, const std::string& name) {
  for (const auto& c : summary["verdict"]["checks"]) {
    if (c["name"] == name) return true;
  }
  return false;
}

TEST(CheckDaemonOnly, ARunThatLostPartOfItsRecordingFailsAndTheCheckAgrees) {
  const test::TestDirectory dir("check-lost");
  const fs::path out = dir.dir() / "out";
  // 800 blocks = 400 KB: samples.csv and bus.log outgrow it within the gait; the reports stay under it.
  const CliRun run = run_with_file_size_limit(std::string(kRun) + " --out " + shell_quote(out.string()), 800, dir.dir());
  ASSERT_EQ(run.exit_code, 3) << run.out;
  const fs::path folder = test::only_folder(out);
  const nlohmann::json summary = nlohmann::json::parse(test::read_file(folder / "summary.json"));
  ASSERT_TRUE(has_check(summary, "recording_complete")) << summary["verdict"].dump(2);

  const CliRun check = run_legbench("check " + shell_quote(folder.string()), dir.dir());
  EXPECT_EQ(check.exit_code, 1) << check.out << check.err;
  EXPECT_NE(check.out.find("agrees with the daemon"), std::string::npos) << check.out;
  EXPECT_NE(check.out.find("note: recording_complete: the daemon's"), std::string::npos) << check.out;
  EXPECT_NE(check.out.find("recording_complete"), check.out.rfind("note: recording_complete")) << "in the checks table";
}

// What the daemon writes when it cannot read its samples.csv back (bench/run/acceptance.cpp): the checks
// from the recording left out (drive temperatures, stance force, late TPDOs, the model check), the motor duty ones
// not judged (measured null), recording_judged failed. Made here from a whole run's summary.json, since no real
// condition makes a readable samples.csv unreadable to the daemon alone.
void as_a_daemon_that_could_not_judge_its_recording(const fs::path& summary_path) {
  nlohmann::json summary = nlohmann::json::parse(test::read_file(summary_path));
  nlohmann::json kept = nlohmann::json::array();
  for (nlohmann::json c : summary["verdict"]["checks"]) {
    const std::string name = c["name"];
    if (name.starts_with("drive_temperature_") || name == "stance_force_peak" || name == "model_check_coverage" || name == "late_tpdos" ||
        name.starts_with("torque_residual_")) {
      continue;
    }
    if (name.starts_with("motor_duty_")) {
      c["measured"] = nullptr;
      c["state"] = "not_judged";
      c["passed"] = false;
    }
    kept.push_back(c);
  }
  kept.push_back({{"name", "recording_judged"}, {"measured", 0.0}, {"limit", 1.0}, {"unit", "fraction"},
                  {"state", "failed"}, {"passed", false}});
  summary["verdict"]["checks"] = kept;
  summary["verdict"]["passed"] = false;
  std::ofstream(summary_path) << summary.dump(2);
}

TEST(CheckDaemonOnly, ARecordingTheDaemonCouldNotJudgeFailsAsItDidAndIsJudgedAsItIsNow) {
  const test::TestDirectory dir("check-unjudged");
  const fs::path out = dir.dir() / "out";
  const CliRun run = run_legbench(std::string(kRun) + " --out " + shell_quote(out.string()), dir.dir());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const fs::path folder = test::only_folder(out);
  as_a_daemon_that_could_not_judge_its_recording(folder / "summary.json");

  const CliRun check = run_legbench("check " + shell_quote(folder.string()), dir.dir());
  EXPECT_EQ(check.exit_code, 1) << check.out << check.err;
  EXPECT_NE(check.out.find("agrees with the daemon"), std::string::npos) << check.out;
  EXPECT_NE(check.out.find("note: recording_judged: the daemon could not read its recording back"), std::string::npos)
      << check.out;
  // The judgement the daemon could not make, apart: the run as it was walked passes.
  EXPECT_NE(check.out.find("The recording as it is now (the daemon could not judge it; not compared): PASS"),
            std::string::npos)
      << check.out;
}

}  // namespace
}  // namespace legbench
