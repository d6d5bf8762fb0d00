#include <legbench/bench/commands/bus_tool.h>

#include <signal.h>
#include <spdlog/fmt/fmt.h>
#include <sys/timerfd.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <system_error>

#include <legbench/drivers/can/bus_error.h>
#include <legbench/drivers/can/bus_url.h>

namespace legbench::commands::bus_tool {

using std::chrono::nanoseconds;

void throw_system_error(const std::string& what) { throw std::runtime_error(can::system_error_text(what, errno)); }

std::string_view signal_name(int signal_number) {
  switch (signal_number) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "a signal";
  }
}

nanoseconds monotonic_now() {
  timespec now{};
  ::clock_gettime(CLOCK_MONOTONIC, &now);
  return std::chrono::seconds(now.tv_sec) + nanoseconds(now.tv_nsec);
}

timespec to_timespec(nanoseconds value) {
  if (value < nanoseconds::zero()) value = nanoseconds::zero();
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(value);
  return {static_cast<time_t>(seconds.count()), static_cast<long>((value - seconds).count())};
}

nanoseconds seconds_to_duration(double seconds) {
  constexpr double kMaxSeconds = 9.0e9;
  return nanoseconds(static_cast<std::int64_t>(std::min(seconds, kMaxSeconds) * 1e9));
}

double to_seconds(nanoseconds value) { return std::chrono::duration<double>(value).count(); }

std::string counted(std::uint64_t count, std::string_view noun, std::string_view plural_ending) {
  return fmt::format("{} {}{}", count, noun, count == 1 ? std::string_view() : plural_ending);
}

MonotonicTimer::MonotonicTimer() : fd_(::timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC)) {
  if (!fd_) throw_system_error("timerfd_create(CLOCK_MONOTONIC)");
}

void MonotonicTimer::arm_at(nanoseconds deadline) {
  // it_value zero would disarm the timer; a deadline at the epoch is long past anyway.
  itimerspec spec{.it_interval = {}, .it_value = to_timespec(std::max(deadline, nanoseconds(1)))};
  if (::timerfd_settime(fd_.get(), TFD_TIMER_ABSTIME, &spec, nullptr) != 0) throw_system_error("timerfd_settime");
}

void MonotonicTimer::arm_every(nanoseconds period) {
  itimerspec spec{.it_interval = to_timespec(period), .it_value = to_timespec(period)};
  if (::timerfd_settime(fd_.get(), 0, &spec, nullptr) != 0) throw_system_error("timerfd_settime");
}

bool MonotonicTimer::expired() {
  std::uint64_t expirations = 0;
  return ::read(fd_.get(), &expirations, sizeof expirations) == static_cast<ssize_t>(sizeof expirations) &&
         expirations > 0;
}

bool poll_restarting(std::span<pollfd> fds, int timeout_ms) {
  for (;;) {
    if (::poll(fds.data(), fds.size(), timeout_ms) >= 0) return true;
    if (errno != EINTR) return false;
  }
}

std::unique_ptr<can::Bus> open_bus_or_report(const std::string& url, std::string_view command) {
  try {
    return can::open_bus(url);
  } catch (const can::BusError& error) {
    std::fprintf(stderr, "legbench bus %.*s: %s\n", static_cast<int>(command.size()), command.data(), error.what());
    return nullptr;
  }
}

CLI::Validator whole_number_from(std::uint64_t minimum) {
  return CLI::Validator(
      [minimum](std::string& text) -> std::string {
        std::uint64_t value = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (error != std::errc{} || end != text.data() + text.size() || value < minimum) {
          return fmt::format("'{}' is not a whole number of {} or more", text, minimum);
        }
        return {};
      },
      "");
}

CLI::Validator positive_seconds() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size() || !(value > 0) || value > 1e9) {
          return fmt::format("'{}' is not a number of seconds above 0, e.g. 0.5", text);
        }
        return {};
      },
      "");
}

}  // namespace legbench::commands::bus_tool
