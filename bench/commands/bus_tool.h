#pragma once
// What `legbench bus serve`, `record` and `replay` (bus_serve.cpp, bus_record.cpp, bus_replay.cpp)
// share: the monotonic clock and a timerfd on it, poll that survives signals, opening a bus with a
// message, counts in words, the flags' validators and the bus URLs' help. bus_command.cpp puts the
// three under `legbench bus`.

#include <poll.h>
#include <time.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include <legbench/bench/commands/command.h>
#include <legbench/drivers/can/bus.h>
#include <legbench/drivers/can/file_descriptor.h>

namespace legbench::commands::bus_tool {

[[noreturn]] void throw_system_error(const std::string& what);  // with errno's text
std::string_view signal_name(int signal_number);

// CLOCK_MONOTONIC as a duration since its epoch.
std::chrono::nanoseconds monotonic_now();
timespec to_timespec(std::chrono::nanoseconds value);
// Clamped far below nanoseconds::max() so that now + duration cannot overflow (about 290 years).
std::chrono::nanoseconds seconds_to_duration(double seconds);
double to_seconds(std::chrono::nanoseconds value);
// "1 frame", "2 frames"; "1 pass", "2 passes".
std::string counted(std::uint64_t count, std::string_view noun, std::string_view plural_ending = "s");

// A timerfd on CLOCK_MONOTONIC: absolute deadlines (TFD_TIMER_ABSTIME, the semantics of
// clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME), so waiting frame after frame does not drift) or
// a period, as a descriptor that can be polled with the signals and the bus.
class MonotonicTimer {
 public:
  MonotonicTimer();
  int fd() const { return fd_.get(); }
  void arm_at(std::chrono::nanoseconds deadline);
  void arm_every(std::chrono::nanoseconds period);
  // True if the timer has expired since the last call (and consumes the expirations).
  bool expired();

 private:
  can::FileDescriptor fd_;
};

// poll() that restarts after EINTR; returns false on a real failure (errno set).
bool poll_restarting(std::span<pollfd> fds, int timeout_ms);

// The bus the URL names, or nullptr after a message on stderr naming the command.
std::unique_ptr<can::Bus> open_bus_or_report(const std::string& url, std::string_view command);

// Validators whose messages say what is wanted (CLI11's own print the range of a double).
CLI::Validator whole_number_from(std::uint64_t minimum);
CLI::Validator positive_seconds();

inline constexpr const char* kBusUrlHelp =
    "Bus URLs:\n"
    "  socketcan:IF     a SocketCAN interface, e.g. socketcan:can0, socketcan:vcan0\n"
    "  virtual:PATH     the virtual hub serving the UNIX socket PATH (start one with `legbench bus serve`)\n";

// `legbench bus serve|record|replay`, each in its own file.
void register_serve(CLI::App& bus, CommandContext& context);
void register_record(CLI::App& bus, CommandContext& context);
void register_replay(CLI::App& bus, CommandContext& context);

}  // namespace legbench::commands::bus_tool
