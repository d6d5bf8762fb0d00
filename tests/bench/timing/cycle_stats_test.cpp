// The loop's instrumentation: latency and compute time go into their histograms, overruns and their
// streaks are counted, the summary in microseconds matches the histograms' percentiles, a slow
// thread reads it while the loop records, and neither side allocates.

#include <legbench/bench/timing/cycle_stats.h>

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include <legbench/bench/timing/lockstep_clock.h>
#include <legbench/bench/timing/realtime_clock.h>
#include "tests/support/allocation_counter.h"

namespace legbench::timing {
namespace {

using namespace std::chrono_literals;

CycleTiming timing_of(std::uint64_t cycle, std::int64_t latency_ns, std::int64_t compute_ns, bool overrun = false,
                      std::uint64_t missed = 0) {
  CycleTiming timing;
  timing.cycle = cycle;
  timing.deadline_ns = static_cast<std::int64_t>(cycle) * 1'000'000;
  timing.woke_ns = timing.deadline_ns + latency_ns;
  timing.latency_ns = latency_ns;
  timing.previous_compute_ns = compute_ns;
  timing.overrun = overrun;
  timing.missed_periods = missed;
  return timing;
}

// Virtual time is never late: no latency, no overrun; the compute time is the host's wall time.
TEST(CycleStats, LockstepRunHasNoLatencyNorOverruns) {
  LockstepClock clock(2ms);
  CycleStats stats;
  for (int k = 0; k < 100; ++k) stats.record(clock.wait_next_cycle());
  CycleStatsReader reader;
  CycleSummary summary;
  ASSERT_TRUE(reader.read(stats, summary));
  EXPECT_EQ(summary.cycles, 100U);
  EXPECT_EQ(reader.compute_time().count(), 99U);  // cycle 0 has no predecessor
  EXPECT_EQ(summary.wakeup_latency.max_us, 0.0);
  EXPECT_GE(summary.compute_time.p999_us, 0.0);
  EXPECT_EQ(summary.overruns, 0U);
}

TEST(CycleStats, SummaryIsTheHistogramsPercentilesInMicroseconds) {
  CycleStats stats;
  LatencySnapshot latency, compute;
  for (std::uint64_t k = 0; k < 5000; ++k) {
    const auto latency_ns = static_cast<std::int64_t>(1'000 + (k * 7919) % 90'000);
    const auto compute_ns = static_cast<std::int64_t>(200'000 + (k * 104'729) % 300'000);
    stats.record(timing_of(k, latency_ns, compute_ns));
    latency.record(latency_ns);
    if (k > 0) compute.record(compute_ns);
  }
  CycleStatsReader reader;
  CycleSummary summary;
  ASSERT_TRUE(reader.read(stats, summary));
  EXPECT_EQ(summary.cycles, 5000U);
  EXPECT_DOUBLE_EQ(summary.wakeup_latency.p50_us, latency.percentile_ns(50) / 1000.0);
  EXPECT_DOUBLE_EQ(summary.wakeup_latency.p99_us, latency.percentile_ns(99) / 1000.0);
  EXPECT_DOUBLE_EQ(summary.wakeup_latency.p999_us, latency.percentile_ns(99.9) / 1000.0);
  EXPECT_DOUBLE_EQ(summary.wakeup_latency.max_us, latency.max_ns() / 1000.0);
  EXPECT_DOUBLE_EQ(summary.compute_time.p50_us, compute.percentile_ns(50) / 1000.0);
  EXPECT_DOUBLE_EQ(summary.compute_time.max_us, compute.max_ns() / 1000.0);
  // Sanity of the numbers themselves: latencies spread over 1..91 us.
  EXPECT_NEAR(summary.wakeup_latency.p50_us, 46.0, 1.0);
  EXPECT_LE(summary.wakeup_latency.max_us, 91.0);
  EXPECT_GE(summary.wakeup_latency.p99_us, 89.0);
}

TEST(CycleStats, OverrunsAndTheirStreaks) {
  CycleStats stats;
  // no, yes, yes, no, yes (missed 2), yes, yes, no, yes
  const bool pattern[] = {false, true, true, false, true, true, true, false, true};
  std::uint64_t cycle = 0;
  std::vector<std::uint64_t> streaks;
  for (const bool overrun : pattern) {
    const std::uint64_t missed = (cycle == 4) ? 2 : 0;
    stats.record(timing_of(cycle, overrun ? 400'000 : 10'000, overrun ? 1'400'000 : 300'000, overrun, missed));
    streaks.push_back(stats.overruns_in_a_row());
    cycle += 1 + missed;
  }
  EXPECT_EQ(streaks, (std::vector<std::uint64_t>{0, 1, 2, 0, 1, 2, 3, 0, 1}));
  EXPECT_EQ(stats.overruns(), 6U);
  CycleStatsReader reader;
  CycleSummary summary;
  ASSERT_TRUE(reader.read(stats, summary));
  EXPECT_EQ(summary.overruns, 6U);
  EXPECT_EQ(summary.missed_periods, 2U);
  EXPECT_EQ(summary.overruns_in_a_row, 1U);
  EXPECT_EQ(summary.longest_overruns_in_a_row, 3U);
  EXPECT_DOUBLE_EQ(summary.wakeup_latency.max_us, 400.0);
  EXPECT_DOUBLE_EQ(summary.compute_time.max_us, 1400.0);

  stats.reset();
  ASSERT_TRUE(reader.read(stats, summary));
  EXPECT_EQ(summary.cycles, 0U);
  EXPECT_EQ(summary.overruns, 0U);
  EXPECT_EQ(summary.longest_overruns_in_a_row, 0U);
  EXPECT_EQ(stats.overruns_in_a_row(), 0U);
}

TEST(CycleStats, DescribeSaysTheFigures) {
  CycleStats stats;
  stats.record(timing_of(0, 12'000, 0));
  stats.record(timing_of(1, 48'000, 250'000, true));
  CycleStatsReader reader;
  CycleSummary summary;
  ASSERT_TRUE(reader.read(stats, summary));
  EXPECT_EQ(describe(summary),
            "2 cycles; wake-up latency p50 12.0 us, p99 48.0 us, p99.9 48.0 us, max 48.0 us; compute p50 250.0 us, "
            "p99 250.0 us, p99.9 250.0 us, max 250.0 us; overruns 1 (longest streak 1, missed periods 0)");
}

TEST(CycleStats, RecordAndReadAllocateNothing) {
  CycleStats stats;
  CycleStatsReader reader;  // its copies are allocated here, once
  CycleSummary summary;
  bool read = false;
  std::uint64_t allocations = 0;
  {
    const test::AllocationWindow counter;
    for (std::uint64_t k = 0; k < 10'000; ++k) stats.record(timing_of(k, 5'000 + static_cast<std::int64_t>(k), 100'000, k % 97 == 0));
    read = reader.read(stats, summary);
    allocations = counter.count();
  }
  EXPECT_TRUE(read);
  EXPECT_EQ(allocations, 0U);
  EXPECT_EQ(summary.cycles, 10'000U);
}

// The DDS thread's view while the loop runs: summaries come out, with cycle counts that only grow.
TEST(CycleStats, ASlowThreadReadsWhileTheLoopRecords) {
  CycleStats stats;
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> reads{0};
  bool monotone = true;
  std::thread dds([&] {
    CycleStatsReader reader;
    CycleSummary summary;
    std::uint64_t last = 0;
    while (!done.load(std::memory_order_acquire)) {
      if (reader.read(stats, summary)) {
        monotone = monotone && summary.cycles >= last && summary.wakeup_latency.max_us <= 20.0;
        last = summary.cycles;
        reads.fetch_add(1, std::memory_order_relaxed);
      }
    }
  });
  LockstepClock clock(1ms);
  std::uint64_t cycles = 0;
  while (cycles < 100'000 || (reads.load(std::memory_order_relaxed) < 50 && cycles < 50'000'000)) {
    CycleTiming timing = clock.wait_next_cycle();
    timing.latency_ns = static_cast<std::int64_t>(cycles % 20'000);  // up to 20 us
    stats.record(timing);
    ++cycles;
  }
  done.store(true, std::memory_order_release);
  dds.join();
  EXPECT_TRUE(monotone);
  EXPECT_GE(reads.load(), 50U);
  EXPECT_EQ(stats.cycles(), cycles);
}

// The two together on the real clock, a few cycles: every cycle counted, the clock's overruns and
// the statistics' agree.
TEST(CycleStats, WithTheRealTimeClock) {
  RealTimeClock clock(500us);
  CycleStats stats;
  for (int k = 0; k < 20; ++k) stats.record(clock.wait_next_cycle());
  EXPECT_EQ(stats.cycles(), 20U);
  EXPECT_EQ(stats.overruns(), clock.overruns());
  EXPECT_EQ(stats.compute_time().count(), 19U);
}

}  // namespace
}  // namespace legbench::timing
