#include <legbench/bench/commands/bench_lockstep.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <legbench/bench/commands/child_process.h>
#include <legbench/bench/commands/command.h>
#include <legbench/bench/commands/machine_info.h>
#include <legbench/bench/commands/progress_line.h>
#include <legbench/bench/commands/stop_signals.h>
#include <legbench/bench/commands/temporary_directory.h>
#include <legbench/bench/commands/text_table.h>
#include <legbench/bench/config/config_error.h>
#include <legbench/bench/telemetry/dds_recorder.h>
#include <legbench/bench/timing/cycle_stats.h>
#include <legbench/bench/timing/latency_histogram.h>

namespace legbench::commands {

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// Also how often the reader takes what arrived (Cyclone keeps it in between: keep-all).
constexpr auto kProgressTick = 50ms;
// The run report (bench/report/run_report.h).
constexpr const char* kReportNames[] = {"summary.json"};
constexpr std::size_t kStderrTailLines = 20;
constexpr double kNanosecondsPerMicrosecond = 1000.0;

std::string read_text(const fs::path& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

// The last `lines` lines of a child's stderr, to show when it failed.
std::string last_lines(const std::string& text, std::size_t lines) {
  std::size_t start = text.size();
  if (start > 0 && text[start - 1] == '\n') --start;  // the last line's own newline
  for (std::size_t found = 0; start > 0; --start) {
    if (text[start - 1] == '\n' && ++found == lines) break;
  }
  return text.substr(start);
}

// The run folder is OUT/<run id>/, named by the daemon: found by looking, not by guessing the name.
fs::path find_run_report(const fs::path& out) {
  for (const char* name : kReportNames) {
    std::error_code error;
    for (auto it = fs::recursive_directory_iterator(out, error); !error && it != fs::recursive_directory_iterator();
         it.increment(error)) {
      if (it->is_regular_file() && it->path().filename() == name) return it->path();
    }
  }
  return {};
}

double number_at(const nlohmann::json& report, const std::string& pointer, const fs::path& file) {
  const nlohmann::json::json_pointer where(pointer);
  if (!report.contains(where) || !report.at(where).is_number()) {
    throw std::runtime_error(file.string() + ": no number at " + pointer);
  }
  return report.at(where).get<double>();
}

// Where the compute-time figures of the table come from.
struct ComputeTime {
  timing::LatencySummary figures;
  std::string source;
};

// The report's loop.compute_time: in lockstep the host's wall time per cycle, the exchange with the
// emulated drives included (bench/timing/lockstep_clock.h).
ComputeTime compute_time_of(const nlohmann::json& report, const fs::path& report_path) {
  const std::string compute = "/loop/compute_time/";
  ComputeTime time;
  time.figures.p50_us = number_at(report, compute + "p50_us", report_path);
  time.figures.p99_us = number_at(report, compute + "p99_us", report_path);
  time.figures.p999_us = number_at(report, compute + "p999_us", report_path);
  time.figures.max_us = number_at(report, compute + "max_us", report_path);
  time.source = report_path.filename().string() + " loop.compute_time";
  return time;
}

}  // namespace

int run_lockstep_bench(const LockstepBenchOptions& options) {
  StopSignals signals;
  std::error_code error;
  if (!fs::is_regular_file(options.scenario, error)) {
    throw config::ConfigError(options.scenario + ": no such scenario file (" + fs::current_path(error).string() +
                              " is the current directory; run from the repository root or name the scenario)");
  }
  const MachineInfo machine = read_machine_info();
  const TemporaryDirectory out("legbench-bench-lockstep-");
  // This very binary, whatever the PATH or the directory it was started from.
  const fs::path self = fs::read_symlink("/proc/self/exe");
  std::vector<std::string> argv = {self.string(), "run", options.scenario, "--lockstep", "--quiet"};
  if (options.dds) {
    argv.insert(argv.end(), {"--domain", std::to_string(options.domain)});
  } else {
    argv.push_back("--no-dds");
  }
  if (options.cycles > 0) argv.insert(argv.end(), {"--cycles", std::to_string(options.cycles)});
  std::string command_line = "legbench";
  for (std::size_t i = 1; i < argv.size(); ++i) command_line += " " + argv[i];
  argv.insert(argv.end(), {"--out", out.path().string()});
  // The reader first, so that it is there when the daemon's writers appear: a dashboard on the domain.
  std::unique_ptr<telemetry::DdsRecorder> reader;
  if (options.dds) reader = std::make_unique<telemetry::DdsRecorder>(telemetry::DdsRecorderOptions{
                       .domain_id = static_cast<std::uint32_t>(options.domain), .run_id = ""});
  std::size_t writers_matched = 0;
  const auto take = [&] {
    if (!reader) return;
    reader->poll();
    writers_matched = std::max(writers_matched, reader->matched_writers(telemetry::Topic::joint_state));
  };
  const fs::path daemon_stdout = out.path() / "daemon-stdout.txt";
  const fs::path daemon_stderr = out.path() / "daemon-stderr.txt";

  ChildExit exit;
  {
    ProgressLine progress(false);
    ChildProcess daemon(argv, daemon_stdout, daemon_stderr);
    exit = daemon.wait(signals, std::chrono::duration_cast<std::chrono::milliseconds>(kProgressTick), [&](double elapsed_s) {
      take();
      char status[128];
      std::snprintf(status, sizeof status, "legbench run --lockstep  %6.1f s", elapsed_s);
      progress.update(status);
    });
  }
  take();
  if (exit.stop_signal != 0) {
    std::fprintf(stderr, "legbench bench lockstep: stopped by %s; the daemon was stopped too\n",
                 signal_name(exit.stop_signal).c_str());
    return kExitSafeStop;
  }
  if (exit.exit_code == kExitBadInput) {
    std::fprintf(stderr, "legbench bench lockstep: `%s` refused its input:\n%s", command_line.c_str(),
                 last_lines(read_text(daemon_stderr), kStderrTailLines).c_str());
    return kExitBadInput;
  }
  const fs::path report_path = find_run_report(out.path());
  if (report_path.empty()) {
    const std::string ending =
        exit.end_signal != 0 ? "killed by " + signal_name(exit.end_signal) : "exit " + std::to_string(exit.exit_code);
    std::fprintf(stderr, "legbench bench lockstep: `%s` ended (%s) without a summary.json; its stderr:\n%s",
                 command_line.c_str(), ending.c_str(), last_lines(read_text(daemon_stderr), kStderrTailLines).c_str());
    return kExitSafeStop;
  }

  const nlohmann::json report = nlohmann::json::parse(read_text(report_path));
  const double bus_time_s = number_at(report, "/run_time_s", report_path);
  const double wall_s = number_at(report, "/wall_s", report_path);
  const double cycles = number_at(report, "/cycles", report_path);
  const ComputeTime compute = compute_time_of(report, report_path);
  const auto speed = [&](double wall) { return wall > 0 ? fixed(bus_time_s / wall, 2) : std::string("inf"); };
  TextTable table({"part", "bus time (s)", "wall time (s)", "speed (x real time)", "CPU time (s)", "cycles",
                   "compute p50 (us)", "p99 (us)", "p99.9 (us)", "max (us)"});
  table.add_row({"loop", fixed(bus_time_s, 3), fixed(wall_s, 3), speed(wall_s), "-", fixed(cycles, 0),
                 fixed(compute.figures.p50_us, 1), fixed(compute.figures.p99_us, 1), fixed(compute.figures.p999_us, 1),
                 fixed(compute.figures.max_us, 1)});
  table.add_row({"whole command", fixed(bus_time_s, 3), fixed(exit.wall_s, 3), speed(exit.wall_s), fixed(exit.cpu_s, 3),
                 fixed(cycles, 0), "-", "-", "-", "-"});

  const bool passed = report.value("/verdict/passed"_json_pointer, false);
  std::string text = describe(machine) + "\n";
  text += "scenario: " + report.value("/scenario/name"_json_pointer, options.scenario) + "\n";
  text += "daemon: " + command_line + ": " + (passed ? "PASS" : "FAIL");
  if (report.contains("/stop/reason"_json_pointer)) {
    text += ", stopped: " + report.value("/stop/reason"_json_pointer, std::string()) + " (" +
            report.value("/stop/detail"_json_pointer, std::string()) + ")";
  }
  text += "\n\n" + table.render();
  text += "loop: from the daemon's start of the loop to its end (" + report_path.filename().string() +
          " wall_s); whole command: the process from start to exit, the run folder complete; CPU time: its user + "
          "system time and its children's (gnuplot)\n";
  text += "compute time: " + compute.source + "\n";
  if (reader) {
    const std::string run_id = report.value("/run_id"_json_pointer, std::string());
    const auto received = std::count_if(reader->joint_states().begin(), reader->joint_states().end(),
                                        [&](const auto& sample) { return sample.run_id == run_id; });
    text += "telemetry: DDS domain " + std::to_string(options.domain) + ", a reader in this process matched " +
            std::to_string(writers_matched) + " JointState writer(s) and received " + std::to_string(received) +
            " JointStates of the run\n";
  } else {
    text += "telemetry: off (--no-dds)\n";
  }
  std::fputs(text.c_str(), stdout);
  return exit.exit_code == kExitSafeStop ? kExitSafeStop : kExitOk;
}

}  // namespace legbench::commands
