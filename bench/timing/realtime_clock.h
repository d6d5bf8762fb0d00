#pragma once
// The real-time clock of the bench loop (architecture.md, "Two clocks"): sleeps with
// clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) to the next period boundary and measures how late
// it woke (wake-up latency = actual wake − deadline) and whether the cycle before overran.
//
// Why absolute: a relative sleep of "period minus what the cycle took" adds every wake-up latency
// and every rounding to the phase, so SYNC drifts; an absolute deadline on a fixed grid
// (origin + k · period) keeps the long-run rate exact and the error per cycle bounded by one
// latency. Why CLOCK_MONOTONIC: it never jumps when NTP or a user sets the wall clock.
//
// Overrun: the previous cycle was still computing when this cycle's deadline passed. The clock then
// does not sleep and starts the cycle at once, late; if whole periods passed meanwhile it skips
// their boundaries (missed_periods) instead of running them back to back, because a burst of
// SYNCs would arrive at the drives outside their sync window and load the bus for nothing.

#include <chrono>
#include <cstdint>

#include <legbench/bench/timing/loop_clock.h>

namespace legbench::timing {

class RealTimeClock final : public LoopClock {
 public:
  // The period must be positive (std::invalid_argument otherwise). The grid's origin is set by the
  // first wait_next_cycle(): one period after that call, so the first sleep is a whole period.
  explicit RealTimeClock(std::chrono::nanoseconds period);

  std::int64_t now_ns() const override;
  std::chrono::nanoseconds period() const override { return period_; }
  std::uint64_t cycle() const override { return cycle_; }
  std::uint64_t overruns() const override { return overruns_; }
  CycleTiming wait_next_cycle() override;

  // The deadline of cycle 0 on CLOCK_MONOTONIC; 0 before the first wait.
  std::int64_t origin_ns() const { return origin_ns_; }

 private:
  void sleep_until(std::int64_t deadline_ns) const;

  std::chrono::nanoseconds period_;
  std::int64_t origin_ns_ = 0;
  std::int64_t woke_ns_ = 0;  // when the current cycle began
  std::uint64_t cycle_ = 0;
  std::uint64_t overruns_ = 0;
  bool started_ = false;
};

}  // namespace legbench::timing
