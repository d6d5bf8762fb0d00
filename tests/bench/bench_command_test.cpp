// `legbench bench`, as the built binary: the manuals, bad options (exit 2), the latency table (the
// legbench row, and cyclictest's exactly when it is installed and may run) and the lockstep table
// with its temporary directory gone afterwards. Timing on a shared VM is noisy: the tests check the
// shape of the tables and the sample counts, never the latencies themselves.

#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <legbench/bench/commands/cyclictest_run.h>
#include "tests/support/background_process.h"
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace {

namespace fs = std::filesystem;
using legbench::test::CliRun;
using legbench::test::run_legbench;
using legbench::test::shell_quote;

constexpr double kPeriod_s = 0.002;  // the default --period-us: the bench's SYNC period

// A table row: the name, then `figures` numbers separated by spaces.
std::regex row_pattern(const std::string& name, int figures) {
  std::string pattern = "(^|\\n)" + name;
  for (int i = 0; i < figures; ++i) pattern += " +([0-9]+(\\.[0-9]+)?)";
  return std::regex(pattern + " *(\\n|$)");
}

// The numbers of the row `name`, or none when the output has no such row.
std::vector<double> row_figures(const std::string& out, const std::string& name, int figures) {
  std::smatch match;
  if (!std::regex_search(out, match, row_pattern(name, figures))) return {};
  std::vector<double> values;
  for (int i = 0; i < figures; ++i) values.push_back(std::stod(match[2 + 2 * i].str()));
  return values;
}

bool cyclictest_on_path() {
  const char* path = std::getenv("PATH");
  std::string directories = path == nullptr ? "" : path;
  for (std::size_t start = 0; start <= directories.size();) {
    const std::size_t colon = std::min(directories.find(':', start), directories.size());
    const fs::path candidate = fs::path(directories.substr(start, colon - start)) / "cyclictest";
    if (::access(candidate.c_str(), X_OK) == 0) return true;
    start = colon + 1;
  }
  return false;
}

class BenchCommand : public ::testing::Test {
 protected:
  legbench::test::TestDirectory dir_{"legbench_bench_"};
  CliRun legbench(const std::string& args, const std::string& env = "") { return run_legbench(args, dir_.dir(), env); }
};

TEST_F(BenchCommand, HelpIsTheManual) {
  const CliRun bench = legbench("bench --help");
  EXPECT_EQ(bench.exit_code, 0);
  for (const char* text : {"latency", "lockstep", "Examples:"}) EXPECT_NE(bench.out.find(text), std::string::npos) << text;
  const CliRun latency = legbench("bench latency --help");
  EXPECT_EQ(latency.exit_code, 0);
  for (const char* text : {"--duration", "--period-us", "--priority", "--cpu", "--quiet", "cyclictest", "Examples:",
                           "legbench bench latency", "Exit status"}) {
    EXPECT_NE(latency.out.find(text), std::string::npos) << text;
  }
  const CliRun lockstep = legbench("bench lockstep --help");
  EXPECT_EQ(lockstep.exit_code, 0);
  for (const char* text : {"--cycles", "--domain", "--no-dds", "scenarios/acceptance_gait.yaml", "Examples:", "Exit status"}) {
    EXPECT_NE(lockstep.out.find(text), std::string::npos) << text;
  }
}

TEST_F(BenchCommand, BadOptionsAreExit2) {
  EXPECT_EQ(legbench("bench").exit_code, 2);
  EXPECT_EQ(legbench("bench latency --duration 0").exit_code, 2);
  EXPECT_EQ(legbench("bench latency --priority 100").exit_code, 2);
  EXPECT_EQ(legbench("bench latency --frequency 5").exit_code, 2);
  EXPECT_EQ(legbench("bench lockstep /nonexistent/scenario.yaml").exit_code, 2);
}

TEST_F(BenchCommand, LatencyPrintsTheLegbenchRowAndCyclictestsExactlyWhenItIsInstalled) {
  const double duration_s = 1.0;
  const CliRun run = legbench("bench latency --duration 1 --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("machine: Linux "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("load average"), std::string::npos) << run.out;
  EXPECT_EQ(run.err.find(" samples "), std::string::npos) << "--quiet printed progress: " << run.err;

  // legbench p50 p99 p99.9 max samples
  const std::vector<double> legbench = row_figures(run.out, "legbench", 5);
  ASSERT_EQ(legbench.size(), 5u) << run.out;
  const double expected_samples = duration_s / kPeriod_s;
  EXPECT_NEAR(legbench[4], expected_samples, 0.5 * expected_samples) << run.out;

  const bool installed = cyclictest_on_path();
  const std::vector<double> cyclictest = row_figures(run.out, "cyclictest", 5);
  if (!installed) {
    EXPECT_TRUE(cyclictest.empty()) << run.out;
    EXPECT_NE(run.out.find("cyclictest (rt-tests) is not installed"), std::string::npos) << run.out;
  } else if (run.out.find("SCHED_FIFO refused") != std::string::npos) {
    // Without the right to SCHED_FIFO cyclictest refuses to run; the table says so instead.
    EXPECT_TRUE(cyclictest.empty()) << run.out;
    EXPECT_NE(run.out.find("cyclictest failed"), std::string::npos) << run.out;
  } else {
    ASSERT_EQ(cyclictest.size(), 5u) << run.out;
    EXPECT_NEAR(cyclictest[4], expected_samples, 0.5 * expected_samples) << run.out;
    EXPECT_NE(run.out.find("cyclictest command: cyclictest "), std::string::npos) << run.out;
  }
}

TEST_F(BenchCommand, WithoutCyclictestOnThePathTheTableSaysItIsNotInstalled) {
  // The binary is named by its full path, so an empty PATH hides only cyclictest.
  const CliRun run = legbench("bench latency --duration 0.2 --quiet", "PATH=" + shell_quote(dir_.path("empty-path")));
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_EQ(row_figures(run.out, "legbench", 5).size(), 5u) << run.out;
  EXPECT_TRUE(row_figures(run.out, "cyclictest", 5).empty()) << run.out;
  EXPECT_NE(run.out.find("cyclictest (rt-tests) is not installed"), std::string::npos) << run.out;
}

// The cells after `name` on the table row that starts with it (numbers, or "-" for none).
std::vector<std::string> row_cells(const std::string& out, const std::string& name) {
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    if (!line.starts_with(name + "  ")) continue;
    std::istringstream words(line.substr(name.size()));
    std::vector<std::string> cells;
    for (std::string word; words >> word;) cells.push_back(word);
    return cells;
  }
  return {};
}

TEST_F(BenchCommand, LockstepPrintsTheLoopAndTheWholeCommandAndRemovesItsTemporaryDirectory) {
  // A short TMPDIR of its own: the daemon's embedded bus puts its UNIX socket (at most 107
  // characters) there too, and the test directory's name is long.
  char pattern[] = "/tmp/lbt-XXXXXX";
  ASSERT_NE(::mkdtemp(pattern), nullptr);
  const fs::path temp = pattern;
  const std::string domain = std::to_string(legbench::test::process_test_domain());
  const CliRun run = legbench("bench lockstep scenarios/acceptance_gait.yaml --cycles 1 --domain " + domain,
                              "TMPDIR=" + shell_quote(temp.string()));
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("speed (x real time)"), std::string::npos) << run.out;
  // bus time, wall time, speed, CPU time, cycles, compute p50 p99 p99.9 max
  const std::vector<std::string> loop = row_cells(run.out, "loop");
  const std::vector<std::string> whole = row_cells(run.out, "whole command");
  ASSERT_EQ(loop.size(), 9u) << run.out;
  ASSERT_EQ(whole.size(), 9u) << run.out;
  EXPECT_EQ(loop[0], whole[0]) << "the same bus time";
  EXPECT_EQ(loop[4], whole[4]) << "the same cycles";
  EXPECT_EQ(loop[3], "-");
  EXPECT_EQ(whole[5], "-");
  // The loop is part of the process: never longer than it.
  EXPECT_LE(std::stod(loop[1]), std::stod(whole[1])) << run.out;
  EXPECT_GT(std::stod(whole[3]), 0.0) << run.out;
  EXPECT_NE(run.out.find("--lockstep --quiet --domain " + domain + " --cycles 1: "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("telemetry: DDS domain " + domain + ", a reader in this process matched"), std::string::npos)
      << run.out;
  EXPECT_TRUE(fs::is_empty(temp)) << "the run folder was left in " << temp;

  const CliRun quiet = legbench("bench lockstep scenarios/acceptance_gait.yaml --cycles 1 --no-dds",
                                "TMPDIR=" + shell_quote(temp.string()));
  ASSERT_EQ(quiet.exit_code, 0) << quiet.out << quiet.err;
  EXPECT_NE(quiet.out.find("--lockstep --quiet --no-dds --cycles 1: "), std::string::npos) << quiet.out;
  EXPECT_NE(quiet.out.find("telemetry: off (--no-dds)"), std::string::npos) << quiet.out;
  EXPECT_EQ(row_cells(quiet.out, "whole command").size(), 9u) << quiet.out;
  fs::remove_all(temp);
}

// The reading of cyclictest's -q -h output, on a shortened copy of real output (rt-tests 2.4).
TEST(BenchCommandCyclictest, ItsHistogramIsReadIntoTheLoopsHistogramWithTheOverflowsAtTheMax) {
  const std::string output =
      "# /dev/cpu_dma_latency set to 0us\n"
      "# Histogram\n"
      "000000 000000\n"
      "000033 000002\n"
      "000040 000005\n"
      "000382 000001\n"
      "# Total: 000000009\n"
      "# Min Latencies: 00033\n"
      "# Avg Latencies: 00046\n"
      "# Max Latencies: 25000\n"
      "# Histogram Overflows: 00001\n"
      "# Histogram Overflow at cycle number:\n"
      "# Thread 0: 00417\n";
  const legbench::commands::CyclictestResult result = legbench::commands::parse_cyclictest_output(output);
  EXPECT_EQ(result.latency->count(), 9u);
  EXPECT_EQ(result.overflows, 1u);
  EXPECT_EQ(result.latency->min_ns(), 33'000);
  EXPECT_EQ(result.latency->max_ns(), 25'000'000);
  // The 5th of 9 samples is at 40 us; the histogram answers within 1/128 above it.
  EXPECT_GE(result.latency->percentile_ns(50.0), 40'000);
  EXPECT_LE(result.latency->percentile_ns(50.0), 40'000 + 40'000 / 128);
  EXPECT_THROW(legbench::commands::parse_cyclictest_output("Unable to change scheduling policy!\n"), std::runtime_error);
}

TEST(BenchCommandCyclictest, ItIsAskedForWhatLegbenchWasAskedFor) {
  legbench::commands::CyclictestSettings settings;
  settings.interval = std::chrono::microseconds(2000);
  settings.loops = 500;
  settings.fifo_priority = 80;
  settings.cpu = 1;
  EXPECT_EQ(legbench::commands::cyclictest_arguments(settings),
            (std::vector<std::string>{"cyclictest", "-m", "-p", "80", "-i", "2000", "-l", "500", "-a", "1", "-q", "-h",
                                      "20000"}));
}

}  // namespace
