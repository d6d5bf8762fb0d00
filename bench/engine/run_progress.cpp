// RunProgress: see run_progress.h.

#include <legbench/bench/engine/run_progress.h>

#include <unistd.h>

#include <chrono>
#include <cstdio>

#include <legbench/bench/timing/cycle_stats.h>

namespace legbench::engine {

using namespace std::chrono_literals;

RunProgress::RunProgress(const bench::BenchLoop& loop, telemetry::TelemetryQueue* telemetry, std::string bench_name,
                         std::string scenario, bool print)
    : loop_(loop), telemetry_(telemetry), bench_(std::move(bench_name)), scenario_(std::move(scenario)), print_(print),
      tty_(isatty(STDERR_FILENO) == 1) {
  thread_ = std::thread([this] { run(); });
}

RunProgress::~RunProgress() {
  {
    const std::lock_guard lock(mutex_);
    done_ = true;
  }
  wake_.notify_all();  // at once: a lockstep run does not wait out the half second
  thread_.join();
  if (tty_ && print_ && printed_) std::fprintf(stderr, "\n");
}

void RunProgress::run() {
  const auto start = std::chrono::steady_clock::now();
  auto next_line = start;
  timing::CycleStatsReader reader;
  for (bool last = false; !last;) {
    {
      std::unique_lock lock(mutex_);
      // Woken at the end: one last RunStatus with the loop's final state (a run shorter than the
      // period still has one), then out.
      last = wake_.wait_for(lock, 500ms, [this] { return done_; });
    }
    timing::CycleSummary summary;
    const bool have = reader.read(loop_.cycle_stats(), summary);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double progress = loop_.progress();
    if (telemetry_ != nullptr) {
      telemetry::RunStatusSample status;
      status.bench = bench_;
      status.scenario = scenario_;
      status.phase = std::string(bench::to_string(loop_.phase()));
      status.progress = progress;
      status.cycle = static_cast<std::uint32_t>(loop_.cycle());
      status.cycles = static_cast<std::uint32_t>(loop_.planned_cycles());
      status.planned_gait_cycles = static_cast<std::uint32_t>(loop_.planned_gait_cycles());
      if (have) {
        status.wakeup_latency = {summary.wakeup_latency.p50_us, summary.wakeup_latency.p99_us,
                                 summary.wakeup_latency.p999_us, summary.wakeup_latency.max_us};
        status.compute_time = {summary.compute_time.p50_us, summary.compute_time.p99_us,
                               summary.compute_time.p999_us, summary.compute_time.max_us};
        status.overruns = summary.overruns;
      }
      telemetry_->post(status);
    }
    if (!print_ || last) continue;
    const auto now = std::chrono::steady_clock::now();
    if (!tty_ && now < next_line) continue;
    next_line = now + 5s;
    const double remaining = progress > 0.01 ? elapsed * (1.0 - progress) / progress : 0.0;
    char line[256];
    std::snprintf(line, sizeof line, "%-9s cycle %llu/%llu  %5.1f %%  elapsed %6.1f s  remaining %6.1f s  worst latency %.0f us",
                  std::string(bench::to_string(loop_.phase())).c_str(), static_cast<unsigned long long>(loop_.cycle()),
                  static_cast<unsigned long long>(loop_.planned_cycles()), 100.0 * progress, elapsed, remaining,
                  have ? summary.wakeup_latency.max_us : 0.0);
    if (tty_) {
      std::fprintf(stderr, "\r%s\033[K", line);
    } else {
      std::fprintf(stderr, "%s\n", line);
    }
    std::fflush(stderr);
    printed_ = true;
  }
}

}  // namespace legbench::engine
