#include <legbench/bench/timing/lockstep_clock.h>

#include <ctime>

#include <stdexcept>
#include <string>

namespace legbench::timing {

LockstepClock::LockstepClock(std::chrono::nanoseconds period, std::int64_t origin_ns)
    : period_(period), origin_ns_(origin_ns), now_ns_(origin_ns) {
  if (period_.count() <= 0) {
    throw std::invalid_argument("lockstep clock: the period must be positive (got " +
                                std::to_string(period_.count()) + " ns)");
  }
}

namespace {

std::int64_t wall_now_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

}  // namespace

CycleTiming LockstepClock::wait_next_cycle() {
  // The first call begins cycle 0 at the origin; every later one advances exactly one period.
  CycleTiming timing;
  if (started_) {
    ++cycle_;
    timing.previous_compute_ns = wall_now_ns() - returned_wall_ns_;
  }
  started_ = true;
  now_ns_ = origin_ns_ + static_cast<std::int64_t>(cycle_) * period_.count();

  timing.cycle = cycle_;
  timing.deadline_ns = now_ns_;
  timing.woke_ns = now_ns_;
  returned_wall_ns_ = wall_now_ns();
  return timing;
}

}  // namespace legbench::timing
