// `legbench run` in the cyclic synchronous velocity and torque modes (the scenario's control block), as
// the built binary on the embedded emulator in lockstep: the acceptance gait passes its own acceptance
// limits in csv and in cst with the default gains; the drives are put in the chosen mode (6060h by SDO,
// on the bus) and followed it (6061h, the events); the following error is target - actual as in csp
// (the recorded targets are the same reference in every mode); a mode per joint; a bad mode is exit 2
// with FILE:LINE:COL: key.path.

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace {

namespace fs = std::filesystem;
using legbench::test::CliRun;
using legbench::test::read_file;
using legbench::test::run_legbench;
using legbench::test::shell_quote;

constexpr const char* kJoints[] = {"knee", "ankle_pf", "ankle_ie"};

fs::path run_folder(const fs::path& out) {
  std::vector<fs::path> folders;
  if (fs::exists(out)) {
    for (const auto& entry : fs::directory_iterator(out)) folders.push_back(entry.path());
  }
  EXPECT_EQ(folders.size(), 1u) << out;
  return folders.empty() ? fs::path() : folders.front();
}

const nlohmann::json* check(const nlohmann::json& report, const std::string& name) {
  for (const auto& c : report["verdict"]["checks"]) {
    if (c["name"] == name) return &c;
  }
  return nullptr;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

std::string upper(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return text;
}

// The value the master last wrote by SDO expedited download to `node` ("ID#DATA" in bus.log, client
// request 600h + node) with the request bytes `request` (command, index, subindex, e.g. "2F606000":
// one byte to 6060h:00), as a little-endian number of `bytes` bytes; -1 when there is none.
long written_on_the_bus(const fs::path& folder, int node, const std::string& request, int bytes) {
  std::ifstream in(folder / "bus.log");
  char id[8];
  std::snprintf(id, sizeof id, "%03X#", 0x600 + node);
  const std::string prefix = std::string(id) + request;
  long value = -1;
  for (std::string line; std::getline(in, line);) {
    const std::string text = upper(line);
    const std::size_t at = text.find(prefix);
    if (at == std::string::npos) continue;
    value = 0;
    for (int b = bytes - 1; b >= 0; --b) {
      value = value * 256 + std::stol(text.substr(at + prefix.size() + 2 * static_cast<std::size_t>(b), 2), nullptr, 16);
    }
  }
  return value;
}

// The mode the master wrote to 6060h:00 of `node` (-1: none).
int mode_written_on_the_bus(const fs::path& folder, int node) {
  return static_cast<int>(written_on_the_bus(folder, node, "2F606000", 1));
}

// The gait rows' target angles of samples.csv, per joint.
std::vector<std::vector<double>> gait_targets(const fs::path& folder) {
  std::ifstream in(folder / "samples.csv");
  std::string header;
  std::getline(in, header);
  const std::vector<std::string> names = split(header);
  const auto index = [&](const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    EXPECT_NE(it, names.end()) << name;
    return static_cast<std::size_t>(it - names.begin());
  };
  const std::size_t phase = index("phase");
  std::vector<std::size_t> target;
  for (const char* joint : kJoints) target.push_back(index(std::string(joint) + "_target_rad"));
  std::vector<std::vector<double>> out(3);
  for (std::string line; std::getline(in, line);) {
    const std::vector<std::string> cells = split(line);
    if (cells.size() <= phase || cells[phase] != "gait") continue;
    for (std::size_t j = 0; j < 3; ++j) out[j].push_back(std::stod(cells[target[j]]));
  }
  return out;
}

class RunModes : public ::testing::Test {
 protected:
  legbench::test::TestDirectory dir_{"legbench_run_modes_"};
  fs::path out(const std::string& name) const { return dir_.dir() / name; }

  // Runs `scenario` (relative to the source directory) in lockstep; the run folder.
  fs::path run(const std::string& scenario, const std::string& name, int expected_exit = 0) {
    const CliRun result = run_legbench("run " + scenario + " --lockstep --no-dds --quiet --out " +
                                           shell_quote(out(name).string()),
                                       dir_.dir());
    EXPECT_EQ(result.exit_code, expected_exit) << result.out << result.err;
    return run_folder(out(name));
  }

  // The shipped acceptance gait, one cycle, its acceptance limits unchanged, with every joint in `mode`
  // (the control block's default gains): written into the test's directory.
  fs::path acceptance_gait_in(const std::string& mode, const std::string& mode_text) {
    std::string text = read_file(fs::path(LEGBENCH_SOURCE_DIR) / "scenarios/acceptance_gait.yaml");
    const std::size_t cycles = text.find("\ncycles: ");
    EXPECT_NE(cycles, std::string::npos);
    text.replace(cycles, text.find('\n', cycles + 1) - cycles, "\ncycles: 1");
    text += "control:\n  mode: " + mode_text + "\n";
    const fs::path scenario = out("acceptance_gait_" + mode + ".yaml");
    std::ofstream(scenario) << text;
    return scenario;
  }

  // The acceptance run of one mode on every joint: passes, its tracking within the limits and printed.
  fs::path passes_in(const std::string& mode, int mode_value, const std::string& mode_name) {
    const fs::path folder = run(shell_quote(acceptance_gait_in(mode, mode).string()), mode);
    const nlohmann::json report = nlohmann::json::parse(read_file(folder / "summary.json"));
    EXPECT_EQ(report["verdict"]["passed"], true) << report["verdict"].dump(2);
    EXPECT_TRUE(report["stop"].is_null()) << report["stop"].dump();
    std::printf("[ measured ] %s:", mode.c_str());
    for (const char* joint : kJoints) {
      const nlohmann::json* following = check(report, std::string("following_error_") + joint);
      const nlohmann::json* residual = check(report, std::string("torque_residual_rms_") + joint);
      if (following == nullptr || residual == nullptr) {
        ADD_FAILURE() << "no following-error or model check for " << joint;
        continue;
      }
      EXPECT_EQ((*following)["passed"], true) << joint;
      EXPECT_GT((*following)["measured"].get<double>(), 0.0) << joint << ": measured, not left at zero";
      std::printf("  %s following error %.3f deg (limit %.2f), torque residual RMS %.3f N m (limit %.2f)", joint,
                  (*following)["measured"].get<double>(), (*following)["limit"].get<double>(),
                  (*residual)["measured"].get<double>(), (*residual)["limit"].get<double>());
    }
    std::printf("\n");
    for (int node = 1; node <= 3; ++node) {
      EXPECT_EQ(mode_written_on_the_bus(folder, node), mode_value) << "6060h of node " << node << " in bus.log";
    }
    // The drives took the mode (6061h read back by the master: the configured event names it).
    const std::string events = read_file(folder / "events.log");
    const std::string configured = "drive configured, mode " + mode_name;
    std::size_t drives = 0;
    for (std::size_t at = events.find(configured); at != std::string::npos; at = events.find(configured, at + 1)) ++drives;
    EXPECT_EQ(drives, 3u) << events;
    EXPECT_EQ(events.find("mode_mismatch"), std::string::npos) << events;
    return folder;
  }
};

TEST_F(RunModes, TheAcceptanceGaitPassesInCsvAndInCstWithTheSameReference) {
  const fs::path csv = passes_in("csv", 9, "cyclic synchronous velocity (csv)");
  const fs::path cst = passes_in("cst", 10, "cyclic synchronous torque (cst)");
  // The following error is target - actual in every mode: the recorded targets are the scenario's
  // reference, whichever set-point the drives were sent.
  const auto a = gait_targets(csv);
  const auto b = gait_targets(cst);
  ASSERT_FALSE(a[0].empty());
  for (std::size_t j = 0; j < 3; ++j) {
    ASSERT_EQ(a[j].size(), b[j].size()) << kJoints[j];
    for (std::size_t k = 0; k < a[j].size(); ++k) ASSERT_DOUBLE_EQ(a[j][k], b[j][k]) << kJoints[j] << " row " << k;
  }
}

TEST_F(RunModes, AModePerJoint) {
  // The mode given per joint.
  const fs::path scenario = acceptance_gait_in("mixed", "{knee: cst, ankle_pf: csv, ankle_ie: csp}");
  const fs::path folder = run(shell_quote(scenario.string()), "mixed");
  EXPECT_EQ(mode_written_on_the_bus(folder, 1), 10);
  EXPECT_EQ(mode_written_on_the_bus(folder, 2), 9);
  EXPECT_EQ(mode_written_on_the_bus(folder, 3), 8);
  // 6072h (max torque, per mille of the rated torque) is written in every mode, not only in cst: a
  // limit of a cst run must not carry over into a later csp run on the same drive. The knee (cst) and
  // the ankle_pf (csv) have one drive type: one value.
  const long knee_max_torque = written_on_the_bus(folder, 1, "2B726000", 2);
  EXPECT_GT(knee_max_torque, 0);
  EXPECT_EQ(written_on_the_bus(folder, 2, "2B726000", 2), knee_max_torque);
  EXPECT_GT(written_on_the_bus(folder, 3, "2B726000", 2), 0) << "no 6072h written to the csp drive";
  const nlohmann::json report = nlohmann::json::parse(read_file(folder / "summary.json"));
  EXPECT_EQ(report["verdict"]["passed"], true) << report["verdict"].dump(2);
}

TEST_F(RunModes, ABadModeIsExit2WithFileLineAndKey) {
  const CliRun result = run_legbench("run tests/data/scenarios/bad_control_mode.yaml --lockstep --no-dds --out " +
                                         shell_quote(out("bad").string()),
                                     dir_.dir());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("tests/data/scenarios/bad_control_mode.yaml:9:31: control.mode.ankle_pf: unknown control "
                            "mode 'velocity'"),
            std::string::npos)
      << result.err;
  EXPECT_FALSE(fs::exists(out("bad"))) << "a refused run leaves no folder";
}

}  // namespace
