#include <legbench/bench/timing/realtime_clock.h>

#include <cerrno>
#include <ctime>
#include <stdexcept>
#include <string>

namespace legbench::timing {

namespace {

constexpr std::int64_t kNanosecondsPerSecond = 1'000'000'000;

}  // namespace

RealTimeClock::RealTimeClock(std::chrono::nanoseconds period) : period_(period) {
  if (period_.count() <= 0) {
    throw std::invalid_argument("real-time clock: the period must be positive (got " +
                                std::to_string(period_.count()) + " ns)");
  }
}

std::int64_t RealTimeClock::now_ns() const {
  timespec now{};
  ::clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * kNanosecondsPerSecond + now.tv_nsec;
}

void RealTimeClock::sleep_until(std::int64_t deadline_ns) const {
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(deadline_ns / kNanosecondsPerSecond);
  deadline.tv_nsec = static_cast<long>(deadline_ns % kNanosecondsPerSecond);
  // An absolute sleep interrupted by a signal is simply resumed with the same deadline (that is
  // the point of TIMER_ABSTIME). Any other error (EINVAL, impossible with a valid deadline) ends the
  // sleep: the cycle then starts early or late, and its latency says so.
  int error = 0;
  do {
    error = ::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr);
  } while (error == EINTR);
}

CycleTiming RealTimeClock::wait_next_cycle() {
  const std::int64_t entry_ns = now_ns();
  const std::int64_t period_ns = period_.count();
  CycleTiming timing;

  if (!started_) {
    started_ = true;
    origin_ns_ = entry_ns + period_ns;
    cycle_ = 0;
    sleep_until(origin_ns_);
    woke_ns_ = now_ns();
    timing.deadline_ns = origin_ns_;
  } else {
    timing.previous_compute_ns = entry_ns - woke_ns_;
    const std::uint64_t next = cycle_ + 1;
    const std::int64_t next_deadline_ns = origin_ns_ + static_cast<std::int64_t>(next) * period_ns;
    if (entry_ns > next_deadline_ns) {
      // Overrun: start now, on the latest boundary that has passed.
      const auto latest = static_cast<std::uint64_t>((entry_ns - origin_ns_) / period_ns);  // >= next
      timing.overrun = true;
      timing.missed_periods = latest - next;
      ++overruns_;
      cycle_ = latest;
      woke_ns_ = entry_ns;
    } else {
      cycle_ = next;
      sleep_until(next_deadline_ns);
      woke_ns_ = now_ns();
    }
    timing.deadline_ns = origin_ns_ + static_cast<std::int64_t>(cycle_) * period_ns;
  }

  timing.cycle = cycle_;
  timing.woke_ns = woke_ns_;
  timing.latency_ns = woke_ns_ - timing.deadline_ns;
  return timing;
}

}  // namespace legbench::timing
