#pragma once
// BusClock: the clock the master's timers (SDO timeouts, heartbeat consumer and producer) run on, in
// nanoseconds. The master does not know which one it has; the bench loop holds one and hands it in.
//   - SteadyBusClock: real time, std::chrono::steady_clock (monotonic; never jumps with the wall
//     clock), counted from the clock's construction.
//   - LockstepBusClock: virtual time = SYNC count x SYNC period. It stands still between SYNCs and
//     the master advances it by one period each time it sends a SYNC (on_sync), so every timer of a
//     lockstep run is a whole number of cycles and two runs see the same times.
// A virtual interface rather than a template: one indirect call per timer check costs nothing next
// to a frame, and the loop can pick the clock at run time from the command line.

#include <chrono>
#include <cstdint>

namespace legbench::master {

class BusClock {
 public:
  BusClock() = default;
  BusClock(const BusClock&) = delete;
  BusClock& operator=(const BusClock&) = delete;
  virtual ~BusClock() = default;

  virtual std::chrono::nanoseconds now() const = 0;
  // Called by the master right after it sent a SYNC of this period.
  virtual void on_sync(std::chrono::nanoseconds period) = 0;
  // True when time moves only with SYNCs (the master then waits for answers instead of timing).
  virtual bool is_lockstep() const = 0;
};

class SteadyBusClock final : public BusClock {
 public:
  SteadyBusClock() : start_(std::chrono::steady_clock::now()) {}
  std::chrono::nanoseconds now() const override { return std::chrono::steady_clock::now() - start_; }
  void on_sync(std::chrono::nanoseconds /*period*/) override {}
  bool is_lockstep() const override { return false; }

 private:
  std::chrono::steady_clock::time_point start_;
};

class LockstepBusClock final : public BusClock {
 public:
  std::chrono::nanoseconds now() const override { return now_; }
  void on_sync(std::chrono::nanoseconds period) override {
    now_ += period;
    ++syncs_;
  }
  bool is_lockstep() const override { return true; }
  std::uint64_t syncs() const { return syncs_; }

 private:
  std::chrono::nanoseconds now_{0};
  std::uint64_t syncs_ = 0;
};

}  // namespace legbench::master
