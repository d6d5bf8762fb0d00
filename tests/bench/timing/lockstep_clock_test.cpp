// The lockstep clock, exactly: cycle k is at origin + k · period in virtual time, nothing is ever
// late, nothing sleeps, and the loop can use it through the LoopClock interface.

#include <legbench/bench/timing/lockstep_clock.h>

#include <gtest/gtest.h>

#include <stdexcept>

#include "tests/support/allocation_counter.h"

namespace legbench::timing {
namespace {

using namespace std::chrono_literals;

TEST(LockstepClock, FirstCycleIsAtTheOrigin) {
  LockstepClock clock(2ms, 5'000);
  EXPECT_EQ(clock.now_ns(), 5'000);
  EXPECT_EQ(clock.cycle(), 0U);
  const CycleTiming first = clock.wait_next_cycle();
  EXPECT_EQ(first.cycle, 0U);
  EXPECT_EQ(first.deadline_ns, 5'000);
  EXPECT_EQ(first.woke_ns, 5'000);
  EXPECT_EQ(first.latency_ns, 0);
  EXPECT_FALSE(first.overrun);
  EXPECT_EQ(first.previous_compute_ns, 0);
}

TEST(LockstepClock, AdvancesExactlyOnePeriodPerCycle) {
  LockstepClock clock(2ms);
  LoopClock& loop_clock = clock;  // as the loop sees it
  for (std::uint64_t k = 0; k < 1000; ++k) {
    const CycleTiming timing = loop_clock.wait_next_cycle();
    ASSERT_EQ(timing.cycle, k);
    ASSERT_EQ(timing.deadline_ns, static_cast<std::int64_t>(k) * 2'000'000);
    ASSERT_EQ(timing.woke_ns, timing.deadline_ns);
    ASSERT_EQ(timing.latency_ns, 0);
    ASSERT_FALSE(timing.overrun);
    ASSERT_EQ(timing.missed_periods, 0U);
    ASSERT_GE(timing.previous_compute_ns, 0);  // the host's wall time between the calls
    ASSERT_EQ(loop_clock.now_ns(), timing.deadline_ns);
    ASSERT_EQ(loop_clock.cycle(), k);
  }
  EXPECT_EQ(loop_clock.overruns(), 0U);
  EXPECT_EQ(loop_clock.period(), 2ms);
}

TEST(LockstepClock, OneKilohertzForAnHourHasNoRoundingDrift) {
  LockstepClock clock(1ms);
  CycleTiming timing;
  for (int k = 0; k <= 3'600'000; ++k) timing = clock.wait_next_cycle();
  EXPECT_EQ(timing.deadline_ns, 3'600'000'000'000);
}

TEST(LockstepClock, RefusesANonPositivePeriod) {
  EXPECT_THROW(LockstepClock(0ms), std::invalid_argument);
  EXPECT_THROW(LockstepClock(-1ms), std::invalid_argument);
}

TEST(LockstepClock, WaitAllocatesNothing) {
  LockstepClock clock(2ms);
  std::uint64_t allocations = 0;
  {
    const test::AllocationWindow counter;
    for (int k = 0; k < 1000; ++k) (void)clock.wait_next_cycle();
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0U);
}

}  // namespace
}  // namespace legbench::timing
