// The bench loop's instrumentation and clock: what a histogram record costs the loop, what a
// reader's copy and a percentile cost the slow thread, and, as a measurement rather than a test,
// the real-time clock's wake-up latency on this machine: 2000 cycles at 1 ms, as the thread is,
// with the set-up but without SCHED_FIFO, and with SCHED_FIFO (counters p50_us, p99_us, p999_us,
// max_us, overruns). Run with
//   build/tests/legbench_benchmarks --benchmark_filter=Loop
// The wake-up figures depend on the kernel (PREEMPT_RT or not) and on the load of the machine at
// the time: write both down with them.

#include <benchmark/benchmark.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <array>
#include <cstdint>
#include <memory>
#include <random>
#include <thread>

#include <legbench/bench/timing/cycle_stats.h>
#include <legbench/bench/timing/latency_histogram.h>
#include <legbench/bench/timing/realtime_clock.h>
#include <legbench/bench/timing/realtime_setup.h>

namespace {

using legbench::timing::CycleStats;
using legbench::timing::CycleStatsReader;
using legbench::timing::CycleSummary;
using legbench::timing::CycleTiming;
using legbench::timing::LatencyHistogram;
using legbench::timing::LatencySnapshot;
using legbench::timing::RealTimeClock;
using legbench::timing::RealtimeOptions;

// Latency-like values (20 us +- 4 us, a tail to milliseconds), drawn once.
const std::array<std::int64_t, 4096>& sample_values() {
  static const auto values = [] {
    std::array<std::int64_t, 4096> v{};
    std::mt19937_64 random(1);
    std::lognormal_distribution<double> latency(std::log(20'000.0), 0.4);
    for (auto& x : v) x = static_cast<std::int64_t>(latency(random));
    return v;
  }();
  return values;
}

void BM_LoopHistogramRecord(benchmark::State& state) {
  auto histogram = std::make_unique<LatencyHistogram>();
  const auto& values = sample_values();
  std::size_t i = 0;
  for (auto _ : state) {
    histogram->record(values[i++ & (values.size() - 1)]);
  }
  benchmark::DoNotOptimize(histogram->count());
}
BENCHMARK(BM_LoopHistogramRecord);

void BM_LoopSnapshotRecord(benchmark::State& state) {
  auto histogram = std::make_unique<LatencySnapshot>();
  const auto& values = sample_values();
  std::size_t i = 0;
  for (auto _ : state) {
    histogram->record(values[i++ & (values.size() - 1)]);
    benchmark::ClobberMemory();
  }
  benchmark::DoNotOptimize(histogram->count());
}
BENCHMARK(BM_LoopSnapshotRecord);

void BM_LoopCycleStatsRecord(benchmark::State& state) {
  auto stats = std::make_unique<CycleStats>();
  const auto& values = sample_values();
  CycleTiming timing;
  for (auto _ : state) {
    timing.latency_ns = values[timing.cycle & (values.size() - 1)];
    timing.previous_compute_ns = values[(timing.cycle + 7) & (values.size() - 1)] * 10;
    stats->record(timing);
    ++timing.cycle;
  }
  benchmark::DoNotOptimize(stats->cycles());
}
BENCHMARK(BM_LoopCycleStatsRecord);

// The slow thread's copy of one histogram (no writer running: the uncontended cost).
void BM_LoopHistogramRead(benchmark::State& state) {
  auto histogram = std::make_unique<LatencyHistogram>();
  for (const auto v : sample_values()) histogram->record(v);
  auto copy = std::make_unique<LatencySnapshot>();
  for (auto _ : state) {
    benchmark::DoNotOptimize(histogram->read(*copy));
  }
}
BENCHMARK(BM_LoopHistogramRead);

// What the DDS thread pays per RunStatus: two copies and eight percentiles.
void BM_LoopCycleSummary(benchmark::State& state) {
  auto stats = std::make_unique<CycleStats>();
  CycleTiming timing;
  for (const auto v : sample_values()) {
    timing.latency_ns = v;
    timing.previous_compute_ns = 10 * v;
    stats->record(timing);
    ++timing.cycle;
  }
  CycleStatsReader reader;
  CycleSummary summary;
  for (auto _ : state) {
    benchmark::DoNotOptimize(reader.read(*stats, summary));
  }
}
BENCHMARK(BM_LoopCycleSummary);

// 2000 cycles at 1 ms on the real-time clock, in a thread of its own (the set-up ends with it).
// mode 0: the thread as it is (SCHED_OTHER, default 50 us timer slack); 1: apply_realtime_setup
// without SCHED_FIFO (mlockall, 256 KiB stack, 1 ns timer slack), what a bench without LimitRTPRIO
// gets; 2: the full set-up with SCHED_FIFO 80.
void BM_LoopRealTimeWakeup(benchmark::State& state) {
  const auto mode = state.range(0);
  constexpr int kCycles = 2000;
  for (auto _ : state) {
    CycleSummary summary;
    bool fifo_ok = false;
    std::thread loop([&] {
      if (mode > 0) {
        RealtimeOptions options;
        if (mode == 1) options.fifo_priority.reset();
        fifo_ok = legbench::timing::apply_realtime_setup(options).fifo_priority.ok;
      }
      RealTimeClock clock(std::chrono::milliseconds(1));
      auto stats = std::make_unique<CycleStats>();
      for (int k = 0; k < kCycles; ++k) stats->record(clock.wait_next_cycle());
      CycleStatsReader reader;
      reader.read(*stats, summary);
    });
    loop.join();
    ::munlockall();
    state.counters["p50_us"] = summary.wakeup_latency.p50_us;
    state.counters["p99_us"] = summary.wakeup_latency.p99_us;
    state.counters["p999_us"] = summary.wakeup_latency.p999_us;
    state.counters["max_us"] = summary.wakeup_latency.max_us;
    state.counters["overruns"] = static_cast<double>(summary.overruns);
    state.counters["fifo"] = fifo_ok ? 1 : 0;
  }
}
BENCHMARK(BM_LoopRealTimeWakeup)
    ->ArgName("mode")
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
