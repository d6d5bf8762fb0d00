#include <legbench/drivers/can/readiness_wait.h>

#include <poll.h>

#include <cerrno>
#include <ctime>

namespace legbench::can {

std::chrono::steady_clock::time_point deadline_after(std::chrono::nanoseconds timeout) {
  // Beyond a year a timeout means "forever"; it also keeps now + timeout from overflowing.
  constexpr auto kForeverThreshold = std::chrono::hours(24 * 365);
  if (timeout >= kForeverThreshold) return std::chrono::steady_clock::time_point::max();
  if (timeout <= std::chrono::nanoseconds::zero()) return std::chrono::steady_clock::now();
  return std::chrono::steady_clock::now() + timeout;
}

WaitOutcome wait_for(int fd, short events, std::chrono::steady_clock::time_point deadline) {
  const bool forever = deadline == std::chrono::steady_clock::time_point::max();
  for (;;) {
    timespec remaining{};
    if (!forever) {
      const auto left = deadline - std::chrono::steady_clock::now();
      if (left <= std::chrono::nanoseconds::zero()) return WaitOutcome::timed_out;
      const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
      remaining.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
      remaining.tv_nsec = static_cast<long>(ns % 1'000'000'000);
    }
    pollfd descriptor{.fd = fd, .events = events, .revents = 0};
    const int ready = ::ppoll(&descriptor, 1, forever ? nullptr : &remaining, nullptr);
    if (ready > 0) return WaitOutcome::ready;
    if (ready == 0) return WaitOutcome::timed_out;
    if (errno != EINTR) return WaitOutcome::failed;
  }
}

std::optional<ReceiveResult> wait_to_receive(int fd, std::chrono::nanoseconds timeout,
                                             std::optional<std::chrono::steady_clock::time_point>& deadline) {
  if (timeout <= std::chrono::nanoseconds::zero()) return ReceiveResult{ReceiveStatus::timed_out, 0};
  if (!deadline) deadline = deadline_after(timeout);
  switch (wait_for(fd, POLLIN, *deadline)) {
    case WaitOutcome::ready: return std::nullopt;
    case WaitOutcome::timed_out: return ReceiveResult{ReceiveStatus::timed_out, 0};
    case WaitOutcome::failed: return ReceiveResult{ReceiveStatus::failed, errno};
  }
  return std::nullopt;
}

}  // namespace legbench::can
