#pragma once
// The lockstep clock (architecture.md, "Two clocks"): virtual time that advances exactly one period
// per cycle and never sleeps, so a run is deterministic and as fast as the CPU allows. The emulator
// steps its physics one period per SYNC and answers before the next, so the loop only has to wait
// for frames, not for time. Nothing is ever late in virtual time: latency and overruns are always 0.
// The compute time is the host's: the wall time (CLOCK_MONOTONIC) from one return to the next call,
// which in lockstep includes the exchange with the emulated drives (what a cycle costs this machine).

#include <chrono>
#include <cstdint>

#include <legbench/bench/timing/loop_clock.h>

namespace legbench::timing {

class LockstepClock final : public LoopClock {
 public:
  // Cycle 0 is at `origin_ns` (virtual); now_ns() is origin_ns until the first wait. The period
  // must be positive (std::invalid_argument otherwise).
  explicit LockstepClock(std::chrono::nanoseconds period, std::int64_t origin_ns = 0);

  std::int64_t now_ns() const override { return now_ns_; }
  std::chrono::nanoseconds period() const override { return period_; }
  std::uint64_t cycle() const override { return cycle_; }
  std::uint64_t overruns() const override { return 0; }
  CycleTiming wait_next_cycle() override;

 private:
  std::chrono::nanoseconds period_;
  std::int64_t origin_ns_;
  std::int64_t now_ns_;
  std::uint64_t cycle_ = 0;
  bool started_ = false;
  std::int64_t returned_wall_ns_ = 0;  // CLOCK_MONOTONIC at the last return
};

}  // namespace legbench::timing
