// The run's figures drawn side by side, one gnuplot per figure (start_run_figures): the same PNGs, byte
// for byte, as figures.gp drawn by one gnuplot (the script kept for redrawing by hand), and a gnuplot
// that fails is an error once every one of them has ended.

#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <legbench/bench/report/gnuplot.h>
#include <legbench/bench/report/run_figures.h>
#include "tests/support/test_directory.h"

namespace {

namespace fs = std::filesystem;
using legbench::test::read_file;
using legbench::test::TestDirectory;

constexpr const char* kJoints[] = {"knee", "ankle_pf", "ankle_ie"};

// A short run's samples.csv and model_check.csv with every column the figures read.
void write_run_files(const TestDirectory& dir) {
  std::string samples = "run_time_s";
  std::string model = "run_time_s";
  for (const char* j : kJoints) {
    samples += fmt::format(",{0}_target_rad,{0}_actual_rad,{0}_feedforward_Nm,{0}_torque_Nm", j);
    model += fmt::format(",{}_predicted_Nm", j);
  }
  samples += ",heel_force_y_N,toe_force_y_N,wakeup_latency_us,compute_us\n";
  model += "\n";
  for (int i = 0; i < 400; ++i) {
    const double t = 0.002 * i;
    samples += fmt::format("{}", t);
    model += fmt::format("{}", t);
    for (int j = 0; j < 3; ++j) {
      samples += fmt::format(",{},{},{},{}", std::sin(t + j), std::sin(t + j) + 0.01, 2 * std::cos(t * j), 2 * std::cos(t * j) + 0.1);
      model += fmt::format(",{}", 2 * std::cos(t * j) + 0.05);
    }
    samples += fmt::format(",{},{},{},{}\n", 300 * std::fabs(std::sin(t)), 200 * std::fabs(std::cos(t)), i % 37, 150 + i % 53);
    model += "\n";
  }
  dir.write("samples.csv", samples);
  dir.write("model_check.csv", model);
}

const legbench::bench::FigureOptions kOptions{.contact = true, .model_check = true, .title = "run-1"};

TEST(RunFigures, DrawnSideBySideTheyAreThePngsFiguresGpDraws) {
  const auto gnuplot = legbench::bench::find_gnuplot();
  if (!gnuplot) GTEST_SKIP() << "gnuplot is not installed";
  TestDirectory dir("run_figures_");
  write_run_files(dir);
  const auto figures = legbench::bench::start_run_figures(*gnuplot, dir.dir(), kOptions).wait();
  ASSERT_EQ(figures.size(), 4u);
  std::vector<std::string> side_by_side;
  for (const auto& figure : figures) {
    side_by_side.push_back(read_file(dir.dir() / figure.file));
    fs::remove(dir.dir() / figure.file);
  }
  legbench::bench::run_gnuplot(*gnuplot, read_file(dir.dir() / "figures.gp"), dir.dir());
  for (std::size_t i = 0; i < figures.size(); ++i) {
    const std::string one_script = read_file(dir.dir() / figures[i].file);
    EXPECT_FALSE(one_script.empty()) << figures[i].file;
    EXPECT_TRUE(one_script == side_by_side[i]) << figures[i].file << " differs from figures.gp's";
  }
}

TEST(RunFigures, AGnuplotThatFailsIsAnErrorAndNoFigure) {
  TestDirectory dir("run_figures_");
  write_run_files(dir);
  const std::string failing = dir.write("gnuplot", "#!/bin/sh\ncat > /dev/null\nexit 3\n");
  ::chmod(failing.c_str(), 0755);
  auto drawing = legbench::bench::start_run_figures(failing, dir.dir(), kOptions);
  try {
    drawing.wait();
    ADD_FAILURE() << "a failing gnuplot was not an error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("exit status 3"), std::string::npos) << error.what();
  }
  EXPECT_FALSE(fs::exists(dir.dir() / "joints.png"));
}

}  // namespace
