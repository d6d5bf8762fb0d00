// `legbench run` in real time on the embedded emulator: a short run (one gait cycle, about 4 s) goes
// through every phase and passes every check that is about the leg — completion, following error,
// faults, the model check, motor duty, stance force, telemetry. Only correctness is asserted: the
// timing checks (wake-up latency p99.9, overruns, late TPDOs) judge this host, which may be a loaded
// VM, so they may fail without failing the test; and a host that stalls the emulated drives is their
// lateness, not a drive fault (host_timed_drives.h): no safe stop. ctest runs this executable alone
// (RUN_SERIAL), so that the other tests do not starve the emulated drives of CPU.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace {

namespace fs = std::filesystem;

// A CSV file as rows of cells, with its header; empty when it cannot be read.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t column(const std::string& name) const {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  }
};

Csv read_csv(const fs::path& path) {
  Csv csv;
  std::ifstream in(path);
  std::string line;
  const auto split = [](const std::string& text) {
    std::vector<std::string> cells;
    std::stringstream stream(text);
    for (std::string cell; std::getline(stream, cell, ',');) cells.push_back(cell);
    if (!text.empty() && text.back() == ',') cells.emplace_back();
    return cells;
  };
  if (std::getline(in, line)) csv.header = split(line);
  while (std::getline(in, line)) csv.rows.push_back(split(line));
  return csv;
}

// For a failed run, in the test's output (a CI log has nothing else): the knee's rows of the model
// check around its largest |reported - predicted|, with what the recording says of them.
void print_worst_knee_rows(const fs::path& run) {
  const Csv check = read_csv(run / "model_check.csv");
  const Csv samples = read_csv(run / "samples.csv");
  const std::size_t reported = check.column("knee_reported_Nm"), predicted = check.column("knee_predicted_Nm");
  if (reported >= check.header.size() || predicted >= check.header.size() || samples.rows.size() != check.rows.size()) {
    std::cout << "[ worst rows ] no model_check.csv to look at\n";
    return;
  }
  // As the check compares (model_check.h): the 11-row means, where every row of the window has a
  // prediction and no ground force.
  const std::size_t heel = samples.column("heel_force_y_N"), toe = samples.column("toe_force_y_N"),
                    known = samples.column("contact_known");
  const auto cell = [&](std::size_t k, std::size_t c) -> const std::string& {
    static const std::string none;
    return c < samples.rows[k].size() ? samples.rows[k][c] : none;
  };
  std::size_t worst = 0;
  double largest = -1.0;
  for (std::size_t k = 5; k + 5 < check.rows.size(); ++k) {
    double difference = 0.0;
    bool compared = true;
    for (std::size_t i = k - 5; i <= k + 5 && compared; ++i) {
      const auto& row = check.rows[i];
      compared = row.size() > predicted && !row[predicted].empty() && cell(i, known) == "1" && cell(i, heel) == "0" &&
                 cell(i, toe) == "0";
      if (compared) difference += (std::stod(row[reported]) - std::stod(row[predicted])) / 11.0;
    }
    if (compared && std::abs(difference) > largest) largest = std::abs(difference), worst = k;
  }
  if (largest < 0.0) {
    std::cout << "[ worst rows ] the model check compared no rows\n";
    return;
  }
  std::cout << "[ worst rows ] knee residual (11-row mean, swing) largest at row " << worst << ": " << largest << " N m\n";
  const std::vector<std::string> columns{"run_time_s", "phase", "measurement_age_cycles", "contact_known", "heel_force_y_N",
                                         "toe_force_y_N", "hip_x_m", "hip_y_m", "knee_actual_rad", "knee_torque_Nm"};
  for (std::size_t k = worst < 8 ? 0 : worst - 8; k < std::min(worst + 9, check.rows.size()); ++k) {
    std::cout << "[ worst rows ]";
    for (const std::string& name : columns) {
      const std::size_t c = samples.column(name);
      std::cout << ' ' << name << '=' << (c < samples.rows[k].size() ? samples.rows[k][c] : "?");
    }
    std::cout << " predicted=" << (predicted < check.rows[k].size() ? check.rows[k][predicted] : "?") << '\n';
  }
}

// On a failure (an ASSERT's return included), the run folder outlives the test directory,
// for the failure to be looked into: build/tests/realtime_failed_runs/<run folder>; the model check's
// worst knee rows are printed.
struct KeepFailedRuns {
  fs::path runs;
  ~KeepFailedRuns() {
    if (!::testing::Test::HasFailure() || !fs::is_directory(runs)) return;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(runs, ec)) {
      const fs::path kept = fs::current_path(ec) / "realtime_failed_runs" / entry.path().filename();
      fs::create_directories(kept.parent_path(), ec);
      fs::copy(entry.path(), kept, fs::copy_options::recursive | fs::copy_options::overwrite_existing, ec);
      std::cout << "the failed run's folder is kept in " << kept.string() << (ec ? " (copy failed: " + ec.message() + ")" : "")
                << "\n";
      try {
        print_worst_knee_rows(entry.path());
      } catch (const std::exception& e) {  // a malformed cell: the folder is kept all the same
        std::cout << "[ worst rows ] " << e.what() << "\n";
      }
    }
  }
};

TEST(RealTimeRun, AShortRunOnTheEmbeddedEmulatorIsCorrect) {
  const legbench::test::TestDirectory dir("legbench_realtime_");
  const KeepFailedRuns keep{dir.dir() / "runs"};  // destroyed before dir
  const legbench::test::CliRun run = legbench::test::run_legbench(
      "run scenarios/acceptance_gait.yaml --cycles 1 --no-dds --quiet --out " + legbench::test::shell_quote((dir.dir() / "runs").string()),
      dir.dir());
  ASSERT_TRUE(run.exit_code == 0 || run.exit_code == 1) << "exit " << run.exit_code << "\n" << run.out << run.err;
  fs::path folder;
  for (const auto& entry : fs::directory_iterator(dir.dir() / "runs")) folder = entry.path();
  ASSERT_FALSE(folder.empty()) << "no run folder";
  std::ifstream in(folder / "summary.json");
  const nlohmann::json report = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  ASSERT_FALSE(report.is_discarded()) << folder / "summary.json" << " is not JSON";
  EXPECT_EQ(report["mode"], "real-time");
  EXPECT_TRUE(report["stop"].is_null()) << report["stop"].dump();
  const std::set<std::string> timing_checks{"wakeup_latency_p999", "overruns", "late_tpdos"};
  int checked = 0;
  for (const auto& check : report["verdict"]["checks"]) {
    const std::string name = check["name"];
    if (timing_checks.count(name) != 0) {
      std::cout << "[ timing ] " << name << " " << check["measured"] << " (limit " << check["limit"] << ")\n";
      continue;
    }
    if (name == "telemetry_loss") {
      EXPECT_EQ(check["state"], "not_judged") << "--no-dds: no DDS writer, nothing to lose";
      continue;
    }
    EXPECT_TRUE(check["passed"].get<bool>()) << name << " measured " << check["measured"] << " limit " << check["limit"];
    ++checked;
  }
  EXPECT_GE(checked, 10);  // completion, following errors, model check, duty, stance, faults
}

}  // namespace
