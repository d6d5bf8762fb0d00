// `legbench sweep`, as the built binary: a 2 x 2 sweep (folders, sweep.csv's columns and rows, sweep.md,
// the exit code the verdicts call for, --collect writing the same sweep.csv again), the scenario's own
// stride giving the plain lockstep run's figures digit for digit, bad input (a key the scenario does not
// have, a value of another kind) as exit 2 with nothing run, a run's safe stop as exit 3, --fault given to
// every run (and printed by --plan; a bad spec exit 2), and --plan's command lines run by hand and collected. Every run is one gait cycle, so that the whole file takes seconds.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <legbench/bench/commands/sweep_plan.h>
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace {

namespace fs = std::filesystem;
using legbench::test::CliRun;
using legbench::test::read_file;
using legbench::test::run_legbench;
using legbench::test::shell_quote;
using legbench::test::TestDirectory;

constexpr const char* kScenario = "scenarios/acceptance_gait.yaml";

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::vector<std::string> cells;
    for (std::stringstream row(line + ","); std::getline(row, cells.emplace_back(), ',');) {}
    cells.pop_back();
    rows.push_back(cells);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
}

std::vector<fs::path> folders_in(const fs::path& dir) {
  std::vector<fs::path> folders;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(dir, error)) {
    if (entry.is_directory()) folders.push_back(entry.path());
  }
  std::sort(folders.begin(), folders.end());
  return folders;
}

// The one run folder (with a summary.json) under a combination's folder or a --out folder.
nlohmann::json summary_under(const fs::path& dir) {
  for (const fs::path& folder : folders_in(dir)) {
    if (fs::exists(folder / "summary.json")) return nlohmann::json::parse(read_file(folder / "summary.json"));
  }
  ADD_FAILURE() << "no summary.json under " << dir;
  return {};
}

TEST(SweepPlan, ParseVaryKeepsCommasInsideAList) {
  const auto key = legbench::commands::parse_vary("parameters.masses_kg=[1.7,1.3,1.3],[2,1,1]");
  EXPECT_EQ(key.key, "parameters.masses_kg");
  EXPECT_EQ(key.values, (std::vector<std::string>{"[1.7,1.3,1.3]", "[2,1,1]"}));
  EXPECT_EQ(legbench::commands::parse_vary("bench.limits.hard_margin_deg=3").target,
            legbench::commands::SweepTarget::bench);
  EXPECT_EQ(legbench::commands::parse_vary("drives.knee.output_current_limit_A=8").target,
            legbench::commands::SweepTarget::drives);
  EXPECT_EQ(legbench::commands::combination_folder({key}, {"[1.7,1.3,1.3]"}), "parameters.masses_kg=_1.7_1.3_1.3_");
}

TEST(SweepPlan, StrideScalesEveryTimeAndTheBelt) {
  TestDirectory dir("sweep_plan_");
  const std::string file = dir.write("s.yaml",
                                     "name: s\ncycle_s: 2\ntrajectory:\n  joints:\n    knee: [[0, 1], [1, 2], [2, 1]]\n"
                                     "hip:\n  y_m: {mode: cubic_rest, points: [[0, 0], [2, 0]]}\n"
                                     "contact: {ground_y_m: -1, treadmill_speed_mps: 1}\n");
  const std::vector<legbench::commands::SweepKey> keys{legbench::commands::parse_vary("stride_s=1")};
  const auto sources = legbench::commands::read_sweep_sources(file, "", keys);
  const YAML::Node edited = YAML::Load(legbench::commands::edit_combination(sources, keys, {"1"}).scenario);
  EXPECT_EQ(edited["cycle_s"].as<double>(), 1.0);
  EXPECT_EQ(edited["trajectory"]["joints"]["knee"][1][0].as<double>(), 0.5);
  EXPECT_EQ(edited["trajectory"]["joints"]["knee"][2][0].as<double>(), 1.0);
  EXPECT_EQ(edited["trajectory"]["joints"]["knee"][1][1].as<double>(), 2.0);  // angles stay
  EXPECT_EQ(edited["hip"]["y_m"]["points"][1][0].as<double>(), 1.0);
  EXPECT_EQ(edited["contact"]["treadmill_speed_mps"].as<double>(), 2.0);
}

TEST(SweepCommand, TwoByTwoSweepWritesFoldersTablesAndCollectRebuildsThem) {
  TestDirectory dir("sweep_");
  const fs::path out = dir.dir() / "sweep";
  const CliRun run = run_legbench(std::string("sweep ") + kScenario +
                                      " --vary stride_s=1.3,1.1 --vary hip.load_mass_kg=5,6 --cycles 1 --jobs 2 --out " +
                                      shell_quote(out.string()),
                                  dir.dir());
  const std::vector<fs::path> folders = folders_in(out);
  ASSERT_EQ(folders.size(), 4u) << run.err;
  EXPECT_EQ(folders[0].filename(), "stride_s=1.1,hip.load_mass_kg=5");
  EXPECT_EQ(folders[3].filename(), "stride_s=1.3,hip.load_mass_kg=6");
  for (const fs::path& folder : folders) {
    EXPECT_TRUE(fs::exists(folder / "scenario.yaml")) << folder;
    EXPECT_EQ(folders_in(folder).size(), 1u) << folder << ": one run folder";
  }
  // The varied values are those the run was given.
  EXPECT_EQ(summary_under(out / "stride_s=1.1,hip.load_mass_kg=6").at("/scenario/name"_json_pointer), "acceptance_gait");
  EXPECT_NE(read_file(out / "stride_s=1.1,hip.load_mass_kg=6" / "scenario.yaml").find("load_mass_kg: 6"), std::string::npos);

  const std::string csv = read_file(out / "sweep.csv");
  const auto rows = csv_rows(csv);
  ASSERT_EQ(rows.size(), 5u) << csv;
  const std::vector<std::string>& header = rows[0];
  ASSERT_GE(header.size(), 5u);
  EXPECT_EQ(header[0], "stride_s");
  EXPECT_EQ(header[1], "hip.load_mass_kg");
  EXPECT_EQ(header[2], "verdict");
  EXPECT_EQ(header[3], "exit_code");
  const std::size_t duty = column(header, "motor_duty_knee");
  ASSERT_LT(duty, header.size()) << csv;
  EXPECT_EQ(rows[1][0], "1.3");
  EXPECT_EQ(rows[1][1], "5");
  EXPECT_EQ(rows[2][1], "6");
  EXPECT_EQ(rows[3][0], "1.1");
  bool any_failed = false;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    ASSERT_EQ(rows[r].size(), header.size()) << csv;
    EXPECT_TRUE(rows[r][2] == "PASS" || rows[r][2] == "FAIL") << csv;
    EXPECT_EQ(rows[r][3], rows[r][2] == "PASS" ? "0" : "1") << csv;
    EXPECT_FALSE(rows[r][duty].empty()) << csv;
    any_failed = any_failed || rows[r][2] == "FAIL";
  }
  // A faster stride asks more of the knee.
  EXPECT_GT(std::stod(rows[3][duty]), std::stod(rows[1][duty])) << csv;
  EXPECT_EQ(run.exit_code, any_failed ? 1 : 0) << run.err;
  const std::string md = read_file(out / "sweep.md");
  EXPECT_NE(md.find("| stride_s | hip.load_mass_kg | verdict |"), std::string::npos) << md;
  EXPECT_NE(md.find("of 4 runs passed"), std::string::npos) << md;

  const CliRun collect = run_legbench("sweep --collect " + shell_quote(out.string()), dir.dir());
  EXPECT_EQ(collect.exit_code, run.exit_code) << collect.err;
  EXPECT_EQ(read_file(out / "sweep.csv"), csv);
}

TEST(SweepCommand, OwnStrideGivesThePlainLockstepRunsFigures) {
  TestDirectory dir("sweep_");
  const fs::path out = dir.dir() / "sweep";
  const fs::path plain = dir.dir() / "plain";
  const CliRun sweep = run_legbench(std::string("sweep ") + kScenario + " --vary stride_s=1.3 --cycles 1 --quiet --out " +
                                        shell_quote(out.string()),
                                    dir.dir());
  ASSERT_EQ(sweep.exit_code, 0) << sweep.err;
  const CliRun run = run_legbench(std::string("run ") + kScenario + " --lockstep --no-dds --quiet --cycles 1 --out " +
                                      shell_quote(plain.string()),
                                  dir.dir());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json swept = summary_under(out / "stride_s=1.3").at("verdict").at("checks");
  const nlohmann::json alone = summary_under(plain).at("verdict").at("checks");
  ASSERT_EQ(swept.size(), alone.size());
  for (std::size_t i = 0; i < alone.size(); ++i) {
    EXPECT_EQ(swept[i].at("name"), alone[i].at("name"));
    // JSON's numbers print every digit of the double: equal text is equal figures.
    EXPECT_EQ(swept[i].at("measured").dump(), alone[i].at("measured").dump()) << alone[i].at("name");
  }
  EXPECT_EQ(summary_under(out / "stride_s=1.3").at("cycles"), summary_under(plain).at("cycles"));
}

// A bench key (the defaults have no file: the key is added) whose value stops the leg: the run's safe
// stop is the sweep's exit 3, and the row says STOPPED with the run's exit code.
TEST(SweepCommand, SafeStopOfARunIsExit3) {
  TestDirectory dir("sweep_");
  const fs::path out = dir.dir() / "sweep";
  const CliRun run = run_legbench(std::string("sweep ") + kScenario +
                                      " --vary bench.limits.following_error_stop_deg=0.01 --cycles 1 --quiet --out " +
                                      shell_quote(out.string()),
                                  dir.dir());
  EXPECT_EQ(run.exit_code, 3) << run.err;
  const auto rows = csv_rows(read_file(out / "sweep.csv"));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0][0], "bench.limits.following_error_stop_deg");
  EXPECT_EQ(rows[1][1], "STOPPED");
  EXPECT_EQ(rows[1][2], "3");
  EXPECT_NE(read_file(out / "bench.limits.following_error_stop_deg=0.01" / "bench.yaml").find("following_error_stop_deg: 0.01"),
            std::string::npos);
}

// The fault goes to every combination's run: each stops on it (a sweep without it passes: TwoByTwo...).
TEST(SweepCommand, FaultGoesToEveryRun) {
  TestDirectory dir("sweep_");
  const fs::path out = dir.dir() / "sweep";
  const CliRun run = run_legbench(std::string("sweep ") + kScenario +
                                      " --vary hip.load_mass_kg=5,6 --fault knee:following-error@1.0 --cycles 1 --quiet --out " +
                                      shell_quote(out.string()),
                                  dir.dir());
  EXPECT_EQ(run.exit_code, 3) << run.err;
  for (const char* folder : {"hip.load_mass_kg=5", "hip.load_mass_kg=6"}) {
    const nlohmann::json summary = summary_under(out / folder);
    ASSERT_TRUE(summary.contains("stop")) << folder;
    EXPECT_NE(summary.at("/stop/detail"_json_pointer).get<std::string>().find("knee"), std::string::npos) << folder;
  }
  const auto rows = csv_rows(read_file(out / "sweep.csv"));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1][1], "STOPPED");
  EXPECT_EQ(rows[2][1], "STOPPED");
  EXPECT_NE(read_file(out / "sweep.md").find("--fault knee:following-error@1.0"), std::string::npos);
}

TEST(SweepCommand, PlanPrintsTheFaultsAndABadOneIsExit2WithNothingWritten) {
  TestDirectory dir("sweep_");
  const fs::path out = dir.dir() / "sweep";
  const CliRun plan = run_legbench(std::string("sweep ") + kScenario +
                                       " --vary hip.load_mass_kg=5,6 --fault 2:silent@3 --fault knee:over-current --plan --out " +
                                       shell_quote(out.string()),
                                   dir.dir());
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  std::istringstream text(plan.out);
  int lines = 0;
  for (std::string line; std::getline(text, line); ++lines) {
    EXPECT_NE(line.find(" --fault 2:silent@3 --fault knee:over-current"), std::string::npos) << line;
  }
  EXPECT_EQ(lines, 2) << plan.out;
  const nlohmann::json saved = nlohmann::json::parse(read_file(out / "sweep.json"));
  EXPECT_EQ(saved.at("faults"), (nlohmann::json{"2:silent@3", "knee:over-current"}));

  const fs::path bad_out = dir.dir() / "bad";
  const CliRun bad = run_legbench(std::string("sweep ") + kScenario + " --vary hip.load_mass_kg=5 --fault knee:explode --out " +
                                      shell_quote(bad_out.string()),
                                  dir.dir());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("knee:explode"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(bad_out));
}

TEST(SweepCommand, UnknownKeyIsExit2NamingItAndNothingRuns) {
  TestDirectory dir("sweep_");
  const fs::path out = dir.dir() / "sweep";
  const CliRun run = run_legbench(std::string("sweep ") + kScenario + " --vary hip.load_mas_kg=5,6 --cycles 1 --out " +
                                      shell_quote(out.string()),
                                  dir.dir());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("hip.load_mas_kg"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("acceptance_gait.yaml:"), std::string::npos) << run.err;  // FILE:LINE:COL
  EXPECT_NE(run.err.find("load_mass_kg"), std::string::npos) << run.err;           // the keys there are
  EXPECT_FALSE(fs::exists(out));
}

TEST(SweepCommand, ValueOfAnotherKindIsExit2NamingTheKey) {
  TestDirectory dir("sweep_");
  const fs::path out = dir.dir() / "sweep";
  for (const std::string vary : {"hip.load_mass_kg=5,heavy", "contact.treadmill_speed_mps=[1,2]"}) {
    const CliRun run = run_legbench(std::string("sweep ") + kScenario + " --vary " + shell_quote(vary) +
                                        " --cycles 1 --out " + shell_quote(out.string()),
                                    dir.dir());
    EXPECT_EQ(run.exit_code, 2) << vary;
    EXPECT_NE(run.err.find(vary.substr(0, vary.find('='))), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("is a number"), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(out)) << vary;
  }
}

TEST(SweepCommand, PlanPrintsOneRunLinePerCombinationAndCollectReadsTheirFolders) {
  TestDirectory dir("sweep_");
  const fs::path out = dir.dir() / "sweep";
  const CliRun plan = run_legbench(std::string("sweep ") + kScenario + " --vary hip.load_mass_kg=5,6 --cycles 1 --plan --out " +
                                       shell_quote(out.string()),
                                   dir.dir());
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  std::vector<std::string> lines;
  std::istringstream text(plan.out);
  for (std::string line; std::getline(text, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 2u) << plan.out;
  for (const fs::path& folder : folders_in(out)) EXPECT_TRUE(folders_in(folder).empty()) << "nothing ran: " << folder;
  // As another machine would: each line as printed, `legbench` being the built binary.
  for (const std::string& line : lines) {
    ASSERT_EQ(line.rfind("legbench run ", 0), 0u) << line;
    const CliRun run = run_legbench(line.substr(std::string("legbench ").size()), dir.dir());
    EXPECT_EQ(run.exit_code, 0) << line << "\n" << run.err;
  }
  const CliRun collect = run_legbench("sweep --collect " + shell_quote(out.string()) + " --quiet", dir.dir());
  EXPECT_EQ(collect.exit_code, 0) << collect.err;
  const auto rows = csv_rows(read_file(out / "sweep.csv"));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1][1], "PASS");
  EXPECT_EQ(rows[2][1], "PASS");
  EXPECT_EQ(rows[2][2], "0");
}

}  // namespace
