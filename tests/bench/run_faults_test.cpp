// `legbench run`, as the built binary on the embedded emulator in lockstep, against two items of the
// product's acceptance:
//   RunFault     every fault the emulator can inject (one ctest entry per kind) ends the run in a safe
//                stop: exit 3, a stop reason in the report that names the cause, the safe stop of
//                safe_stop.h within 2 cycles of the supervisor's finding (samples.csv: every drive out of
//                Operation enabled the cycle after, its power stage off the cycle after that, disabled
//                at the end), samples.csv complete up to the stop, and, when the run folder has a
//                bus.log, no RPDO1 with "enable operation" from the finding's cycle on.
//   RunBadInput  a scenario or bench file with a bad value, a bus load over budget and a bus that is not
//                there: exit 2, a message naming the file, line and field (or the bus), and no
//                half-written run folder.
// SIGTERM mid-run is run_command_test.cpp's (SigtermStopsTheRunSafelyAndTheReportSaysSo).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/drivers/canopen/pdo.h>
#include <legbench/drivers/cia402/controlword.h>
#include <legbench/drivers/cia402/modes.h>
#include <legbench/drivers/cia402/objects.h>
#include <legbench/drivers/cia402/state_machine.h>
#include <legbench/drivers/master/cyclic_pdos.h>
#include <legbench/plant/leg_parameters.h>
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace {

namespace fs = std::filesystem;
using legbench::cia402::State;
using legbench::test::CliRun;
using legbench::test::read_file;
using legbench::test::run_legbench;
using legbench::test::shell_quote;

constexpr const char* kScenario = "scenarios/acceptance_gait.yaml";
// Lockstep: virtual time, so every run below repeats exactly and nothing depends on the host's speed.
constexpr const char* kRunOptions = " --lockstep --no-dds --quiet --cycles 1";
// The default node-ids (bench_config.h), knee, ankle_pf, ankle_ie.
constexpr unsigned kNodes[legbench::plant::kJointCount] = {1, 2, 3};

// ---- the run folder ------------------------------------------------------------------------------

std::vector<fs::path> run_folders(const fs::path& out) {
  std::vector<fs::path> folders;
  std::error_code ec;
  if (!fs::is_directory(out, ec)) return folders;
  for (const auto& entry : fs::directory_iterator(out)) {
    if (entry.is_directory()) folders.push_back(entry.path());
  }
  std::sort(folders.begin(), folders.end());
  return folders;
}

// summary.json is replacing report.json (bench_lockstep.cpp takes the newer name first): either counts.
fs::path report_path(const fs::path& folder) {
  return fs::exists(folder / "summary.json") ? folder / "summary.json" : folder / "report.json";
}

std::optional<nlohmann::json> read_report(const fs::path& folder) {
  const std::string text = read_file(report_path(folder));
  if (text.empty()) return std::nullopt;
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

std::string listing(const fs::path& folder) {
  std::string names;
  for (const auto& entry : fs::directory_iterator(folder)) {
    names += ' ';
    names += entry.path().filename().string();
  }
  return names.empty() ? " (empty)" : names;
}

// A run folder is whole when the report, written last, parses and the recording it refers to is there;
// one that holds less was abandoned half-way (what the acceptance forbids for refused input). The
// human-readable summary is left out: its name is changing (summary.txt, report.md) while others work.
void expect_no_half_written_folder(const fs::path& out) {
  for (const fs::path& folder : run_folders(out)) {
    const bool whole = read_report(folder).has_value() && fs::exists(folder / "samples.csv") &&
                       fs::exists(folder / "events.log") && fs::exists(folder / "scenario.yaml");
    EXPECT_TRUE(whole) << "half-written run folder " << folder << ", holding:" << listing(folder);
  }
}

// ---- samples.csv -------------------------------------------------------------------------------

std::vector<std::string> split(const std::string& line, char separator) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, separator);) cells.push_back(cell);
  return cells;
}

struct Samples {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  // Columns by name: others are adding columns to the recording, their order is not part of it.
  std::size_t column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) {
      ADD_FAILURE() << "samples.csv has no column " << name;
      return 0;
    }
    return static_cast<std::size_t>(it - header.begin());
  }
  const std::string& cell(std::size_t row, std::size_t column) const {
    static const std::string none;
    return column < rows[row].size() ? rows[row][column] : none;
  }
};

Samples read_samples(const fs::path& path) {
  Samples samples;
  std::ifstream in(path);
  std::string line;
  if (std::getline(in, line)) samples.header = split(line, ',');
  while (std::getline(in, line)) samples.rows.push_back(split(line, ','));
  return samples;
}

std::optional<State> state_of(const std::string& statusword) {
  if (statusword.empty()) return std::nullopt;
  return legbench::cia402::decode_state(static_cast<legbench::cia402::Statusword>(std::stoul(statusword)));
}

std::string state_text(const std::optional<State>& state) {
  return state ? std::string(legbench::cia402::to_string(*state)) : std::string("(no state)");
}

// ---- events.log ----------------------------------------------------------------------------------

// The supervisor's finding as events.log has it: "RUN_TIME_S fault supervisor: TEXT", the time being
// the cycle's (cycle x period), written in the cycle of the finding itself (bench_loop.cpp).
struct LoggedFinding {
  double run_time_s = 0.0;
  std::string text;
};

std::optional<LoggedFinding> supervisor_finding(const std::string& events) {
  std::stringstream in(events);
  for (std::string line; std::getline(in, line);) {
    const std::string marker = " fault supervisor: ";
    const std::size_t at = line.find(marker);
    if (at == std::string::npos) continue;
    return LoggedFinding{std::stod(line.substr(0, line.find(' '))), line.substr(at + marker.size())};
  }
  return std::nullopt;
}

// ---- bus.log (candump -L: "(SECONDS) IFACE ID#HEXDATA") -------------------------------------------

struct LoggedFrame {
  std::uint32_t id = 0;
  std::vector<std::uint8_t> data;
};

std::vector<LoggedFrame> read_candump(const fs::path& path) {
  std::vector<LoggedFrame> frames;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    const std::vector<std::string> words = split(line, ' ');
    if (words.size() < 3) continue;
    const std::string& frame = words[2];
    const std::size_t hash = frame.find('#');
    // Standard 11-bit data frames only: extended and error frames have 8 digits, remote frames 'R',
    // CAN FD "##"; none of them is a PDO of the drives.
    if (hash != 3 || (frame.size() > 4 && (frame[4] == 'R' || frame[4] == '#'))) continue;
    LoggedFrame f;
    f.id = static_cast<std::uint32_t>(std::stoul(frame.substr(0, hash), nullptr, 16));
    for (std::size_t i = hash + 1; i + 1 < frame.size(); i += 2) {
      f.data.push_back(static_cast<std::uint8_t>(std::stoul(frame.substr(i, 2), nullptr, 16)));
    }
    frames.push_back(f);
  }
  return frames;
}

// Where 6040h sits in RPDO1 as the daemon maps it (csp: cyclic_pdos.h), in bytes from the start.
std::size_t controlword_offset() {
  const auto mapping = legbench::master::cyclic_pdos_for(legbench::cia402::Mode::cyclic_sync_position).rpdo1;
  std::size_t bits = 0;
  for (const auto& entry : mapping.entries()) {
    if (entry.object == legbench::cia402::object::kControlword.address) return bits / 8;
    bits += legbench::canopen::bit_length(entry.type);
  }
  ADD_FAILURE() << "RPDO1 does not map the controlword";
  return 0;
}

// ---- the faults ----------------------------------------------------------------------------------

struct FaultCase {
  const char* name;  // the ctest entry
  const char* spec;  // --fault
  int joint;         // the faulted joint
  const char* reason;  // the stop reason that names this cause (supervisor.h)
  const char* emcy;  // the EMCY code events.log must show, or ""
  // Off the bus at the stop (silent, bus-off): the master hears nothing from it, so its recorded
  // statusword is the last it sent, from before the fault; and whether it is back by the end.
  bool off_bus_at_stop = false;
  bool back_by_end = true;
};

std::ostream& operator<<(std::ostream& out, const FaultCase& c) { return out << c.spec; }

// 1.0 s after the first SYNC is inside the gait phase of the acceptance gait (the run checks it).
// The joints vary so that the report is seen to name the right one; one is named by node-id.
// A drive-detected fault reaches the supervisor as the drive's Fault state with its EMCY in the same
// answer (in lockstep the emulator sends a period's EMCYs with the next SYNC's TPDOs), so the reason
// is drive_fault and the detail names the EMCY. A node off the bus is found as missing TPDOs; those
// two cases take some 10 s of wall time each, the lockstep exchange's wait for the first answer that
// does not come (lockstep_guard in run_command.cpp).
const FaultCase kFaults[] = {
    {"following_error", "knee:following-error@1.0", 0, "drive_fault", "8611"},
    {"heartbeat_loss", "ankle_pf:heartbeat-loss@1.0", 1, "drive_fault", "8130"},
    {"rpdo_timeout", "ankle_ie:rpdo-timeout@1.0", 2, "drive_fault", "8250"},
    {"over_current", "knee:over-current@1.0", 0, "drive_fault", "2310"},
    {"over_temperature", "ankle_pf:over-temperature@1.0", 1, "drive_fault", "4210"},
    {"silent", "3:silent@1.0", 2, "tpdo_missing", "", true, false},
    {"bus_off", "knee:bus-off@1.0", 0, "tpdo_missing", "81FD", true, true},
};

class RunFault : public ::testing::TestWithParam<FaultCase> {
 protected:
  legbench::test::TestDirectory dir_{"legbench_faults_"};
};

TEST_P(RunFault, EndsInASafeStopWithinTwoCyclesAndKeepsTheRecording) {
  const FaultCase& c = GetParam();
  const std::string joint = legbench::plant::kJointNames[c.joint];
  const fs::path out = dir_.dir() / "out";
  const CliRun run = run_legbench(std::string("run ") + kScenario + kRunOptions + " --fault " + c.spec +
                                      " --out " + shell_quote(out.string()),
                                  dir_.dir());
  ASSERT_EQ(run.exit_code, 3) << run.err;
  const std::vector<fs::path> folders = run_folders(out);
  ASSERT_EQ(folders.size(), 1u);
  const fs::path& folder = folders.front();
  const std::optional<nlohmann::json> report = read_report(folder);
  ASSERT_TRUE(report.has_value()) << "no readable report in " << folder << ":" << listing(folder);

  // The reason names the cause.
  ASSERT_TRUE((*report)["stop"].is_object()) << report->dump(2);
  const std::string reason = (*report)["stop"]["reason"];
  const std::string detail = (*report)["stop"]["detail"];
  std::cout << "[   STOP   ] " << c.spec << ": " << reason << ": " << detail << "\n";
  EXPECT_EQ(reason, c.reason) << detail;
  if (reason == "drive_fault") {
    EXPECT_NE(detail.find(std::string("EMCY ") + c.emcy + "h"), std::string::npos) << detail;
  }
  EXPECT_NE(detail.find(joint), std::string::npos) << detail;
  EXPECT_EQ((*report)["verdict"]["passed"], false);
  const std::string events = read_file(folder / "events.log");
  if (*c.emcy != '\0') {
    EXPECT_NE(events.find(c.emcy), std::string::npos) << "no EMCY " << c.emcy << " in\n" << events;
  }

  // The finding's cycle: events.log has no cycle number, its time is the cycle's (cycle x period).
  const double period_s = (*report)["period_s"];
  ASSERT_GT(period_s, 0.0);
  const std::optional<LoggedFinding> finding = supervisor_finding(events);
  ASSERT_TRUE(finding.has_value()) << "no supervisor finding in events.log:\n" << events;
  EXPECT_EQ(finding->text, detail);
  const auto finding_cycle = static_cast<std::size_t>(std::llround(finding->run_time_s / period_s));

  // samples.csv: one row per cycle from 0, no gap, up to the last cycle of the run.
  const Samples samples = read_samples(folder / "samples.csv");
  ASSERT_FALSE(samples.rows.empty());
  const std::size_t cycle_column = samples.column("cycle");
  for (std::size_t i = 0; i < samples.rows.size(); ++i) {
    ASSERT_EQ(samples.cell(i, cycle_column), std::to_string(i)) << "row " << i << " of samples.csv";
  }
  EXPECT_EQ(samples.rows.size(), (*report)["recording"]["rows"].get<std::size_t>());
  EXPECT_EQ(samples.rows.size(), (*report)["cycles"].get<std::size_t>());
  EXPECT_EQ((*report)["recording"]["lost"], 0);
  // The safe stop needs the finding's cycle and two more (safe_stop.h: complete() 2 cycles after).
  ASSERT_LT(finding_cycle + 2, samples.rows.size()) << "finding at cycle " << finding_cycle;
  EXPECT_EQ(samples.cell(finding_cycle, samples.column("phase")), "gait") << "the fault did not come while walking";

  std::vector<std::size_t> statusword(legbench::plant::kJointCount);
  for (int j = 0; j < legbench::plant::kJointCount; ++j) {
    statusword[static_cast<std::size_t>(j)] = samples.column(std::string(legbench::plant::kJointNames[j]) + "_statusword");
  }
  // Not vacuous: the other drives were in Operation enabled when the supervisor found the fault.
  for (int j = 0; j < legbench::plant::kJointCount; ++j) {
    if (j == c.joint) continue;
    EXPECT_EQ(state_of(samples.cell(finding_cycle, statusword[static_cast<std::size_t>(j)])), State::operation_enabled)
        << legbench::plant::kJointNames[j] << " at the finding, cycle " << finding_cycle;
  }
  // The safe stop as safe_stop.h has it: Quick stop sent in the finding's cycle f, Disable voltage from
  // cycle f+1 on, so "within 2 cycles all drives stopped and their power stages off". An emulated drive
  // acts on the RPDO1 it latches at a SYNC and reports the result in that SYNC's TPDO1, which the loop
  // reads at the start of the next cycle: row k shows what cycle k-1 sent. So from row f+1 on no drive
  // the master hears is in Operation enabled, and from row f+2 on none is in Quick stop active either.
  for (std::size_t row = finding_cycle + 1; row < samples.rows.size(); ++row) {
    for (int j = 0; j < legbench::plant::kJointCount; ++j) {
      if (j == c.joint && c.off_bus_at_stop) continue;
      const std::optional<State> state = state_of(samples.cell(row, statusword[static_cast<std::size_t>(j)]));
      EXPECT_NE(state, State::operation_enabled)
          << legbench::plant::kJointNames[j] << " at cycle " << row << ", finding at " << finding_cycle;
      if (row >= finding_cycle + 2) {
        EXPECT_NE(state, State::quick_stop_active)
            << legbench::plant::kJointNames[j] << " at cycle " << row << ", finding at " << finding_cycle;
      }
    }
  }
  // At the end every drive is off: Switch on disabled or Ready to switch on, the faulted one in Fault.
  const std::size_t last = samples.rows.size() - 1;
  for (int j = 0; j < legbench::plant::kJointCount; ++j) {
    const std::optional<State> state = state_of(samples.cell(last, statusword[static_cast<std::size_t>(j)]));
    if (j == c.joint && !c.back_by_end) {
      // A silent node never answers again: what it did is not observable from the master; the bus.log
      // part below is what shows it was told to stop.
      std::cout << "[   NOTE   ] " << joint << " is off the bus to the end; its last recorded state ("
                << state_text(state) << ") is from before the fault\n";
      continue;
    }
    const bool off = state == State::switch_on_disabled || state == State::ready_to_switch_on ||
                     (j == c.joint && state == State::fault);
    EXPECT_TRUE(off) << legbench::plant::kJointNames[j] << " ends " << state_text(state);
  }

  // bus.log: what the drives were last told. Cycle k's RPDO1s go out after the k-th SYNC and before
  // the (k+1)-th (the loop's exchange: RPDOs, then SYNC), so SYNCs count the cycles. A SYNC the log
  // missed only makes this check later, never wrong. A drive off the bus is sent its RPDO1s all the same.
  const fs::path bus_log = folder / "bus.log";
  if (!fs::exists(bus_log)) {
    std::cout << "[   NOTE   ] no bus.log in the run folder: the RPDO1 controlwords are not checked\n";
    return;
  }
  const std::vector<LoggedFrame> frames = read_candump(bus_log);
  const std::size_t offset = controlword_offset();
  std::size_t syncs = 0;
  std::vector<std::optional<std::uint16_t>> last_controlword(legbench::plant::kJointCount);
  for (const LoggedFrame& frame : frames) {
    if (frame.id == legbench::canopen::kCobIdSync) ++syncs;
    for (int j = 0; j < legbench::plant::kJointCount; ++j) {
      if (frame.id != legbench::canopen::kCobIdRpdo1Base + kNodes[j] || frame.data.size() < offset + 2) continue;
      const auto controlword = static_cast<std::uint16_t>(frame.data[offset] | (frame.data[offset + 1] << 8));
      last_controlword[static_cast<std::size_t>(j)] = controlword;
      if (syncs >= finding_cycle) {  // sent in the finding's cycle (quick stop) or later (disable voltage)
        EXPECT_NE(controlword & legbench::cia402::controlword::kCommandMask, legbench::cia402::controlword::kEnableOperation)
            << legbench::plant::kJointNames[j] << " told to enable operation after the finding (SYNC " << syncs << ")";
      }
    }
  }
  EXPECT_GT(syncs, finding_cycle) << "bus.log holds fewer SYNCs than the run sent";
  for (int j = 0; j < legbench::plant::kJointCount; ++j) {
    const auto& controlword = last_controlword[static_cast<std::size_t>(j)];
    ASSERT_TRUE(controlword.has_value()) << "no RPDO1 of " << legbench::plant::kJointNames[j] << " in bus.log";
    EXPECT_NE(*controlword & legbench::cia402::controlword::kCommandMask, legbench::cia402::controlword::kEnableOperation)
        << legbench::plant::kJointNames[j] << "'s last controlword is 0x" << std::hex << *controlword;
  }
}

INSTANTIATE_TEST_SUITE_P(, RunFault, ::testing::ValuesIn(kFaults),
                         [](const ::testing::TestParamInfo<FaultCase>& info) { return std::string(info.param.name); });

// ---- faults early and late --------------------------------------------------------------------------

class RunFaultTime : public ::testing::Test {
 protected:
  legbench::test::TestDirectory dir_{"legbench_fault_time_"};
  fs::path out() const { return dir_.dir() / "out"; }
  CliRun run(const std::string& fault) {
    return run_legbench(std::string("run ") + kScenario + kRunOptions + " --fault " + fault + " --out " +
                            shell_quote(out().string()),
                        dir_.dir());
  }
};

// The drive stops hearing the daemon's heartbeat before its 1016h is even written (12 ms, 2 ms after the
// first SYNC): it faults (8130h) once the consumer time has passed since the write, whatever the phase,
// and the run ends in a safe stop. Before, a drive watched the master only from the first heartbeat it
// heard, so this ran to exit 0.
TEST_F(RunFaultTime, AnEarlyHeartbeatLossIsStillFound) {
  for (const char* fault : {"knee:heartbeat-loss@0.012", "knee:heartbeat-loss@0.002"}) {
    SCOPED_TRACE(fault);
    fs::remove_all(out());
    const CliRun result = run(fault);
    ASSERT_EQ(result.exit_code, 3) << result.err;
    const std::vector<fs::path> folders = run_folders(out());
    ASSERT_EQ(folders.size(), 1u);
    const std::optional<nlohmann::json> report = read_report(folders.front());
    ASSERT_TRUE(report.has_value());
    const std::string detail = (*report)["stop"]["detail"];
    EXPECT_EQ((*report)["stop"]["reason"], "drive_fault") << detail;
    EXPECT_NE(detail.find("knee"), std::string::npos) << detail;
    EXPECT_NE(detail.find("8130h"), std::string::npos) << detail;
  }
}

// A fault whose time the run never reaches is said, in the log and in the report; the run itself is the
// nominal one.
TEST_F(RunFaultTime, AFaultAfterTheRunsEndIsSaidNeverToHaveBeenApplied) {
  const CliRun result = run("knee:silent@900");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.err.find("--fault knee:silent@900 was never applied"), std::string::npos) << result.err;
  const std::vector<fs::path> folders = run_folders(out());
  ASSERT_EQ(folders.size(), 1u);
  const std::optional<nlohmann::json> report = read_report(folders.front());
  ASSERT_TRUE(report.has_value());
  ASSERT_EQ((*report)["fault_notes"].size(), 1u) << report->dump(2);
  EXPECT_NE((*report)["fault_notes"][0].get<std::string>().find("never applied"), std::string::npos);
  EXPECT_NE(read_file(folders.front() / "report.md").find("never applied"), std::string::npos);
}

TEST_F(RunFaultTime, AFaultTimeBeyondADayIsBadInput) {
  const CliRun result = run("knee:silent@1e9");
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find("knee:silent@1e9"), std::string::npos) << result.err;
  EXPECT_TRUE(run_folders(out()).empty());
}

// ---- bad input -----------------------------------------------------------------------------------

class RunBadInput : public ::testing::Test {
 protected:
  legbench::test::TestDirectory dir_{"legbench_bad_input_"};
  fs::path out() const { return dir_.dir() / "out"; }
  CliRun run(const std::string& args) {
    return run_legbench("run " + args + " --no-dds --quiet --cycles 1 --out " + shell_quote(out().string()), dir_.dir());
  }
};

// The 1-based number of the first line of `text` that starts with `prefix`.
int line_of(const std::string& text, const std::string& prefix) {
  std::stringstream in(text);
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (line.rfind(prefix, 0) == 0) return number;
  }
  ADD_FAILURE() << "no line starting with '" << prefix << "'";
  return 0;
}

TEST_F(RunBadInput, AScenarioWithABadValueNamesTheFileTheLineAndTheField) {
  // The shipped scenario with one bad value in a nested map, so the key path must be the full one.
  std::string text = read_file(fs::path(LEGBENCH_SOURCE_DIR) / kScenario);
  const std::string good = "  load_mass_kg: 5\n";
  const std::size_t at = text.find(good);
  ASSERT_NE(at, std::string::npos) << "the acceptance gait has no hip load any more: pick another field";
  text.replace(at, good.size(), "  load_mass_kg: -5\n");
  const std::string file = dir_.write("bad_scenario.yaml", text);
  const int line = line_of(text, "  load_mass_kg:");

  const CliRun result = run(shell_quote(file) + " --lockstep");
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find(file + ":" + std::to_string(line) + ":"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("hip.load_mass_kg"), std::string::npos) << result.err;
  EXPECT_TRUE(run_folders(out()).empty()) << "a run folder for a scenario that does not load";
}

TEST_F(RunBadInput, ABenchFileWithABadValueNamesTheFileTheLineAndTheField) {
  const std::string text =
      "bench: test-bench\n"
      "sync_period_ms: 2\n"
      "limits:\n"
      "  following_error_stop_deg: 3\n"
      "  missing_tpdo_cycles: 0\n";
  const std::string file = dir_.write("bench.yaml", text);
  const CliRun result = run(std::string(kScenario) + " --lockstep --config " + shell_quote(file));
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find(file + ":" + std::to_string(line_of(text, "  missing_tpdo_cycles:")) + ":"),
            std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find("limits.missing_tpdo_cycles"), std::string::npos) << result.err;
  EXPECT_TRUE(run_folders(out()).empty()) << "a run folder for a bench file that does not load";
}

TEST_F(RunBadInput, ABusLoadOverBudgetIsRefusedWithTheCalculatorsExplanation) {
  // 1 ms SYNC: 94.9 % of the bus, a cycle of 127 % (docs/drives.md, "Default PDO mapping and bus load").
  const std::string file = dir_.write("bench.yaml", "sync_period_ms: 1\n");
  const CliRun result = run(std::string(kScenario) + " --lockstep --config " + shell_quote(file));
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find("bus load"), std::string::npos) << result.err;
  EXPECT_TRUE(std::regex_search(result.err, std::regex(R"([0-9]+(\.[0-9]+)? ?%)"))) << "no percent figure in\n" << result.err;
  // The check runs in the configure phase, after the run folder is made; a run refused before any drive
  // was enabled moved nothing, and its folder goes (docs/run.md: a refused run leaves none).
  EXPECT_TRUE(run_folders(out()).empty());
}

TEST_F(RunBadInput, AVirtualBusThatIsNotThereIsNamed) {
  const std::string socket = "/tmp/does-not-exist.sock";
  ASSERT_FALSE(fs::exists(socket)) << socket << " exists here: the test needs it absent";
  const CliRun result = run(std::string(kScenario) + " --lockstep --bus virtual:" + socket);
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find(socket), std::string::npos) << result.err;
  expect_no_half_written_folder(out());
}

TEST_F(RunBadInput, ASocketCanBusThisKernelDoesNotHaveIsNamed) {
  // Never drive real hardware from a unit test: where can0 exists, this is not the case under test.
  if (fs::exists("/sys/class/net/can0")) GTEST_SKIP() << "this machine has a can0";
  // Real time (no --lockstep): lockstep on SocketCAN is refused before the bus is opened (below).
  const CliRun result = run(std::string(kScenario) + " --bus socketcan:can0");
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find("can0"), std::string::npos) << result.err;
  expect_no_half_written_folder(out());
}

TEST_F(RunBadInput, LockstepOnASocketCanBusIsRefusedBeforeAnything) {
  const CliRun result = run(std::string(kScenario) + " --lockstep --bus socketcan:can0");
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find("socketcan:can0"), std::string::npos) << result.err;
  EXPECT_TRUE(run_folders(out()).empty());
}

}  // namespace
