#pragma once
// cyclictest (rt-tests), the reference for wake-up latency on Linux, as `legbench bench latency`
// runs it after its own measurement: the same period, priority, memory locking, CPU and number of
// wake-ups, one thread, a histogram at 1 us resolution (-h) and only the summary at the end (-q).
// Its output is read back into the bench's own histogram (bench/timing/latency_histogram.h), so that
// both rows of the table come from the same percentile arithmetic.
//
// The -q -h output this reads (cyclictest 2.x), one bucket per microsecond, then the totals:
//   # Histogram
//   000033 000002          <- 2 wake-ups 33 us late (the latency truncated to whole us)
//   ...
//   # Total: 000001000
//   # Min Latencies: 00033
//   # Avg Latencies: 00046
//   # Max Latencies: 00382
//   # Histogram Overflows: 00000

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <legbench/bench/timing/latency_histogram.h>

namespace legbench::commands {

inline constexpr const char* kCyclictestProgram = "cyclictest";

struct CyclictestSettings {
  std::chrono::microseconds interval{2000};
  std::uint64_t loops = 0;          // wake-ups to measure (-l)
  int fifo_priority = 80;    // -p (cyclictest needs SCHED_FIFO: it refuses to run without the right)
  bool lock_memory = true;   // -m
  std::optional<int> cpu;    // -a
};

// The highest latency its histogram tracks (-h), in us: ten periods, at least 10 ms, at most
// 100 ms (it prints one line per microsecond). Wake-ups later than that count as overflows.
std::int64_t cyclictest_histogram_limit_us(std::chrono::microseconds interval);

// argv, starting with "cyclictest".
std::vector<std::string> cyclictest_arguments(const CyclictestSettings& settings);

struct CyclictestResult {
  // Every wake-up at its bucket's microsecond; the overflows at the reported max (never below
  // what they were), so that the max is exact. On the heap: the histogram has 28 KiB of buckets.
  std::unique_ptr<timing::LatencySnapshot> latency = std::make_unique<timing::LatencySnapshot>();
  std::uint64_t overflows = 0;
};

// Reads -q -h output; std::runtime_error when it holds no histogram (a cyclictest that failed).
CyclictestResult parse_cyclictest_output(std::string_view output);

}  // namespace legbench::commands
