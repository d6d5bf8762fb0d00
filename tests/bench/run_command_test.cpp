// `legbench run`, as the built binary on the embedded emulator in lockstep: a passing acceptance run
// with its folder (report, recording), determinism (two runs record the same samples), a fault
// rehearsed end to end (safe stop, exit 3, the reason in the report, nothing recorded lost), SIGTERM,
// bad input (exit 2), and the telemetry on DDS as a real Cyclone participant sees it.

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <legbench/bench/telemetry/dds_recorder.h>
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using legbench::test::CliRun;
using legbench::test::run_legbench;
using legbench::test::shell_quote;

using legbench::test::read_file;

// The one run folder under `out`.
fs::path run_folder(const fs::path& out) {
  std::vector<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(out)) folders.push_back(entry.path());
  EXPECT_EQ(folders.size(), 1u);
  return folders.empty() ? fs::path() : folders.front();
}

nlohmann::json report_of(const fs::path& folder) { return nlohmann::json::parse(read_file(folder / "summary.json")); }

// Sets the named columns of a run folder's samples.csv to `value` in every row (as from a bench that
// records none of them); returns how many rows had another value in the first of them, or nullopt when
// a column is missing or a row is malformed.
std::optional<std::size_t> overwrite_samples_columns(const fs::path& folder, const std::vector<std::string>& names,
                                                     const std::string& value) {
  std::istringstream in(read_file(folder / "samples.csv"));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream cells(line); std::getline(cells, header.emplace_back(), ',');) {}
  header.pop_back();
  std::vector<std::size_t> at;
  for (const std::string& name : names) {
    at.push_back(static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin()));
    if (at.back() >= header.size()) return std::nullopt;
  }
  std::string rewritten = line + "\n";
  std::size_t changed = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    for (std::stringstream row(line); std::getline(row, cells.emplace_back(), ',');) {}
    cells.pop_back();
    if (cells.size() != header.size()) return std::nullopt;
    if (cells[at.front()] != value) ++changed;
    for (std::size_t c : at) cells[c] = value;
    for (std::size_t i = 0; i < cells.size(); ++i) rewritten += (i == 0 ? "" : ",") + cells[i];
    rewritten += "\n";
  }
  std::ofstream(folder / "samples.csv") << rewritten;
  return changed;
}

const nlohmann::json* check(const nlohmann::json& report, const std::string& name) {
  for (const auto& c : report["verdict"]["checks"]) {
    if (c["name"] == name) return &c;
  }
  return nullptr;
}

std::vector<std::string> split(const std::string& line);

// samples.csv without the column that depends on the host (compute time; the wake-up latency is 0 in
// lockstep anyway): what a deterministic run must repeat exactly.
std::string deterministic_samples(const fs::path& folder) {
  std::ifstream in(folder / "samples.csv");
  std::string header;
  std::getline(in, header);
  const std::vector<std::string> names = split(header);
  const auto compute = static_cast<std::size_t>(std::find(names.begin(), names.end(), "compute_us") - names.begin());
  EXPECT_LT(compute, names.size());
  std::string out = header + "\n";
  for (std::string line; std::getline(in, line);) {
    const std::vector<std::string> cells = split(line);
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i != compute) out += cells[i] + ",";
    }
    out += "\n";
  }
  return out;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

std::vector<std::string> last_row(const fs::path& folder) {
  std::ifstream in(folder / "samples.csv");
  std::string last;
  for (std::string line; std::getline(in, line);) last = line;
  return split(last);
}

std::vector<std::string> first_row(const fs::path& folder) {
  std::ifstream in(folder / "samples.csv");
  std::string line;
  std::getline(in, line);  // the header
  std::getline(in, line);
  return split(line);
}

// As samples.csv writes a temperature (%.9g).
std::string fmt_temperature(double celsius) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", celsius);
  return text;
}

std::size_t distinct_values(const fs::path& folder, const std::string& name);

std::string column(const fs::path& folder, const std::vector<std::string>& row, const std::string& name) {
  std::ifstream in(folder / "samples.csv");
  std::string header;
  std::getline(in, header);
  const std::vector<std::string> names = split(header);
  const auto it = std::find(names.begin(), names.end(), name);
  EXPECT_NE(it, names.end()) << name;
  const std::size_t index = static_cast<std::size_t>(it - names.begin());
  return index < row.size() ? row[index] : "";
}

std::size_t distinct_values(const fs::path& folder, const std::string& name) {
  std::ifstream in(folder / "samples.csv");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> seen;
  for (; std::getline(in, line);) {
    const std::string value = column(folder, split(line), name);
    if (std::find(seen.begin(), seen.end(), value) == seen.end()) seen.push_back(value);
  }
  return seen.size();
}

class RunCommand : public ::testing::Test {
 protected:
  legbench::test::TestDirectory dir_{"legbench_run_"};
  CliRun legbench(const std::string& args) { return run_legbench(args, dir_.dir()); }
  fs::path out(const std::string& name) const { return dir_.dir() / name; }
};

TEST_F(RunCommand, HelpIsTheManual) {
  const CliRun run = legbench("run --help");
  EXPECT_EQ(run.exit_code, 0);
  for (const char* text : {"Examples:", "--lockstep", "--cycles", "--fault", "--config", "--bus", "--domain", "--quiet",
                           "Exit status", "connect, configure, home, enable, ramp, gait, rest, disable, report"}) {
    EXPECT_NE(run.out.find(text), std::string::npos) << text;
  }
}

TEST_F(RunCommand, AnAcceptanceRunPassesAndLeavesItsFolder) {
  const CliRun run = legbench("run scenarios/acceptance_gait.yaml --lockstep --cycles 1 --no-dds --out " +
                              shell_quote(out("a").string()));
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find(": PASS"), std::string::npos) << run.out;
  const fs::path folder = run_folder(out("a"));
  for (const char* file : {"summary.json", "report.md", "samples.csv", "events.log", "scenario.yaml", "bus.log",
                           "model_check.csv", "joints.png", "torques.png", "ground_force.png", "latency.png"}) {
    EXPECT_TRUE(fs::exists(folder / file)) << file;
  }
  const nlohmann::json report = report_of(folder);
  EXPECT_EQ(report["verdict"]["passed"], true);
  EXPECT_EQ(report["mode"], "lockstep");
  EXPECT_TRUE(report["stop"].is_null());
  std::vector<std::string> phases;
  for (const auto& p : report["phases"]) phases.push_back(p["phase"]);
  EXPECT_EQ(phases, (std::vector<std::string>{"connect", "configure", "home", "enable", "ramp", "load", "gait", "rest", "disable"}));
  const nlohmann::json* knee = check(report, "following_error_knee");
  ASSERT_NE(knee, nullptr);
  EXPECT_GT((*knee)["measured"].get<double>(), 0.0);  // it was measured, not left at zero
  EXPECT_LT((*knee)["measured"].get<double>(), 0.5);
  EXPECT_EQ(report["recording"]["lost"], 0);
  // One row per cycle, every cycle of the run.
  const std::string samples = read_file(folder / "samples.csv");
  EXPECT_EQ(static_cast<std::uint64_t>(std::count(samples.begin(), samples.end(), '\n')),
            report["cycles"].get<std::uint64_t>() + 1);
  // The drives' winding temperatures, read by SDO (3201h:02) from the drives' thermal models: unknown
  // (nan) until the first answer, then the emulator's 25 degC ambient plus what the gait warmed them.
  for (const char* joint : {"knee", "ankle_pf", "ankle_ie"}) {
    const nlohmann::json* temperature = check(report, std::string("drive_temperature_") + joint);
    ASSERT_NE(temperature, nullptr) << joint;
    EXPECT_EQ((*temperature)["passed"], true) << joint;
    EXPECT_EQ((*temperature)["limit"], 100.0) << "the default";
    EXPECT_EQ((*temperature)["unit"], "degC");
    EXPECT_GE((*temperature)["measured"].get<double>(), 24.9) << joint;
    EXPECT_LT((*temperature)["measured"].get<double>(), 40.0) << joint;
    EXPECT_EQ(column(folder, last_row(folder), std::string(joint) + "_temperature_C"),
              fmt_temperature((*temperature)["measured"].get<double>()))
        << "a winding that only warms: its last reading is its highest";
  }
  EXPECT_EQ(column(folder, first_row(folder), "knee_temperature_C"), "nan") << "no reading before the drives answer SDO";
  EXPECT_GE(distinct_values(folder, "knee_temperature_C"), 3u) << "read again and again, not once";
}

// The winding temperature against a limit the run cannot meet (the emulator's ambient is 25 degC): exit 1
// with the check named; judged again from the run folder, the same verdict.
TEST_F(RunCommand, ATightDriveTemperatureLimitFailsTheRunWithTheCheckNamed) {
  const fs::path scenario = out("warm.yaml");
  std::string text = read_file(fs::path(LEGBENCH_SOURCE_DIR) / "scenarios/acceptance_gait.yaml");
  const std::size_t at = text.find("  overruns_max:");
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "  drive_temperature_max_C: {knee: 20, ankle_pf: 100, ankle_ie: 100}\n");
  std::ofstream(scenario) << text;
  const CliRun run = legbench("run " + shell_quote(scenario.string()) + " --lockstep --cycles 1 --no-dds --out " +
                              shell_quote(out("w").string()));
  ASSERT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.out.find("drive_temperature_knee"), std::string::npos) << run.out;
  const fs::path folder = run_folder(out("w"));
  const nlohmann::json report = report_of(folder);
  const nlohmann::json* knee = check(report, "drive_temperature_knee");
  ASSERT_NE(knee, nullptr);
  EXPECT_EQ((*knee)["passed"], false);
  EXPECT_EQ((*knee)["limit"], 20.0);
  EXPECT_GT((*knee)["measured"].get<double>(), 20.0);
  for (const char* other : {"drive_temperature_ankle_pf", "drive_temperature_ankle_ie", "completed", "following_error_knee"}) {
    const nlohmann::json* c = check(report, other);
    ASSERT_NE(c, nullptr) << other;
    EXPECT_EQ((*c)["passed"], true) << other;
  }
  EXPECT_NE(read_file(folder / "report.md").find("drive_temperature_knee"), std::string::npos);
  const CliRun again = legbench("check " + shell_quote(folder.string()));
  EXPECT_EQ(again.exit_code, 1) << again.out << again.err;
  EXPECT_NE(again.out.find("agrees with the daemon"), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("drive_temperature_knee"), std::string::npos) << again.out;
}

// The model check in the verdict: the nominal run above passes it; an emulated leg whose shank is 30 %
// heavier than the daemon's model (--plant) still tracks within its limits, but its drives report
// torques the model does not predict: exit 1, the knee's torque residual named as failed.
TEST_F(RunCommand, AnEmulatedLegUnlikeItsModelFailsTheModelCheckWhileItTracks) {
  const fs::path plant = out("heavier_shank.yaml");
  std::ofstream(plant) << "parameters:\n  masses_kg: [2.262, 1.34, 1.34]   # shank 1.74 kg + 30 %\n";
  const CliRun run = legbench("run scenarios/acceptance_gait.yaml --lockstep --cycles 1 --no-dds --quiet --plant " +
                              shell_quote(plant.string()) + " --out " + shell_quote(out("h").string()));
  ASSERT_EQ(run.exit_code, 1) << run.out << run.err;
  const nlohmann::json report = report_of(run_folder(out("h")));
  const nlohmann::json* residual = check(report, "torque_residual_rms_knee");
  ASSERT_NE(residual, nullptr);
  EXPECT_EQ((*residual)["passed"], false);
  EXPECT_GT((*residual)["measured"].get<double>(), (*residual)["limit"].get<double>());
  for (const char* tracking : {"following_error_knee", "following_error_ankle_pf", "following_error_ankle_ie", "completed"}) {
    const nlohmann::json* c = check(report, tracking);
    ASSERT_NE(c, nullptr) << tracking;
    EXPECT_EQ((*c)["passed"], true) << tracking;
  }
}

// Walking at a natural cadence (published gait, 1.1 s strides, scenarios/natural_gait.yaml)
// needs the drive data's 19 A output current limit at the knee, which the daemon writes to 3001h:02 at
// configure (the emulated drives start at the factory 2 x 4.26 A, which trips on
// following error in mid-swing): the run completes without a safe stop and tracks within its limits.
// Its verdict is not asserted: the knee's duty fails at this cadence (the generator's header has the
// figures).
TEST_F(RunCommand, NaturalCadenceGaitCompletesAndTracks) {
  const CliRun run = legbench("run scenarios/natural_gait.yaml --lockstep --cycles 3 --no-dds --quiet --out " +
                              shell_quote(out("n").string()));
  ASSERT_TRUE(run.exit_code == 0 || run.exit_code == 1) << run.out << run.err;
  const nlohmann::json report = report_of(run_folder(out("n")));
  for (const char* tracking : {"completed", "following_error_knee", "following_error_ankle_pf", "following_error_ankle_ie",
                               "faults", "stance_force_peak"}) {
    const nlohmann::json* c = check(report, tracking);
    ASSERT_NE(c, nullptr) << tracking;
    EXPECT_EQ((*c)["passed"], true) << tracking << ": " << (*c)["measured"];
  }

  // The model check takes the hip's measured motion (the embedded hip robot's encoder, samples.csv's
  // hip_x_m / hip_y_m): judged again without it (the columns blanked, as from a robot that reports none),
  // the knee's swing residual is several times the daemon's, the hip's ringing on the loaded axis read as
  // the leg's torque.
  const fs::path folder = run_folder(out("n"));
  const std::optional<std::size_t> measured_rows = overwrite_samples_columns(folder, {"hip_x_m", "hip_y_m"}, "nan");
  ASSERT_TRUE(measured_rows.has_value());
  EXPECT_GT(*measured_rows, 1000u);
  const CliRun again = legbench("check " + shell_quote(folder.string()));
  // The table row (name, measured, unit, limit, verdict), whether or not the verdicts agree.
  const std::string key = "\n  torque_residual_rms_knee ";
  const std::size_t at = again.out.find(key);
  ASSERT_NE(at, std::string::npos) << again.out << again.err;
  const double without_hip = std::stod(again.out.substr(at + key.size()));
  const double with_hip = (*check(report, "torque_residual_rms_knee"))["measured"].get<double>();
  EXPECT_GT(without_hip, 2.0 * with_hip) << again.out;
}

// `legbench check` on a run folder whose daemon predates model_check_coverage (its summary without it):
// a note, not a disagreement; and a recording of a bench without a force plate (contact_known 0 in every
// row) has no model check to cover: neither judged here nor failed.
TEST_F(RunCommand, CheckToleratesAnOlderDaemonAndABenchWithoutContactForces) {
  const CliRun run = legbench("run scenarios/acceptance_gait.yaml --lockstep --cycles 1 --no-dds --quiet --out " +
                              shell_quote(out("o").string()));
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const fs::path folder = run_folder(out("o"));
  nlohmann::json summary = report_of(folder);
  nlohmann::json& checks = summary["verdict"]["checks"];
  const auto before = checks.size();
  checks.erase(std::remove_if(checks.begin(), checks.end(),
                              [](const nlohmann::json& c) { return c["name"] == "model_check_coverage"; }),
               checks.end());
  ASSERT_EQ(checks.size(), before - 1);
  std::ofstream(folder / "summary.json") << summary.dump(2);
  const CliRun older = legbench("check " + shell_quote(folder.string()));
  EXPECT_EQ(older.exit_code, 0) << older.out << older.err;
  EXPECT_NE(older.out.find("note: model_check_coverage: judged here only"), std::string::npos) << older.out;
  EXPECT_NE(older.out.find("agrees with the daemon"), std::string::npos) << older.out;

  // No force plate: every row's contact unknown.
  ASSERT_TRUE(overwrite_samples_columns(folder, {"contact_known"}, "0").has_value());
  const CliRun no_plate = legbench("check " + shell_quote(folder.string()));
  EXPECT_EQ(no_plate.out.find("\n  model_check_coverage "), std::string::npos) << no_plate.out;
  EXPECT_EQ(no_plate.out.find("\n  torque_residual_rms_knee "), std::string::npos) << no_plate.out;
}

// Limits tighter than the run can meet: exit 1 (the run completed and failed a check), the check named.
TEST_F(RunCommand, TightLimitsFailTheRunWithTheCheckNamed) {
  const fs::path scenario = out("tight.yaml");
  std::string text = read_file(fs::path(LEGBENCH_SOURCE_DIR) / "scenarios/acceptance_gait.yaml");
  const std::size_t at = text.find("following_error_max_deg:");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find('\n', at) - at, "following_error_max_deg: {knee: 0.001, ankle_pf: 0.5, ankle_ie: 0.25}");
  std::ofstream(scenario) << text;
  const CliRun run = legbench("run " + shell_quote(scenario.string()) + " --lockstep --cycles 1 --no-dds --out " +
                              shell_quote(out("t").string()));
  ASSERT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.out.find("following_error_knee"), std::string::npos);
  const nlohmann::json report = report_of(run_folder(out("t")));
  const nlohmann::json* knee = check(report, "following_error_knee");
  ASSERT_NE(knee, nullptr);
  EXPECT_EQ((*knee)["passed"], false);
}

TEST_F(RunCommand, TwoLockstepRunsRecordTheSameSamples) {
  for (const char* name : {"a", "b"}) {
    const CliRun run = legbench("run scenarios/acceptance_gait.yaml --lockstep --cycles 1 --no-dds --quiet --out " +
                                shell_quote(out(name).string()));
    ASSERT_EQ(run.exit_code, 0) << run.err;
  }
  const std::string a = deterministic_samples(run_folder(out("a")));
  const std::string b = deterministic_samples(run_folder(out("b")));
  EXPECT_GT(a.size(), 100000u);
  EXPECT_TRUE(a == b) << "the lockstep runs differ";
}

// A fault, too, is repeated exactly in lockstep: the same cycle, the same reason, the same samples (the
// emulated drives' EMCYs of a period go out with the next SYNC's answer, not racing it).
// The heartbeat-loss fault is found by a timer (the drive's consumer of the master's heartbeat), the
// over-current one by the physics: both paths.
TEST_F(RunCommand, TwoLockstepRunsWithTheSameFaultStopAlike) {
  for (const char* fault_spec : {"knee:over-current@1.0", "ankle_pf:heartbeat-loss@1.0"}) {
    const std::string fault = fault_spec;
    const std::string tag = fault.substr(0, fault.find(':'));
    for (const std::string& name : {tag + "_a", tag + "_b"}) {
      const CliRun run = legbench("run scenarios/acceptance_gait.yaml --lockstep --cycles 1 --no-dds --quiet --fault " +
                                  fault + " --out " + shell_quote(out(name).string()));
      ASSERT_EQ(run.exit_code, 3) << run.err;
    }
    const fs::path a = run_folder(out(tag + "_a"));
    const fs::path b = run_folder(out(tag + "_b"));
    EXPECT_EQ(report_of(a)["stop"], report_of(b)["stop"]) << fault;
    EXPECT_TRUE(deterministic_samples(a) == deterministic_samples(b)) << "the lockstep runs with " << fault << " differ";
  }
}

TEST_F(RunCommand, AFaultEndsInASafeStopWithTheReasonAndKeepsTheRecording) {
  const CliRun run = legbench("run scenarios/acceptance_gait.yaml --lockstep --cycles 1 --no-dds --quiet "
                              "--fault knee:following-error@1.0 --out " + shell_quote(out("f").string()));
  EXPECT_EQ(run.exit_code, 3) << run.err;
  const fs::path folder = run_folder(out("f"));
  const nlohmann::json report = report_of(folder);
  EXPECT_EQ(report["verdict"]["passed"], false);
  ASSERT_FALSE(report["stop"].is_null());
  const std::string reason = report["stop"]["reason"];
  EXPECT_TRUE(reason == "drive_emcy" || reason == "drive_fault") << reason;
  EXPECT_NE(report["stop"]["detail"].get<std::string>().find("knee"), std::string::npos);
  EXPECT_NE(read_file(folder / "events.log").find("8611"), std::string::npos);
  // The drives are off at the end: the last recorded statusword of each reads Switch on disabled or Fault.
  const std::vector<std::string> last = last_row(folder);
  for (const char* joint : {"knee", "ankle_pf", "ankle_ie"}) {
    const unsigned statusword = static_cast<unsigned>(std::stoul(column(folder, last, std::string(joint) + "_statusword")));
    const unsigned state = statusword & 0x4Fu;
    EXPECT_TRUE(state == 0x40u || state == 0x08u) << joint << " statusword " << statusword;
  }
  EXPECT_EQ(report["recording"]["lost"], 0);
}

TEST_F(RunCommand, SigtermStopsTheRunSafelyAndTheReportSaysSo) {
  // A long lockstep run, stopped once it records (the waits bound when the signal comes; nothing is
  // timed): exit 3, operator_stop in the report, and the cycles up to then recorded.
  const CliRun run = legbench::test::run_command(
      "cd " + shell_quote(LEGBENCH_SOURCE_DIR) + " && " + shell_quote(LEGBENCH_CLI) +
          " run scenarios/acceptance_gait.yaml --lockstep --cycles 50 --no-dds --quiet --out " +
          shell_quote(out("s").string()) +
          " & pid=$!; for i in $(seq 200); do ls " + shell_quote(out("s").string()) +
          "/*/samples.csv >/dev/null 2>&1 && break; sleep 0.1; done; sleep 0.5; kill -TERM $pid; wait $pid",
      dir_.dir());
  EXPECT_EQ(run.exit_code, 3) << run.err;
  const fs::path folder = run_folder(out("s"));
  const nlohmann::json report = report_of(folder);
  EXPECT_EQ(report["stop"]["reason"], "operator_stop");
  const std::string samples = read_file(folder / "samples.csv");
  EXPECT_EQ(static_cast<std::uint64_t>(std::count(samples.begin(), samples.end(), '\n')),
            report["cycles"].get<std::uint64_t>() + 1);
}

TEST_F(RunCommand, BadInputIsExit2) {
  const CliRun missing = legbench("run scenarios/no_such.yaml --lockstep --no-dds --out " + shell_quote(out("x").string()));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("scenarios/no_such.yaml: cannot open"), std::string::npos) << missing.err;
  const CliRun fault = legbench("run scenarios/acceptance_gait.yaml --bus socketcan:can0 --fault knee:silent --no-dds");
  EXPECT_EQ(fault.exit_code, 2);
  EXPECT_NE(fault.err.find("--fault"), std::string::npos) << fault.err;
  const CliRun spec = legbench("run scenarios/acceptance_gait.yaml --lockstep --fault knee:explode --no-dds");
  EXPECT_EQ(spec.exit_code, 2);
  EXPECT_NE(spec.err.find("explode"), std::string::npos) << spec.err;
  // A temperature limit below absolute zero (a limit in K with the sign lost...): the file, line and key.
  const fs::path scenario = out("cold.yaml");
  std::string text = read_file(fs::path(LEGBENCH_SOURCE_DIR) / "scenarios/acceptance_gait.yaml");
  const std::size_t at = text.find("  overruns_max:");
  ASSERT_NE(at, std::string::npos);
  const auto line = std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n') + 1;
  text.insert(at, "  drive_temperature_max_C: {knee: 80, ankle_pf: -300, ankle_ie: 80}\n");
  std::ofstream(scenario) << text;
  const CliRun cold = legbench("run " + shell_quote(scenario.string()) + " --lockstep --no-dds --out " +
                               shell_quote(out("c").string()));
  EXPECT_EQ(cold.exit_code, 2) << cold.out << cold.err;
  const std::string where = scenario.string() + ":" + std::to_string(line) + ":";
  EXPECT_NE(cold.err.find(where), std::string::npos) << where << "\n" << cold.err;
  EXPECT_NE(cold.err.find("acceptance.drive_temperature_max_C.ankle_pf: must be > -273.15 degC (got -300)"), std::string::npos)
      << cold.err;
}

TEST_F(RunCommand, TelemetryReachesADdsReaderWithOneRunIdAndNoGaps) {
  const std::uint32_t domain = 100 + static_cast<std::uint32_t>(::getpid() % 100);
  legbench::telemetry::DdsRecorder recorder({.domain_id = domain, .run_id = ""});  // every run: the test checks there is one
  const CliRun run = legbench("run scenarios/acceptance_gait.yaml --lockstep --cycles 1 --quiet --domain " +
                              std::to_string(domain) + " --out " + shell_quote(out("d").string()));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json report = report_of(run_folder(out("d")));
  const std::uint64_t cycles = report["cycles"];
  ASSERT_TRUE(recorder.wait_until([&](const legbench::telemetry::DdsRecorder& r) {
    return r.joint_states().size() >= cycles && !r.acceptance_results().empty();
  }, std::chrono::seconds(20)));
  const auto& states = recorder.joint_states();
  ASSERT_EQ(states.size(), cycles);
  for (std::size_t i = 0; i < states.size(); ++i) {
    ASSERT_EQ(states[i].seq, i);
    ASSERT_EQ(states[i].run_id, report["run_id"].get<std::string>());
  }
  EXPECT_TRUE(recorder.acceptance_results().back().sample.passed);
  ASSERT_FALSE(recorder.drive_statuses().empty());
  // DriveStatus carries the winding temperature the daemon read (3201h:02), as JointState does.
  const auto& last_status = recorder.drive_statuses().back().sample;
  const auto same_cycle = std::find_if(states.begin(), states.end(), [&](const auto& s) {
    return s.sample.run_time_ns == last_status.run_time_ns;
  });
  ASSERT_NE(same_cycle, states.end());
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_GE(last_status.drives[j].temperature_C, 24.9) << j;
    EXPECT_LT(last_status.drives[j].temperature_C, 40.0) << j;
    EXPECT_EQ(same_cycle->sample.joints[j].temperature_C, last_status.drives[j].temperature_C) << j;
  }
  EXPECT_FALSE(recorder.contacts().empty());
  EXPECT_FALSE(recorder.events().empty());
}

}  // namespace
