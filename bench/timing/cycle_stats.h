#pragma once
// The loop's instrumentation: a histogram of wake-up latency and one of compute time, the overrun
// count and the overruns in a row (what the supervisor's "loop overruns -> safe stop" rule reads),
// and a summary in microseconds for the run report and the RunStatus topic (idl/legbench.idl:
// LatencyStats {p50_us, p99_us, p999_us, max_us}, overruns).
//
// Threads: record() and reset() belong to the loop thread and cost O(1) with no allocation and no
// lock. Any other thread (the DDS writer, the report) reads a summary with a CycleStatsReader,
// which owns the two histogram copies it needs (56 KiB, allocated once), so reading allocates
// nothing either and never blocks the loop (LatencyHistogram's seqlock).

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include <legbench/bench/timing/latency_histogram.h>
#include <legbench/bench/timing/loop_clock.h>

namespace legbench::timing {

// The figures of one histogram, as LatencyStats in idl/legbench.idl.
struct LatencySummary {
  double p50_us = 0;
  double p99_us = 0;
  double p999_us = 0;
  double max_us = 0;
};

struct CycleSummary {
  std::uint64_t cycles = 0;           // cycles recorded (wake-up latency samples)
  LatencySummary wakeup_latency;      // woke − deadline, every cycle (overrun cycles included:
                                      // their lateness is what the drives saw)
  LatencySummary compute_time;        // from wake to the next wait, every completed cycle
  std::uint64_t overruns = 0;         // cycles that ran past the next deadline
  std::uint64_t missed_periods = 0;   // period boundaries skipped by overruns
  std::uint64_t overruns_in_a_row = 0;          // the current streak
  std::uint64_t longest_overruns_in_a_row = 0;  // the longest streak of the run
};

LatencySummary summarize(const LatencySnapshot& histogram);

// One line for the run report, e.g. "5000 cycles; wake-up latency p50 12.1 us, p99 48.0 us,
// p99.9 71.5 us, max 95.2 us; compute p50 ... ; overruns 0 (longest streak 0, missed periods 0)".
std::string describe(const CycleSummary& summary);

class CycleStats {
 public:
  CycleStats() = default;
  CycleStats(const CycleStats&) = delete;
  CycleStats& operator=(const CycleStats&) = delete;

  // --- Loop thread only.
  // Records the cycle that begins (its latency) and the one that ended (its compute time, unless
  // this is the clock's cycle 0). Call once per wait_next_cycle().
  void record(const CycleTiming& timing) noexcept;
  void reset() noexcept;
  // The current streak: consecutive cycles that overran, up to the last recorded one.
  std::uint64_t overruns_in_a_row() const { return streak_.load(std::memory_order_relaxed); }

  // --- Any thread (relaxed single values; for consistent percentiles use a CycleStatsReader).
  std::uint64_t overruns() const { return overruns_.load(std::memory_order_relaxed); }
  std::uint64_t cycles() const { return wakeup_latency_.count(); }
  const LatencyHistogram& wakeup_latency() const { return wakeup_latency_; }
  const LatencyHistogram& compute_time() const { return compute_time_; }

 private:
  friend class CycleStatsReader;

  LatencyHistogram wakeup_latency_;
  LatencyHistogram compute_time_;
  // Written by the loop only (relaxed load + store), read by anyone.
  std::atomic<std::uint64_t> overruns_{0};
  std::atomic<std::uint64_t> missed_periods_{0};
  std::atomic<std::uint64_t> streak_{0};
  std::atomic<std::uint64_t> longest_streak_{0};
};

// The reading side, for one slow thread (make one per thread that reads).
class CycleStatsReader {
 public:
  CycleStatsReader();

  // Fills `out` from a consistent copy of each histogram; false (and `out` untouched) when the loop
  // was recording throughout every attempt, which only a loop that records continuously can cause.
  // The counters are read separately and may be one cycle newer than the histograms.
  bool read(const CycleStats& stats, CycleSummary& out);

  // The copies of the last successful read(), e.g. to merge several runs.
  const LatencySnapshot& wakeup_latency() const { return *wakeup_latency_; }
  const LatencySnapshot& compute_time() const { return *compute_time_; }

 private:
  std::unique_ptr<LatencySnapshot> wakeup_latency_;
  std::unique_ptr<LatencySnapshot> compute_time_;
};

}  // namespace legbench::timing
