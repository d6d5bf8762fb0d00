// The real-time clock, for behaviour only (never a wall-clock duration): deadlines on a fixed grid
// that only moves forward, never a wake before the deadline (an absolute clock_nanosleep cannot
// wake early), an overrun counted and its missed periods skipped when the cycle burns the CPU past
// the next deadlines, compute time measured on the clock's own time base, no allocation.

#include <legbench/bench/timing/realtime_clock.h>

#include <gtest/gtest.h>

#include <stdexcept>

#include "tests/support/allocation_counter.h"

namespace legbench::timing {
namespace {

using namespace std::chrono_literals;

// Keeps the CPU busy until the clock reads at least `until_ns`: a cycle that computes too long.
void burn_until(const RealTimeClock& clock, std::int64_t until_ns) {
  while (clock.now_ns() < until_ns) {
  }
}

TEST(RealTimeClock, FirstDeadlineIsOnePeriodAfterTheCall) {
  RealTimeClock clock(1ms);
  const std::int64_t before = clock.now_ns();
  const CycleTiming first = clock.wait_next_cycle();
  EXPECT_EQ(first.cycle, 0U);
  EXPECT_GE(first.deadline_ns, before + 1'000'000);
  EXPECT_EQ(clock.origin_ns(), first.deadline_ns);
  EXPECT_GE(first.woke_ns, first.deadline_ns);
  EXPECT_EQ(first.latency_ns, first.woke_ns - first.deadline_ns);
  EXPECT_FALSE(first.overrun);
  EXPECT_EQ(first.previous_compute_ns, 0);
}

TEST(RealTimeClock, DeadlinesStayOnTheGridAndNeverWakeEarly) {
  constexpr std::int64_t kPeriodNs = 500'000;
  RealTimeClock clock{std::chrono::nanoseconds(kPeriodNs)};
  CycleTiming previous = clock.wait_next_cycle();
  for (int k = 0; k < 40; ++k) {
    const CycleTiming timing = clock.wait_next_cycle();
    // On the grid: deadline = origin + cycle · period, whatever the machine's load did.
    ASSERT_EQ(timing.deadline_ns, clock.origin_ns() + static_cast<std::int64_t>(timing.cycle) * kPeriodNs);
    // Forward only, by one period, or by more only when an overrun skipped boundaries.
    ASSERT_EQ(timing.cycle, previous.cycle + 1 + timing.missed_periods);
    ASSERT_GT(timing.deadline_ns, previous.deadline_ns);
    if (!timing.overrun) {
      ASSERT_EQ(timing.missed_periods, 0U);
    }
    ASSERT_GE(timing.latency_ns, 0);
    ASSERT_EQ(timing.latency_ns, timing.woke_ns - timing.deadline_ns);
    ASSERT_GE(timing.woke_ns, previous.woke_ns);
    ASSERT_GE(timing.previous_compute_ns, 0);
    ASSERT_EQ(clock.cycle(), timing.cycle);
    previous = timing;
  }
}

TEST(RealTimeClock, BurningPastTwoDeadlinesIsOneOverrunThatSkipsTheMissedPeriod) {
  constexpr std::int64_t kPeriodNs = 1'000'000;
  RealTimeClock clock{std::chrono::nanoseconds(kPeriodNs)};
  const CycleTiming start = clock.wait_next_cycle();
  const std::uint64_t overruns_before = clock.overruns();
  // The cycle computes for 2.5 periods: the next two deadlines pass while it runs.
  burn_until(clock, start.deadline_ns + 5 * kPeriodNs / 2);
  const CycleTiming late = clock.wait_next_cycle();
  EXPECT_TRUE(late.overrun);
  EXPECT_EQ(clock.overruns(), overruns_before + 1);
  EXPECT_GE(late.missed_periods, 1U);  // cycle start + 1 was never run
  EXPECT_EQ(late.cycle, start.cycle + 1 + late.missed_periods);
  // No sleep: it starts on the latest boundary that passed, less than one period ago.
  EXPECT_GE(late.latency_ns, 0);
  EXPECT_LT(late.latency_ns, kPeriodNs);
  EXPECT_GE(late.previous_compute_ns, 5 * kPeriodNs / 2 - (start.woke_ns - start.deadline_ns));
  EXPECT_EQ(late.deadline_ns, clock.origin_ns() + static_cast<std::int64_t>(late.cycle) * kPeriodNs);
}

TEST(RealTimeClock, BurningPastOneDeadlineIsAnOverrunWithoutSleep) {
  constexpr std::int64_t kPeriodNs = 1'000'000;
  RealTimeClock clock{std::chrono::nanoseconds(kPeriodNs)};
  const CycleTiming start = clock.wait_next_cycle();
  burn_until(clock, start.deadline_ns + 3 * kPeriodNs / 2);
  const CycleTiming late = clock.wait_next_cycle();
  EXPECT_TRUE(late.overrun);
  EXPECT_GE(late.cycle, start.cycle + 1);
  EXPECT_LT(late.latency_ns, kPeriodNs);
  EXPECT_GE(clock.overruns(), 1U);
}

TEST(RealTimeClock, ComputeTimeIsMeasuredOnTheClock) {
  constexpr std::int64_t kPeriodNs = 2'000'000;
  RealTimeClock clock{std::chrono::nanoseconds(kPeriodNs)};
  const CycleTiming start = clock.wait_next_cycle();
  burn_until(clock, start.woke_ns + 300'000);  // 0.3 ms of work in a 2 ms cycle
  const CycleTiming next = clock.wait_next_cycle();
  EXPECT_GE(next.previous_compute_ns, 300'000);
}

TEST(RealTimeClock, RefusesANonPositivePeriod) {
  EXPECT_THROW(RealTimeClock(0ns), std::invalid_argument);
  EXPECT_THROW(RealTimeClock(-5ms), std::invalid_argument);
}

TEST(RealTimeClock, WaitAllocatesNothing) {
  RealTimeClock clock(200us);
  std::uint64_t allocations = 0;
  {
    const test::AllocationWindow counter;
    for (int k = 0; k < 20; ++k) (void)clock.wait_next_cycle();
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0U);
}

}  // namespace
}  // namespace legbench::timing
