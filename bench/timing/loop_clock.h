#pragma once
// The clock that paces the bench loop, behind one interface so that the loop runs the same code in
// both modes of architecture.md ("Two clocks") without knowing which it was given:
//   - RealTimeClock (realtime_clock.h): sleeps to absolute period boundaries on CLOCK_MONOTONIC
//     and measures how late it woke and whether the previous cycle overran;
//   - LockstepClock (lockstep_clock.h): virtual time, one period per cycle, no sleeping, for CI and
//     what-if runs that must be deterministic and as fast as the CPU allows.
//
// The loop's shape with either clock:
//   for (;;) {
//     const CycleTiming timing = clock.wait_next_cycle();
//     stats.record(timing);            // cycle_stats.h
//     ... SYNC, read TPDOs, control, write RPDOs ...
//   }
//
// Cycle k is due at origin + k · period (its deadline). Cycle indices follow the period boundaries,
// not the number of calls: when a cycle overran by more than a whole period, the boundaries that
// passed meanwhile are skipped (counted in `missed_periods`) rather than run late in a burst, so
// that SYNC stays on its period grid and the cycle index times the period is still the run time.

#include <chrono>
#include <cstdint>

namespace legbench::timing {

// What wait_next_cycle() tells the loop about the cycle that begins now and the one that just ended.
struct CycleTiming {
  std::uint64_t cycle = 0;       // index of the cycle that begins now (0 for the first)
  std::int64_t deadline_ns = 0;  // when it was due: origin + cycle · period, on the clock's time base
  std::int64_t woke_ns = 0;      // when the loop got the CPU back (now_ns() on return)
  std::int64_t latency_ns = 0;   // woke − deadline: the scheduler's lateness, or the overrun's
  // The cycle that just ended was still running at the deadline of this one (its late wake-up plus
  // its compute ran past the next deadline), so there was no sleep and this cycle starts late by
  // latency_ns.
  bool overrun = false;
  // Period boundaries skipped entirely because the previous cycle ran past them too (cycle then
  // jumps by 1 + missed_periods); 0 unless overrun.
  std::uint64_t missed_periods = 0;
  // How long the cycle that just ended computed: from its woke_ns to this call. 0 for the first
  // cycle, and always 0 on the lockstep clock (virtual time does not pass while the loop computes).
  std::int64_t previous_compute_ns = 0;
};

class LoopClock {
 public:
  virtual ~LoopClock() = default;

  // The clock's time: CLOCK_MONOTONIC for the real-time clock, virtual time for lockstep.
  virtual std::int64_t now_ns() const = 0;
  virtual std::chrono::nanoseconds period() const = 0;
  // The index of the cycle the last wait_next_cycle() began (0 before the first).
  virtual std::uint64_t cycle() const = 0;
  // Overrun cycles so far.
  virtual std::uint64_t overruns() const = 0;
  // Ends the current cycle and returns when the next one is due. Allocates nothing.
  virtual CycleTiming wait_next_cycle() = 0;
};

}  // namespace legbench::timing
