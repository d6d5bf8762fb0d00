// `legbench record` and `legbench check`, as the built binaries with real Cyclone participants: a
// recorder in a process of its own records a lockstep run of the real daemon and ends by itself with
// the run's verdict; its samples.csv is the daemon's, row for row, with no seq gap; `legbench check`
// judges the recording and the daemon's run folder again and agrees with the daemon, on a passing run
// and on one whose emulated leg is unlike its model; a verdict tampered with is a disagreement (exit 4);
// missing files are bad input (exit 2), named.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <legbench/bench/run/run_recorder.h>
#include "tests/support/background_process.h"
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace {

namespace fs = std::filesystem;
using legbench::test::only_folder;
using namespace std::chrono_literals;
using legbench::test::CliRun;
using legbench::test::read_file;
using legbench::test::run_legbench;
using legbench::test::shell_quote;

// Bounds on waits for another process, never asserted on: they only keep a failing test from hanging.
constexpr auto kRecorderStartBound = 30s;
constexpr auto kRecorderEndBound = 60s;

std::uint32_t record_domain() { return legbench::test::process_test_domain(); }

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

std::vector<std::string> lines_of(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The one folder under `dir`.

// The daemon's report, whichever of its names it has.
nlohmann::json daemon_report(const fs::path& run_folder) {
  for (const char* name : {"report.json", "summary.json"}) {
    if (fs::exists(run_folder / name)) return nlohmann::json::parse(read_file(run_folder / name));
  }
  ADD_FAILURE() << "no report in " << run_folder;
  return nlohmann::json::object();
}

// `legbench record` in a process of its own, stdout and stderr into files.
class RecorderProcess {
 public:
  RecorderProcess(const std::string& args, const fs::path& capture_dir)
      : process_(shell_quote(LEGBENCH_CLI) + " record " + args, capture_dir, "record", LEGBENCH_SOURCE_DIR) {}

  bool started() const { return process_.started(); }
  // True once its participant is up: it says so on stderr before it waits for data.
  bool wait_until_recording() {
    return process_.wait_for_output("recording domain", std::chrono::duration_cast<std::chrono::milliseconds>(kRecorderStartBound));
  }
  // Its exit code once it ended by itself; nullopt when it did not within the bound (then it is killed).
  std::optional<int> wait_for_exit() {
    return process_.wait_for_exit(std::chrono::duration_cast<std::chrono::milliseconds>(kRecorderEndBound));
  }
  std::string out() const { return process_.out(); }
  std::string err() const { return process_.err(); }

 private:
  legbench::test::BackgroundProcess process_;
};

class RecordCheck : public ::testing::Test {
 protected:
  legbench::test::TestDirectory dir_{"legbench_record_"};
  CliRun legbench(const std::string& args) { return run_legbench(args, dir_.dir()); }
  fs::path out(const std::string& name) const { return dir_.dir() / name; }

  struct RecordedRun {
    CliRun daemon;
    fs::path run_folder;  // the daemon's
    fs::path recording;   // the recorder's folder of that run
  };

  // A recorder on a fresh domain, then the daemon's lockstep run of one gait cycle with `run_args`;
  // the recorder ends by itself with the run's verdict.
  RecordedRun record_a_run(const std::string& run_args) {
    RecordedRun recorded;
    const std::string domain = std::to_string(record_domain());
    RecorderProcess recorder("--domain " + domain + " --out " + shell_quote(out("rec").string()), dir_.dir());
    EXPECT_TRUE(recorder.started());
    EXPECT_TRUE(recorder.wait_until_recording()) << recorder.err();
    recorded.daemon = legbench("run scenarios/acceptance_gait.yaml --lockstep --cycles 1 --quiet --domain " + domain +
                               " --out " + shell_quote(out("runs").string()) + " " + run_args);
    const std::optional<int> recorder_exit = recorder.wait_for_exit();
    EXPECT_TRUE(recorder_exit.has_value()) << "the recorder did not end with the verdict\n" << recorder.err();
    EXPECT_EQ(recorder_exit.value_or(-1), 0) << recorder.err();
    recorded.run_folder = only_folder(out("runs"));
    const std::string run_id = daemon_report(recorded.run_folder).value("run_id", std::string());
    recorded.recording = out("rec") / run_id;
    EXPECT_TRUE(fs::is_directory(recorded.recording)) << recorder.out() << recorder.err();
    EXPECT_NE(recorder.out().find("stopped by the run's AcceptanceResult"), std::string::npos) << recorder.out();
    return recorded;
  }
};

TEST_F(RecordCheck, HelpIsTheManual) {
  const CliRun record = legbench("record --help");
  EXPECT_EQ(record.exit_code, 0);
  for (const char* text : {"Examples:", "--domain", "--out", "--run", "--duration", "--quiet", "Exit status"}) {
    EXPECT_NE(record.out.find(text), std::string::npos) << text;
  }
  const CliRun check = legbench("check --help");
  EXPECT_EQ(check.exit_code, 0);
  for (const char* text : {"Examples:", "--config", "Exit status", "4 the check disagrees"}) {
    EXPECT_NE(check.out.find(text), std::string::npos) << text;
  }
}

TEST_F(RecordCheck, ARecordedRunIsTheDaemonsRowForRowAndCheckAgreesWithTheDaemon) {
  const RecordedRun run = record_a_run("");
  ASSERT_EQ(run.daemon.exit_code, 0) << run.daemon.err;

  // Every file of a recording, and one row per JointState, seq 0..N-1 with no gap.
  for (const char* file : {"samples.csv", "events.log", "run_status.csv", "acceptance.json", "scenario.yaml", "recording.json"}) {
    EXPECT_TRUE(fs::exists(run.recording / file)) << file;
  }
  const nlohmann::json recording = nlohmann::json::parse(read_file(run.recording / "recording.json"));
  const std::vector<std::string> daemon_rows = lines_of(run.run_folder / "samples.csv");
  const std::vector<std::string> recorded_rows = lines_of(run.recording / "samples.csv");
  ASSERT_GT(daemon_rows.size(), 1000u);
  const std::uint64_t rows = daemon_rows.size() - 1;
  EXPECT_EQ(recording["first_seq"], 0);
  EXPECT_EQ(recording["last_seq"], rows - 1);
  EXPECT_EQ(recording["joint_states_received"], rows);
  EXPECT_EQ(recording["seq_gaps"], 0);
  EXPECT_EQ(recording["unpublished_cycles"], 0);
  EXPECT_EQ(recording["telemetry_lost"], 0);
  EXPECT_EQ(recording["complete"], true);
  ASSERT_EQ(recorded_rows.size(), daemon_rows.size());

  // The daemon's format exactly: the header, and every value but those not on DDS (the loop's own
  // timing reads 0.000; recording.json names them) and the scenario time (on DDS in whole nanoseconds,
  // so its 6th decimal may round the other way).
  EXPECT_EQ(recorded_rows.front(), legbench::bench::samples_csv_header());
  const std::vector<std::string> header = split(daemon_rows.front());
  const std::vector<std::string> not_on_dds = recording["columns_not_on_dds"].get<std::vector<std::string>>();
  EXPECT_NE(std::find(not_on_dds.begin(), not_on_dds.end(), "wakeup_latency_us"), not_on_dds.end());
  EXPECT_NE(std::find(not_on_dds.begin(), not_on_dds.end(), "compute_us"), not_on_dds.end());
  EXPECT_EQ(std::find(not_on_dds.begin(), not_on_dds.end(), "knee_current_A"), not_on_dds.end());
  EXPECT_EQ(std::find(not_on_dds.begin(), not_on_dds.end(), "measurement_age_cycles"), not_on_dds.end());
  const auto compared = [&](const std::string& name) {
    return name != "scenario_time_s" && std::find(not_on_dds.begin(), not_on_dds.end(), name) == not_on_dds.end();
  };
  std::size_t differing_rows = 0;
  for (std::size_t r = 1; r < daemon_rows.size(); ++r) {
    const std::vector<std::string> theirs = split(daemon_rows[r]);
    const std::vector<std::string> mine = split(recorded_rows[r]);
    ASSERT_EQ(mine.size(), header.size()) << "row " << r;
    ASSERT_EQ(theirs.size(), header.size()) << "row " << r;
    bool same = true;
    for (std::size_t c = 0; c < header.size(); ++c) {
      if (header[c] == "scenario_time_s") same = same && std::abs(std::stod(mine[c]) - std::stod(theirs[c])) <= 1.5e-6;
      if (header[c] == "wakeup_latency_us" || header[c] == "compute_us") same = same && mine[c] == "0.000";
      if (compared(header[c])) same = same && mine[c] == theirs[c];
    }
    if (!same && differing_rows++ < 3) {
      ADD_FAILURE() << "row " << r << "\n  daemon:   " << daemon_rows[r] << "\n  recorded: " << recorded_rows[r];
    }
  }
  EXPECT_EQ(differing_rows, 0u);
  EXPECT_EQ(read_file(run.recording / "events.log"), read_file(run.run_folder / "events.log"));
  EXPECT_EQ(read_file(run.recording / "scenario.yaml"), read_file(fs::path(LEGBENCH_SOURCE_DIR) / "scenarios/acceptance_gait.yaml"));

  // The recording and the run folder, judged again: a pass, as the daemon said.
  for (const fs::path& folder : {run.recording, run.run_folder}) {
    const CliRun check = legbench("check " + shell_quote(folder.string()));
    EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
    EXPECT_NE(check.out.find("agrees with the daemon"), std::string::npos) << check.out;
    EXPECT_NE(check.out.find("following_error_knee"), std::string::npos) << check.out;
    EXPECT_NE(check.out.find("torque_residual_rms_knee"), std::string::npos) << check.out;
  }

  // A daemon's verdict that says otherwise is a disagreement, named.
  nlohmann::json acceptance = nlohmann::json::parse(read_file(run.recording / "acceptance.json"));
  for (nlohmann::json& c : acceptance["checks"]) {
    if (c["name"] == "following_error_knee") c["measured"] = c["measured"].get<double>() * 1.5;
  }
  std::ofstream(run.recording / "acceptance.json", std::ios::trunc) << acceptance.dump(2);
  const CliRun tampered = legbench("check " + shell_quote(run.recording.string()));
  EXPECT_EQ(tampered.exit_code, 4) << tampered.out << tampered.err;
  EXPECT_NE(tampered.out.find("DISAGREES with the daemon"), std::string::npos) << tampered.out;
  EXPECT_NE(tampered.out.find("following_error_knee: measured"), std::string::npos) << tampered.out;
}

// The leg of RunCommand.AnEmulatedLegUnlikeItsModelFailsTheModelCheckWhileItTracks: a shank 30 % heavier
// than the model. The run fails its model check; judged again from the recording it fails the same way.
TEST_F(RecordCheck, ARunThatFailsItsModelCheckFailsItAgainFromTheRecording) {
  const fs::path plant = out("heavier_shank.yaml");
  std::ofstream(plant) << "parameters:\n  masses_kg: [2.262, 1.34, 1.34]   # shank 1.74 kg + 30 %\n";
  const RecordedRun run = record_a_run("--plant " + shell_quote(plant.string()));
  ASSERT_EQ(run.daemon.exit_code, 1) << run.daemon.err;
  const nlohmann::json recording = nlohmann::json::parse(read_file(run.recording / "recording.json"));
  EXPECT_EQ(recording["seq_gaps"], 0);
  for (const fs::path& folder : {run.recording, run.run_folder}) {
    const CliRun check = legbench("check " + shell_quote(folder.string()));
    EXPECT_EQ(check.exit_code, 1) << check.out << check.err;
    EXPECT_NE(check.out.find("agrees with the daemon"), std::string::npos) << check.out;
    EXPECT_NE(check.out.find(": FAIL"), std::string::npos) << check.out;
  }
}

// A safe stop (a rehearsed following-error fault of the knee drive): the daemon exits 3 and fails the run;
// judged again, the recording fails it the same way, faults and following error counted as the loop counts.
TEST_F(RecordCheck, ASafelyStoppedRunIsJudgedAgainAsTheDaemonJudgedIt) {
  const RecordedRun run = record_a_run("--fault knee:following-error@1.0");
  ASSERT_EQ(run.daemon.exit_code, 3) << run.daemon.err;
  const CliRun check = legbench("check " + shell_quote(run.recording.string()));
  EXPECT_EQ(check.exit_code, 1) << check.out << check.err;
  EXPECT_NE(check.out.find("agrees with the daemon"), std::string::npos) << check.out;
  EXPECT_NE(check.out.find("SAFE STOP"), std::string::npos) << check.out;
}

TEST_F(RecordCheck, ARecordingWithNoRunEndsWithItsDurationAndExitZero) {
  const CliRun record = legbench("record --domain " + std::to_string(record_domain()) + " --duration 0.3 --out " +
                                 shell_quote(out("idle").string()));
  EXPECT_EQ(record.exit_code, 0) << record.err;
  EXPECT_NE(record.out.find("no run seen"), std::string::npos) << record.out;
  EXPECT_NE(record.out.find("--duration"), std::string::npos) << record.out;
}

TEST_F(RecordCheck, MissingFilesAreBadInputAndNamed) {
  const CliRun none = legbench("check " + shell_quote(out("nowhere").string()));
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("nowhere: not a folder"), std::string::npos) << none.err;

  const fs::path folder = out("partial");
  fs::create_directories(folder);
  const CliRun empty = legbench("check " + shell_quote(folder.string()));
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_NE(empty.err.find("partial/samples.csv: missing"), std::string::npos) << empty.err;

  std::ofstream(folder / "samples.csv") << legbench::bench::samples_csv_header() << "\n";
  std::ofstream(folder / "events.log") << "";
  fs::copy_file(fs::path(LEGBENCH_SOURCE_DIR) / "scenarios/acceptance_gait.yaml", folder / "scenario.yaml");
  std::ofstream(folder / "recording.json") << "{}";
  const CliRun no_verdict = legbench("check " + shell_quote(folder.string()));
  EXPECT_EQ(no_verdict.exit_code, 2);
  EXPECT_NE(no_verdict.err.find("partial/acceptance.json: missing"), std::string::npos) << no_verdict.err;
}

}  // namespace
