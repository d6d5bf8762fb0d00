// `legbench run` brings a leg up wherever its cycle starts (docs/bring-up.md), as the built binary on
// the embedded emulator in lockstep: the heel-strike start of issue 14 (45 kg on the heel at t = 0, the
// belt at 1.1 m/s) that safe-stopped in the ramp before now completes; level_walk runs through its load
// phase with the hip robot's set-points continuous on the bus; and a scenario the bench cannot bring up
// is exit 2 before any drive is enabled, naming the key at its place.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/run_command.h"
#include "tests/support/summary_checks.h"
#include "tests/support/test_directory.h"

namespace {

namespace fs = std::filesystem;
using legbench::test::CliRun;
using legbench::test::read_file;
using legbench::test::run_legbench;
using legbench::test::shell_quote;

class BringUpRun : public ::testing::Test {
 protected:
  legbench::test::TestDirectory dir_{"legbench_bring_up_"};
  CliRun legbench(const std::string& args) { return run_legbench(args, dir_.dir()); }
  fs::path out(const std::string& name) const { return dir_.dir() / name; }

  fs::path run_folder(const fs::path& parent) const {
    std::vector<fs::path> folders;
    if (fs::exists(parent)) {
      for (const auto& entry : fs::directory_iterator(parent)) folders.push_back(entry.path());
    }
    EXPECT_EQ(folders.size(), 1u);
    return folders.empty() ? fs::path() : folders.front();
  }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

std::vector<std::string> phases_of(const nlohmann::json& summary) {
  std::vector<std::string> phases;
  for (const auto& p : summary["phases"]) phases.push_back(p["phase"]);
  return phases;
}

using legbench::test::failed_checks;

const std::vector<std::string> kPhases{"connect", "configure", "home", "enable", "ramp", "load", "gait", "rest", "disable"};

// Before the load phase (old code): exit 3 in the ramp, 0.064 s into the run, knee following error
// 0.0536 rad, EMCY 8611h; the heel carried 45 kg on a moving belt while the drives were enabled.
TEST_F(BringUpRun, TheHeelStrikeStartOfIssue14NowCompletes) {
  const CliRun run = legbench("run tests/data/scenarios/heel_strike_45kg.yaml --lockstep --no-dds --quiet --out " +
                              shell_quote(out("hs").string()));
  EXPECT_NE(run.exit_code, 3) << run.err;
  EXPECT_EQ(run.err.find("8611"), std::string::npos) << run.err;
  const nlohmann::json summary = nlohmann::json::parse(read_file(run_folder(out("hs")) / "summary.json"));
  EXPECT_TRUE(summary["stop"].is_null()) << summary["stop"];
  EXPECT_EQ(phases_of(summary), kPhases);
  const std::vector<std::string> failed = failed_checks(summary);
  EXPECT_EQ(std::count(failed.begin(), failed.end(), "completed"), 0);
  EXPECT_EQ(std::count(failed.begin(), failed.end(), "faults"), 0);
}

// level_walk: completes on the nominal leg; what fails at its cadence is the drives' continuous rating
// (docs/bring-up.md). The load phase is in the recording, with the joints held at the start pose.
TEST_F(BringUpRun, LevelWalkCompletesThroughItsLoadPhase) {
  const CliRun run = legbench("run scenarios/level_walk.yaml --lockstep --no-dds --quiet --out " + shell_quote(out("lw").string()));
  EXPECT_EQ(run.exit_code, 1) << run.err;
  const fs::path folder = run_folder(out("lw"));
  const nlohmann::json summary = nlohmann::json::parse(read_file(folder / "summary.json"));
  EXPECT_TRUE(summary["stop"].is_null());
  EXPECT_EQ(phases_of(summary), kPhases);
  EXPECT_EQ(failed_checks(summary), (std::vector<std::string>{"motor_duty_knee", "motor_duty_ankle_pf"}));

  std::ifstream samples(folder / "samples.csv");
  std::string line;
  std::getline(samples, line);
  const std::vector<std::string> header = split(line);
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t phase = col("phase"), tau = col("scenario_time_s"), target = col("knee_target_rad"),
                    actual = col("knee_actual_rad");
  ASSERT_LT(actual, header.size());
  std::size_t load_rows = 0;
  double worst_error_rad = 0.0;
  std::string previous;
  std::vector<std::string> order;
  while (std::getline(samples, line)) {
    const std::vector<std::string> cells = split(line);
    if (cells[phase] != previous) order.push_back(previous = cells[phase]);
    if (cells[phase] != "load") continue;
    ++load_rows;
    EXPECT_EQ(std::stod(cells[tau]), 0.0);  // the gait clock has not started
    worst_error_rad = std::max(worst_error_rad, std::abs(std::stod(cells[target]) - std::stod(cells[actual])));
  }
  // connect's one cycle is configure's first row (the phase changes within it).
  EXPECT_EQ(order, std::vector<std::string>(kPhases.begin() + 1, kPhases.end()));
  EXPECT_EQ(load_rows, 749u);  // bring_up.load_s 1.5 s at 2 ms, the last set-point sent a period ahead
  EXPECT_LT(worst_error_rad, 1e-3);  // the leg stands while the load goes on
}

// The hip robot's bring-up set-points as the bus carried them (RPDO2 of node 4, 304h): lifted from the
// first cycle, continuous into the scenario's state, the weight on only after the foot is down, the belt
// still until the gait clock runs.
TEST_F(BringUpRun, TheHipSetPointsOnTheBusAreContinuous) {
  const CliRun run = legbench("run scenarios/level_walk.yaml --lockstep --cycles 1 --no-dds --quiet --out " +
                              shell_quote(out("bus").string()));
  ASSERT_NE(run.exit_code, 3) << run.err;
  std::ifstream log(run_folder(out("bus")) / "bus.log");
  struct SetPoint {
    double lift_m, lift_mps, weight, belt_mps;
  };
  std::vector<SetPoint> sent;
  const std::regex frame(R"(^\([0-9.]+\) \S+ 304#([0-9A-F]{16})$)");
  for (std::string line; std::getline(log, line);) {
    std::smatch m;
    if (!std::regex_match(line, m, frame)) continue;
    const std::string hex = m[1];
    const auto u16 = [&](int at) {
      return static_cast<std::uint16_t>(std::stoul(hex.substr(at * 2 + 2, 2) + hex.substr(at * 2, 2), nullptr, 16));
    };
    sent.push_back({static_cast<std::int16_t>(u16(0)) * 10e-6, static_cast<std::int16_t>(u16(2)) * 10e-6, u16(4) * 1e-4,
                    u16(6) * 1e-4});
  }
  ASSERT_GT(sent.size(), 1000u);
  EXPECT_GT(sent.front().lift_m, 0.025);
  EXPECT_EQ(sent.front().weight, 0.0);
  EXPECT_EQ(sent.front().belt_mps, 0.0);
  EXPECT_EQ(sent.back().lift_m, 0.0);
  EXPECT_EQ(sent.back().weight, 1.0);
  constexpr double kPeriod_s = 0.002;
  bool weight_started = false, belt_started = false;
  double peak_belt_mps = 0.0;
  for (std::size_t k = 1; k < sent.size(); ++k) {
    const SetPoint& a = sent[k - 1];
    const SetPoint& b = sent[k];
    // Position by its rate (to the PDO's resolution), no jump in either.
    EXPECT_NEAR(b.lift_m - a.lift_m, 0.5 * (a.lift_mps + b.lift_mps) * kPeriod_s, 3e-5) << k;
    EXPECT_LT(std::abs(b.lift_mps - a.lift_mps), 1e-3) << k;  // 1.5 s blend of ~36 mm: < 0.5 mm/s per cycle
    EXPECT_LT(std::abs(b.weight - a.weight), 0.01) << k;
    EXPECT_LT(std::abs(b.belt_mps - a.belt_mps), 0.01) << k;  // 1.1 m/s over a 0.5 s lead-in: 4.4 mm/s per cycle
    if (b.weight > 0.0 && !weight_started) {
      weight_started = true;
      EXPECT_EQ(b.lift_m, 0.0) << "the weight went on before the foot was down";
    }
    if (b.belt_mps > 0.0 && !belt_started) {
      belt_started = true;
      EXPECT_EQ(b.weight, 1.0) << "the belt moved before the leg stood in the scenario's state";
    }
    peak_belt_mps = std::max(peak_belt_mps, b.belt_mps);
  }
  EXPECT_NEAR(peak_belt_mps, 1.098, 1e-3);
}

// A scenario the bench cannot bring up: exit 2, FILE:LINE:COL at the key, no run folder.
TEST_F(BringUpRun, AScenarioTheBenchCannotBringUpIsExit2AtItsKey) {
  const std::string text = read_file(fs::path(LEGBENCH_SOURCE_DIR) / "scenarios/level_walk.yaml");
  struct Case {
    std::string from, to, expected;
  };
  const std::vector<Case> cases{
      {"ground_y_m: -0.946", "ground_y_m: -0.6", R"(:\d+:15: contact\.ground_y_m: the ground is above the lifted foot)"},
      {"treadmill_speed_mps: 1.0980", "treadmill_speed_mps: 2.5",
       R"(:\d+:24: contact\.treadmill_speed_mps: the belt at 2\.5 m/s is beyond the bench's 2 m/s)"},
      // A start pose beyond the knee's range: the parser's refusal, at the via-point.
      {"knee:     [[0, ", "knee:     [[0, 12", R"(:\d+:\d+: trajectory\.joints\.knee: angle 12\S* deg at t = 0 is outside the knee's range)"},
  };
  int n = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.from);
    std::string changed = text;
    const std::size_t at = changed.find(c.from);
    ASSERT_NE(at, std::string::npos);
    changed.replace(at, c.from.size(), c.to);
    const fs::path scenario = out("refused" + std::to_string(n) + ".yaml");
    std::ofstream(scenario) << changed;
    const fs::path runs = out("runs" + std::to_string(n++));
    const CliRun run = legbench("run " + shell_quote(scenario.string()) + " --lockstep --no-dds --out " + shell_quote(runs.string()));
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_TRUE(std::regex_search(run.err, std::regex(std::regex_replace(scenario.string(), std::regex(R"([.])"), R"(\.)") +
                                                      c.expected)))
        << run.err;
    EXPECT_FALSE(fs::exists(runs) && !fs::is_empty(runs)) << "a refused run left a folder";
    EXPECT_EQ(run.err.find("phase enable"), std::string::npos);
  }
}

}  // namespace
