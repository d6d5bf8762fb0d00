#include <legbench/bench/commands/bench_latency.h>

#include <poll.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>

#include <legbench/bench/commands/child_process.h>
#include <legbench/bench/commands/command.h>
#include <legbench/bench/commands/cyclictest_run.h>
#include <legbench/bench/commands/machine_info.h>
#include <legbench/bench/commands/progress_line.h>
#include <legbench/bench/commands/stop_signals.h>
#include <legbench/bench/commands/temporary_directory.h>
#include <legbench/bench/commands/text_table.h>
#include <legbench/bench/timing/cycle_stats.h>
#include <legbench/bench/timing/realtime_clock.h>
#include <legbench/bench/timing/realtime_setup.h>

namespace legbench::commands {

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

constexpr auto kProgressTick = 500ms;
constexpr double kMicrosecondsPerSecond = 1e6;

// The legbench row's measurement: a thread of its own, so that SCHED_FIFO, the affinity and the
// timer slack apply to it alone (apply_realtime_setup() works on the calling thread) and the main
// thread stays free to report progress and watch for signals at normal priority.
class ClockMeasurement {
 public:
  ClockMeasurement(const timing::RealtimeOptions& realtime, std::chrono::nanoseconds period, std::uint64_t cycles)
      : thread_([this, realtime, period, cycles] { run(realtime, period, cycles); }) {}
  ~ClockMeasurement() {
    request_stop();
    join();
  }
  ClockMeasurement(const ClockMeasurement&) = delete;
  ClockMeasurement& operator=(const ClockMeasurement&) = delete;

  // What the real-time set-up achieved; waits until the thread has applied it.
  const timing::RealtimeReport& realtime_report() const {
    set_up_.wait(false);
    return realtime_;
  }
  const timing::CycleStats& stats() const { return stats_; }
  bool done() const { return done_.load(); }
  void request_stop() { stop_.store(true); }
  // Waits for the thread's end (the duration's last cycle, or the cycle after request_stop()).
  void join() {
    if (thread_.joinable()) thread_.join();
  }

 private:
  void run(const timing::RealtimeOptions& options, std::chrono::nanoseconds period, std::uint64_t cycles) {
    realtime_ = timing::apply_realtime_setup(options);
    set_up_.store(true);
    set_up_.notify_all();
    // The daemon's loop less its work: each cycle is a wake-up and nothing else, so every sample is
    // the scheduler's lateness alone.
    timing::RealTimeClock clock(period);
    while (!stop_.load(std::memory_order_relaxed)) {
      const timing::CycleTiming timing = clock.wait_next_cycle();
      stats_.record(timing);
      if (timing.cycle + 1 >= cycles) break;  // the grid's last period boundary of the duration
    }
    done_.store(true);
  }

  timing::RealtimeReport realtime_;
  timing::CycleStats stats_;
  std::atomic<bool> set_up_{false};
  std::atomic<bool> stop_{false};
  std::atomic<bool> done_{false};
  std::thread thread_;  // last: it starts when everything above exists
};

std::string join(const std::vector<std::string>& words) {
  std::string text;
  for (const std::string& word : words) text += (text.empty() ? "" : " ") + word;
  return text;
}

std::vector<std::string> latency_cells(const std::string& source, const timing::LatencySnapshot& latency) {
  const timing::LatencySummary s = timing::summarize(latency);
  return {source, fixed(s.p50_us, 1), fixed(s.p99_us, 1), fixed(s.p999_us, 1), fixed(s.max_us, 1),
          std::to_string(latency.count())};
}

std::string read_text(const fs::path& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

// The first few lines of a child's stderr on one line, e.g. cyclictest's reason for refusing.
std::string first_lines(const std::string& text) {
  constexpr int kLines = 3;
  std::string joined;
  std::istringstream lines(text);
  std::string line;
  for (int n = 0; n < kLines && std::getline(lines, line);) {
    if (line.empty()) continue;
    joined += (joined.empty() ? "" : " ") + line;
    ++n;
  }
  return joined.empty() ? "(nothing on stderr)" : joined;
}

// What the cyclictest row ended as: the figures, or why there are none.
struct CyclictestOutcome {
  std::optional<CyclictestResult> result;
  std::string command;  // as run
  std::string note;     // why there is no row, or what to know about it
  int stop_signal = 0;
};

CyclictestOutcome run_cyclictest(const fs::path& program, const CyclictestSettings& settings, double duration_s,
                                 StopSignals& signals, ProgressLine& progress) {
  CyclictestOutcome outcome;
  std::vector<std::string> argv = cyclictest_arguments(settings);
  outcome.command = join(argv);
  argv.front() = program.string();
  const TemporaryDirectory scratch("legbench-bench-cyclictest-");
  const fs::path out = scratch.path() / "stdout.txt";
  const fs::path err = scratch.path() / "stderr.txt";
  ChildExit exit;
  {
    ChildProcess child(argv, out, err);
    exit = child.wait(signals, std::chrono::duration_cast<std::chrono::milliseconds>(kProgressTick), [&](double elapsed_s) {
      char status[128];
      std::snprintf(status, sizeof status, "cyclictest  %6.1f/%.1f s", std::min(elapsed_s, duration_s), duration_s);
      progress.update(status);
    });
  }
  outcome.stop_signal = exit.stop_signal;
  if (exit.stop_signal != 0) return outcome;
  if (exit.exit_code != 0) {
    outcome.note = "cyclictest failed (" +
                   (exit.end_signal != 0 ? "killed by " + signal_name(exit.end_signal)
                                         : "exit " + std::to_string(exit.exit_code)) +
                   "): " + first_lines(read_text(err));
    return outcome;
  }
  try {
    outcome.result = parse_cyclictest_output(read_text(out));
    if (outcome.result->overflows > 0) {
      outcome.note = "cyclictest: " + std::to_string(outcome.result->overflows) + " wake-ups beyond its histogram (" +
                     std::to_string(cyclictest_histogram_limit_us(settings.interval)) +
                     " us), counted at its max";
    }
  } catch (const std::exception& error) {
    outcome.note = std::string(error.what()) + "; its stderr: " + first_lines(read_text(err));
  }
  return outcome;
}

}  // namespace

int run_latency_bench(const LatencyBenchOptions& options) {
  StopSignals signals;  // before the measurement thread, which inherits the blocked mask
  const MachineInfo machine = read_machine_info();
  const std::chrono::microseconds period(options.period_us);
  const auto cycles = static_cast<std::uint64_t>(
      std::max(1.0, std::round(options.duration_s * kMicrosecondsPerSecond / static_cast<double>(period.count()))));
  const double duration_s = static_cast<double>(cycles) * static_cast<double>(period.count()) / kMicrosecondsPerSecond;

  timing::RealtimeOptions realtime;
  realtime.fifo_priority = options.priority;
  if (options.cpu >= 0) realtime.cpus = {options.cpu};

  ProgressLine progress(options.quiet);
  timing::RealtimeReport report;
  timing::CycleStatsReader reader;
  timing::CycleSummary summary;
  int stop_signal = 0;
  {
    ClockMeasurement measurement(realtime, period, cycles);
    report = measurement.realtime_report();
    // One sentence per refused step, as the daemon says them; the measurement runs on regardless.
    for (const std::string& warning : report.warnings()) spdlog::warn("{}", warning);
    const auto start = std::chrono::steady_clock::now();
    while (!measurement.done()) {
      pollfd wait_for_signal{signals.fd(), POLLIN, 0};
      if (::poll(&wait_for_signal, 1, static_cast<int>(kProgressTick.count())) > 0) {
        stop_signal = signals.take();
        if (stop_signal != 0) break;
      }
      if (!reader.read(measurement.stats(), summary)) continue;
      const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      char status[160];
      std::snprintf(status, sizeof status, "legbench    %6.1f/%.1f s  %llu samples  p99 %.0f us  max %.0f us",
                    std::min(elapsed_s, duration_s), duration_s, static_cast<unsigned long long>(summary.cycles),
                    summary.wakeup_latency.p99_us, summary.wakeup_latency.max_us);
      progress.update(status);
    }
    if (stop_signal != 0) measurement.request_stop();
    measurement.join();
    // The thread has ended: this read cannot be torn, and its copies outlive the measurement.
    reader.read(measurement.stats(), summary);
  }
  if (stop_signal != 0) {
    progress.finish();
    std::fprintf(stderr, "legbench bench latency: stopped by %s before the end; no table\n", signal_name(stop_signal).c_str());
    return kExitSafeStop;
  }

  // cyclictest after legbench, never beside it: two real-time threads would disturb each other.
  // It is asked for what legbench asked for; where that was refused, it refuses to run (it needs
  // SCHED_FIFO) and says why.
  std::optional<CyclictestOutcome> cyclictest;
  const fs::path cyclictest_program = find_on_path(kCyclictestProgram);
  if (!cyclictest_program.empty()) {
    CyclictestSettings settings;
    settings.interval = period;
    settings.loops = cycles;
    settings.fifo_priority = options.priority;
    settings.lock_memory = realtime.lock_memory;
    if (options.cpu >= 0) settings.cpu = options.cpu;
    cyclictest = run_cyclictest(cyclictest_program, settings, duration_s, signals, progress);
    if (cyclictest->stop_signal != 0) {
      progress.finish();
      std::fprintf(stderr, "legbench bench latency: stopped by %s during cyclictest; no table\n",
                   signal_name(cyclictest->stop_signal).c_str());
      return kExitSafeStop;
    }
  }
  progress.finish();

  std::string text = describe(machine) + "\n" + report.summary() + "\n";
  if (cyclictest) text += "cyclictest command: " + cyclictest->command + "\n";
  const std::string policy = report.fifo_priority.ok ? "SCHED_FIFO " + std::to_string(options.priority) : "SCHED_OTHER";
  text += "\nwake-up latency, " + fixed(duration_s, 1) + " s at a period of " + std::to_string(period.count()) +
          " us, " + policy + "\n";
  TextTable table({"source", "p50 (us)", "p99 (us)", "p99.9 (us)", "max (us)", "samples"});
  table.add_row(latency_cells("legbench", reader.wakeup_latency()));
  if (cyclictest && cyclictest->result) table.add_row(latency_cells("cyclictest", *cyclictest->result->latency));
  text += table.render();
  if (summary.overruns > 0) {
    text += "legbench: " + std::to_string(summary.overruns) + " wake-ups later than a whole period (" +
            std::to_string(summary.missed_periods) + " period boundaries skipped, so fewer samples)\n";
  }
  if (!cyclictest) {
    text += "cyclictest (rt-tests) is not installed: `apt-get install rt-tests` adds its row for comparison\n";
  } else if (!cyclictest->note.empty()) {
    text += cyclictest->note + "\n";
  }
  std::fputs(text.c_str(), stdout);
  return kExitOk;
}

}  // namespace legbench::commands
