// `legbench plant`, run as the built binary (LEGBENCH_CLI) from the source directory: the CSV's exact
// header and row count, the summary on stdout, the plot, and the exit codes and messages of bad input.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <legbench/bench/report/gnuplot.h>
#include <legbench/bench/report/plant_report.h>
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace {

namespace fs = std::filesystem;

using legbench::test::CliRun;
using legbench::test::read_file;
using legbench::test::run_legbench;
using legbench::test::shell_quote;
using legbench::test::TestDirectory;

class PlantCommand : public ::testing::Test {
 protected:
  // Runs `legbench ARGS` in the source directory; `env` is prepended (e.g. "PATH=/nowhere").
  CliRun legbench(const std::string& args, const std::string& env = "") const { return run_legbench(args, dir_, env); }

  std::string path(const std::string& name) const { return directory_.path(name); }

  const TestDirectory directory_{"legbench_plant_test_"};
  const fs::path& dir_ = directory_.dir();
};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<double> numbers_of(const std::string& line) {
  std::vector<double> out;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) out.push_back(std::stod(cell));
  return out;
}

bool has_gnuplot() { return legbench::bench::find_gnuplot().has_value(); }

TEST_F(PlantCommand, SeedSwingCsvHasTheExactHeaderAndOneRowPerSample) {
  const std::string csv = path("out/seed_swing.csv");  // out/ does not exist yet: created
  const CliRun run = legbench("plant scenarios/seed_swing.yaml --csv " + shell_quote(csv));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<std::string> lines = lines_of(read_file(csv));
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0],
            "t,knee_q,ankle_pf_q,ankle_ie_q,knee_qd,ankle_pf_qd,ankle_ie_qd,knee_qdd,ankle_pf_qdd,ankle_ie_qdd,"
            "knee_tau_ne,ankle_pf_tau_ne,ankle_ie_tau_ne,knee_tau_le,ankle_pf_tau_le,ankle_ie_tau_le,"
            "knee_tau_sb,ankle_pf_tau_sb,ankle_ie_tau_sb,toe_x,toe_y,toe_z");
  EXPECT_EQ(lines.size(), 2501u + 1u);  // 2.5 s / 1 ms + 1 samples, both ends, and the header

  // t = k T from 0 to 2.5 s; SI values with full precision.
  const std::vector<double> first = numbers_of(lines[1]);
  const std::vector<double> mid = numbers_of(lines[1 + 1250]);
  const std::vector<double> last = numbers_of(lines.back());
  ASSERT_EQ(first.size(), 22u);
  EXPECT_EQ(first[0], 0.0);
  EXPECT_DOUBLE_EQ(mid[0], 1.25);
  EXPECT_DOUBLE_EQ(last[0], 2.5);
  EXPECT_NEAR(mid[1], 60.0 * std::numbers::pi / 180.0, 1e-14);   // knee 60 deg, in rad
  EXPECT_NEAR(mid[2], -20.0 * std::numbers::pi / 180.0, 1e-14);  // ankle_pf
  EXPECT_NEAR(mid[4], 0.0, 1e-12);                    // at rest at the via-point
  // The three methods agree.
  for (const std::string& line : {lines[1], lines[1 + 600], lines[1 + 1250], lines[1 + 2000]}) {
    const std::vector<double> v = numbers_of(line);
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(v[10 + j], v[13 + j], 1e-9);
      EXPECT_NEAR(v[10 + j], v[16 + j], 1e-9);
    }
  }
  // Toe in frame 0 by the closed form: [l1 cos t1 + d3 sin(t1+t2), l1 sin t1 - d3 cos(t1+t2), 0].
  const double t1 = mid[1], t2 = mid[2];
  EXPECT_NEAR(mid[19], 0.45 * std::cos(t1) + 0.25 * std::sin(t1 + t2), 1e-12);
  EXPECT_NEAR(mid[20], 0.45 * std::sin(t1) - 0.25 * std::cos(t1 + t2), 1e-12);
  EXPECT_NEAR(mid[21], 0.0, 1e-12);
  // Written via a temporary file: nothing else is left beside it.
  EXPECT_EQ(std::distance(fs::directory_iterator(fs::path(csv).parent_path()), fs::directory_iterator()), 1);
  EXPECT_NE(run.err.find("wrote " + csv + " (2501 rows + header)"), std::string::npos) << run.err;
}

TEST_F(PlantCommand, SummaryOnStdoutHasPerJointLinesAndTheDriveVerdict) {
  const CliRun run = legbench("plant scenarios/seed_swing.yaml");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string& out = run.out;
  EXPECT_NE(out.find("Scenario seed_swing (scenarios/seed_swing.yaml): 1 cycle of 2.5 s, 2501 samples"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("peak|tau| N m"), std::string::npos) << out;
  for (const char* joint : {"  knee ", "  ankle_pf ", "  ankle_ie "}) {
    EXPECT_NE(out.find(joint), std::string::npos) << joint << "\n" << out;
  }
  EXPECT_NE(out.find("Largest disagreement between methods: "), std::string::npos) << out;
  EXPECT_NE(out.find("RMS motor torque (N m)"), std::string::npos) << out;
  EXPECT_NE(out.find("peak motor speed (rpm)"), std::string::npos) << out;
  const std::vector<std::string> lines = lines_of(out);
  bool verdict_row = false;
  for (const std::string& line : lines) {
    if (line.rfind("  verdict", 0) == 0) {
      verdict_row = true;
      EXPECT_EQ(line, "  verdict                                        PASS             PASS             PASS");
    }
  }
  EXPECT_TRUE(verdict_row) << out;
  EXPECT_NE(out.find("Motor selection: PASS"), std::string::npos) << out;
  // The knee row: peak |tau| of a few N m (the paper reports ~4.2 N m for its swing).
  for (const std::string& line : lines) {
    if (line.rfind("  knee ", 0) == 0 && line.find("DCX") == std::string::npos) {
      std::istringstream in(line.substr(6));
      double peak = 0.0;
      in >> peak;
      EXPECT_GT(peak, 1.0);
      EXPECT_LT(peak, 20.0);
    }
  }
  // Without --csv/--plot nothing is written: the test directory holds only the captured output.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 2);
}

TEST_F(PlantCommand, HipScenarioRunsAndDiffersFromTheFixedSocket) {
  const std::string fixed = path("fixed.csv"), moving = path("moving.csv");
  ASSERT_EQ(legbench("plant scenarios/seed_swing.yaml --csv " + shell_quote(fixed)).exit_code, 0);
  const CliRun run = legbench("plant scenarios/seed_swing_hip.yaml --csv " + shell_quote(moving));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("Hip: prescribed."), std::string::npos) << run.out;
  const std::vector<std::string> a = lines_of(read_file(fixed)), b = lines_of(read_file(moving));
  ASSERT_EQ(a.size(), b.size());
  // Same joint motion, different torques (the base accelerates and rotates).
  const std::vector<double> ra = numbers_of(a[1 + 300]), rb = numbers_of(b[1 + 300]);
  EXPECT_DOUBLE_EQ(ra[1], rb[1]);
  EXPECT_GT(std::abs(ra[10] - rb[10]), 1e-3);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(rb[10 + j], rb[13 + j], 1e-9);
    EXPECT_NEAR(rb[10 + j], rb[16 + j], 1e-9);
  }
}

TEST_F(PlantCommand, PlotProducesAPng) {
  if (!has_gnuplot()) GTEST_SKIP() << "gnuplot is not installed (apt-get install gnuplot-nox): --plot not tested";
  const std::string png = path("figs/seed_swing.png");
  const CliRun run = legbench("plant scenarios/seed_swing.yaml --plot " + shell_quote(png));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string bytes = read_file(png);
  ASSERT_GE(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_GT(bytes.size(), 10000u);
  EXPECT_NE(run.err.find("wrote " + png), std::string::npos) << run.err;
  EXPECT_EQ(std::distance(fs::directory_iterator(fs::path(png).parent_path()), fs::directory_iterator()), 1);
}

TEST_F(PlantCommand, PlotWithoutGnuplotIsAClearErrorAndWritesNothing) {
  const std::string csv = path("x.csv"), png = path("x.png");
  const CliRun run = legbench("plant scenarios/seed_swing.yaml --csv " + shell_quote(csv) + " --plot " + shell_quote(png),
                           "PATH=/nonexistent");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--plot needs gnuplot, which is not on PATH: install it (apt-get install gnuplot-nox)"),
            std::string::npos)
      << run.err;
  EXPECT_FALSE(fs::exists(csv));
  EXPECT_FALSE(fs::exists(png));
}

struct BadRun {
  const char* file;
  const char* message;
};

class PlantCommandBadScenario : public PlantCommand, public ::testing::WithParamInterface<BadRun> {};

TEST_P(PlantCommandBadScenario, ExitsWithCode2AndTheMessageAndWritesNoCsv) {
  const std::string csv = path("never.csv"), png = path("never.png");
  const CliRun run = legbench(std::string("plant ") + GetParam().file + " --csv " + shell_quote(csv) + " --plot " +
                           shell_quote(png));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, std::string(GetParam().message) + "\n");
  EXPECT_TRUE(run.out.empty()) << run.out;
  EXPECT_FALSE(fs::exists(csv));
  EXPECT_FALSE(fs::exists(png));
}

INSTANTIATE_TEST_SUITE_P(
    Binary, PlantCommandBadScenario,
    ::testing::Values(
        BadRun{"tests/data/scenarios/times_not_increasing.yaml",
               "tests/data/scenarios/times_not_increasing.yaml:14:10: trajectory.joints.knee: times must increase "
               "(1.25 after 1.3)"},
        BadRun{"tests/data/scenarios/unknown_key.yaml",
               "tests/data/scenarios/unknown_key.yaml:5:3: trajectory.jionts: unknown key 'jionts' (did you mean "
               "'joints'?)"},
        BadRun{"tests/data/scenarios/bad_syntax.yaml",
               "tests/data/scenarios/bad_syntax.yaml:6:5: (syntax): invalid YAML: end of sequence flow not found"},
        BadRun{"tests/data/scenarios/out_of_range.yaml",
               "tests/data/scenarios/out_of_range.yaml:5:31: trajectory.joints.knee: angle 130 deg at t = 1.25 is "
               "outside the knee's range -5 .. 120 deg"},
        BadRun{"tests/data/scenarios/no_such_file.yaml",
               "tests/data/scenarios/no_such_file.yaml: cannot open: No such file or directory"}),
    [](const ::testing::TestParamInfo<BadRun>& info) {
      std::string name = fs::path(info.param.file).stem().string();
      return name;
    });

TEST_F(PlantCommand, BadDriveFileExitsWithCode2) {
  const std::string drives = path("drives.yaml");
  std::ofstream(drives) << "motors: {}\n";
  const std::string csv = path("never.csv");
  const CliRun run = legbench("plant scenarios/seed_swing.yaml --drives " + shell_quote(drives) + " --csv " + shell_quote(csv));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, drives + ":1:1: gearheads: missing required key\n");
  EXPECT_FALSE(fs::exists(csv));
}

TEST_F(PlantCommand, DriveFileOptionReadsThatFile) {
  const std::string drives = path("drives.yaml");
  std::ofstream(drives) << read_file(fs::path(LEGBENCH_SOURCE_DIR) / "plant/params/drives.yaml");
  const CliRun run = legbench("plant scenarios/seed_swing.yaml --drives " + shell_quote(drives));
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("Drives from " + drives + " ("), std::string::npos) << run.out;
}

TEST_F(PlantCommand, UnknownFlagIsExit2) {
  const CliRun run = legbench("plant scenarios/seed_swing.yaml --bogus");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--bogus"), std::string::npos) << run.err;
}

TEST_F(PlantCommand, MissingScenarioArgumentIsExit2) {
  const CliRun run = legbench("plant");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("scenario"), std::string::npos) << run.err;
}

TEST_F(PlantCommand, HelpHasWorkedExamples) {
  const CliRun run = legbench("plant --help");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_NE(run.out.find("Examples:"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("legbench plant scenarios/seed_swing.yaml --csv out/seed_swing.csv --plot "
                         "out/seed_swing.png"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("--drives"), std::string::npos) << run.out;
}

TEST(PlantPlotScript, UsesTheCsvColumnsAndQuotesPaths) {
  const std::string script = legbench::bench::plant_plot_script("/tmp/it's.csv", "/tmp/out.png", "t");
  EXPECT_NE(script.find("data = '/tmp/it''s.csv'"), std::string::npos) << script;
  EXPECT_NE(script.find("set output '/tmp/out.png'"), std::string::npos);
  EXPECT_NE(script.find("using 21:20"), std::string::npos);  // toe_y : toe_x
  EXPECT_NE(script.find("title 'Simbody'"), std::string::npos);
}

}  // namespace
