#pragma once
// `legbench bench latency`: the wake-up latency of the bench loop's real-time clock
// (bench/timing/realtime_clock.h) on this machine, with the loop's own real-time set-up
// (realtime_setup.h) and instrumentation (cycle_stats.h), and then — never at the same time, so
// that neither disturbs the other — cyclictest's for the same period, priority and number of
// wake-ups, when rt-tests is installed. One table (stdout): p50, p99, p99.9, max and samples per row.

namespace legbench::commands {

struct LatencyBenchOptions {
  double duration_s = 10.0;
  int period_us = 2000;
  int priority = 80;  // SCHED_FIFO
  int cpu = -1;       // -1: no affinity
  bool quiet = false;  // no progress on stderr
};

// Measures and prints; the exit code (command.h): 0, or 3 when SIGINT/SIGTERM cut it short.
int run_latency_bench(const LatencyBenchOptions& options);

}  // namespace legbench::commands
