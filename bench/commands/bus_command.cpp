// `legbench bus serve|record|replay`: small tools around a CAN bus, in the manner of can-utils.
//   serve   runs a virtual hub (drivers/can/virtual_hub.h) in the foreground and reports bus load;
//   record  writes every frame a bus carries to a candump log, line by line;
//   replay  sends a candump log onto a bus, with the log's timing or back to back.
// The bus comes from a URL (drivers/can/bus_url.h): socketcan:IF or virtual:PATH.
//
// Stopping: SIGINT and SIGTERM are blocked before any thread starts and read from a signalfd in the
// main loop, next to the bus and a timerfd; nothing runs in a signal handler. Every wait is a poll
// on those descriptors, so a signal ends any wait at once.
//
// Exit codes (command.h): 0 done; 2 bad input (flags, a log that does not parse, a bus that cannot
// be opened, an output that cannot be created), nothing sent or written then; 3 stopped short: a
// replay interrupted by a signal, a bus that went away, a frame the bus refused, a write that
// failed. serve and record end normally on SIGINT/SIGTERM (exit 0): that is how they are stopped.

#include <fcntl.h>
#include <linux/sockios.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>
#include <sys/ioctl.h>
#include <sys/signalfd.h>
#include <sys/timerfd.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <legbench/bench/commands/command.h>
#include <legbench/bench/commands/stop_signals.h>
#include <legbench/bench/config/config_error.h>
#include <legbench/bench/config/input_file.h>
#include <legbench/drivers/can/bus.h>
#include <legbench/drivers/can/bus_error.h>
#include <legbench/drivers/can/bus_url.h>
#include <legbench/drivers/can/candump_log.h>
#include <legbench/drivers/can/file_descriptor.h>
#include <legbench/drivers/can/hub_stats.h>
#include <legbench/drivers/can/virtual_hub.h>

namespace legbench::commands {

namespace {

namespace fs = std::filesystem;
using can::Bus;
using can::BusError;
using can::CanFrame;
using can::FileDescriptor;
using can::HubStats;
using std::chrono::nanoseconds;

constexpr std::string_view kSocketCanScheme = "socketcan:";
constexpr std::string_view kVirtualScheme = "virtual:";
// The interface name written to a log recorded from a virtual bus (a log needs one; candump users
// expect a SocketCAN-like name, and canplayer maps it with can0=IF).
constexpr std::string_view kVirtualInterfaceName = "can0";
constexpr std::uint32_t kMaxNominalBitRate = 1'000'000;  // ISO 11898: arbitration phase at most 1 Mbit/s
constexpr std::uint32_t kMaxDataBitRate = 20'000'000;    // beyond any CAN FD transceiver in use
// Waiting for room in a transmit queue: POLLOUT, or this long where POLLOUT is not a promise
// (SocketCAN reports a full interface queue as ENOBUFS while the socket itself is writable).
constexpr int kSendRetryMs = 1;
constexpr int kSendWaitMs = 100;
constexpr int kDrainPollMs = 10;           // how often the end of a replay checks that the bus took everything
constexpr std::size_t kRecordBatch = 256;  // frames recorded between two looks at the signals

[[noreturn]] void throw_system_error(const std::string& what) {
  throw std::runtime_error(can::system_error_text(what, errno));
}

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

// ------------------------------------------------------------------------------ clock and timer

// CLOCK_MONOTONIC as a duration since its epoch.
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
  // Clamped far below nanoseconds::max() so that now + duration cannot overflow (about 290 years).
  constexpr double kMaxSeconds = 9.0e9;
  return nanoseconds(static_cast<std::int64_t>(std::min(seconds, kMaxSeconds) * 1e9));
}

double to_seconds(nanoseconds value) { return std::chrono::duration<double>(value).count(); }

// "1 frame", "2 frames"; "1 pass", "2 passes".
std::string counted(std::uint64_t count, std::string_view noun, std::string_view plural_ending = "s") {
  return fmt::format("{} {}{}", count, noun, count == 1 ? std::string_view() : plural_ending);
}

// A timerfd on CLOCK_MONOTONIC: absolute deadlines (TFD_TIMER_ABSTIME, the semantics of
// clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME), so waiting frame after frame does not drift) or
// a period, as a descriptor that can be polled with the signals and the bus.
class MonotonicTimer {
 public:
  MonotonicTimer() : fd_(::timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC)) {
    if (!fd_) throw_system_error("timerfd_create(CLOCK_MONOTONIC)");
  }
  int fd() const { return fd_.get(); }

  void arm_at(nanoseconds deadline) {
    // it_value zero would disarm the timer; a deadline at the epoch is long past anyway.
    itimerspec spec{.it_interval = {}, .it_value = to_timespec(std::max(deadline, nanoseconds(1)))};
    if (::timerfd_settime(fd_.get(), TFD_TIMER_ABSTIME, &spec, nullptr) != 0) throw_system_error("timerfd_settime");
  }
  void arm_every(nanoseconds period) {
    itimerspec spec{.it_interval = to_timespec(period), .it_value = to_timespec(period)};
    if (::timerfd_settime(fd_.get(), 0, &spec, nullptr) != 0) throw_system_error("timerfd_settime");
  }
  // True if the timer has expired since the last call (and consumes the expirations).
  bool expired() {
    std::uint64_t expirations = 0;
    return ::read(fd_.get(), &expirations, sizeof expirations) == static_cast<ssize_t>(sizeof expirations) &&
           expirations > 0;
  }

 private:
  FileDescriptor fd_;
};

// poll() that restarts after EINTR; returns false on a real failure (errno set).
bool poll_restarting(std::span<pollfd> fds, int timeout_ms) {
  for (;;) {
    if (::poll(fds.data(), fds.size(), timeout_ms) >= 0) return true;
    if (errno != EINTR) return false;
  }
}

// ------------------------------------------------------------------------------ bus URLs

std::unique_ptr<Bus> open_bus_or_report(const std::string& url, std::string_view command) {
  try {
    return can::open_bus(url);
  } catch (const BusError& error) {
    std::fprintf(stderr, "legbench bus %.*s: %s\n", static_cast<int>(command.size()), command.data(), error.what());
    return nullptr;
  }
}

// --------------------------------------------------------------------------------------- serve

struct ServeOptions {
  std::string url;
  std::uint32_t bit_rate = can::BitRates{}.nominal_bps;
  std::uint32_t data_bit_rate = can::BitRates{}.data_bps;
  bool pacing = true;
  double stats_every_s = 0;  // 0: only at exit
  bool quiet = false;
  std::optional<int> priority;  // SCHED_FIFO of the hub's thread; none: the default policy
};

// The figures of an interval: b - a, or b alone if the figures were reset in between (`stats reset`).
HubStats difference(const HubStats& a, const HubStats& b) {
  if (b.elapsed < a.elapsed || b.frames < a.frames || b.bits < a.bits || b.busy < a.busy) return b;
  HubStats d = b;
  d.frames = b.frames - a.frames;
  d.bits = b.bits - a.bits;
  d.busy = b.busy - a.busy;
  d.elapsed = b.elapsed - a.elapsed;
  return d;
}

// "interval 5.000 s: 1234 frames, 166590 bits, 33318.0 bit/s (worst-case stuffing), load 3.33 %"
void print_load(std::string_view label, const HubStats& stats) {
  std::fputs(fmt::format("{} {:.3f} s: {}, {}, {:.1f} bit/s (worst-case stuffing), load {:.2f} %\n", label,
                         to_seconds(stats.elapsed), counted(stats.frames, "frame"), counted(stats.bits, "bit"),
                         stats.bits_per_second(), stats.load() * 100.0)
                 .c_str(),
             stdout);
  std::fflush(stdout);
}

void print_final(const ServeOptions& options, const HubStats& stats) {
  std::fputs(fmt::format("bus {} at {}/{} bit/s, pacing {}\n", options.url, options.bit_rate, options.data_bit_rate,
                         options.pacing ? "on" : "off")
                 .c_str(),
             stdout);
  print_load("total", stats);
  std::fputs(fmt::format("faults: {}, {} dropped by rule, {} corrupted, {} dropped in bus-off, {} lost by "
                         "slow receivers, {} rejected\n",
                         counted(stats.error_frames, "error frame"), stats.dropped_by_rule, stats.corrupted,
                         stats.dropped_bus_off, stats.dropped_slow_receiver, counted(stats.rejected, "packet"))
                 .c_str(),
             stdout);
  std::fputs(fmt::format("stats {}\n", can::format_hub_stats(stats)).c_str(), stdout);
  std::fflush(stdout);
}

int run_serve(const ServeOptions& options) {
  if (!options.url.starts_with(kVirtualScheme) || options.url.size() == kVirtualScheme.size()) {
    throw config::ConfigError(
        "legbench bus serve: '" + options.url +
        "' is not a virtual bus; serve takes virtual:PATH, e.g. virtual:/tmp/legbench.sock (a SocketCAN interface "
        "is served by the kernel: `ip link add dev vcan0 type vcan && ip link set vcan0 up`)");
  }
  can::VirtualHubOptions hub_options;
  hub_options.socket_path = options.url.substr(kVirtualScheme.size());
  hub_options.bit_rates = {options.bit_rate, options.data_bit_rate};
  hub_options.pacing = options.pacing;
  hub_options.realtime_priority = options.priority;

  StopSignals signals;  // before the hub's thread exists, which then inherits the blocked mask
  std::optional<can::VirtualHub> hub;
  try {
    hub.emplace(std::move(hub_options));
  } catch (const BusError& error) {
    std::fprintf(stderr, "legbench bus serve: %s\n", error.what());
    return kExitBadInput;
  }
  hub->start();
  if (hub->realtime_error() != 0) {
    spdlog::warn("the hub runs without real-time priority: SCHED_FIFO {} refused ({})", *options.priority,
                 std::strerror(hub->realtime_error()));
  }
  spdlog::info("serving {} (control socket {}) at {}/{} bit/s, pacing {}; stop with Ctrl-C or SIGTERM", options.url,
               hub->control_path(), options.bit_rate, options.data_bit_rate, options.pacing ? "on" : "off");

  MonotonicTimer tick;
  const bool periodic = options.stats_every_s > 0 && !options.quiet;
  if (periodic) tick.arm_every(std::max(seconds_to_duration(options.stats_every_s), nanoseconds(1'000'000)));
  HubStats previous;
  int stop_signal = 0;
  while (stop_signal == 0) {
    std::array<pollfd, 2> fds{{{signals.fd(), POLLIN, 0}, {tick.fd(), POLLIN, 0}}};
    if (!poll_restarting(fds, -1)) {
      spdlog::error("legbench bus serve: {}; stopping", can::system_error_text("poll", errno));
      break;
    }
    stop_signal = signals.take();
    if (stop_signal == 0 && tick.expired()) {
      try {
        const HubStats now = hub->stats();
        print_load("interval", difference(previous, now));
        previous = now;
      } catch (const std::exception& error) {
        spdlog::warn("legbench bus serve: no figures this time: {}", error.what());
      }
    }
  }
  if (stop_signal != 0) spdlog::info("{}: stopping the hub", signal_name(stop_signal));
  const HubStats final_stats = hub->stop();  // also removes PATH and PATH.ctl
  if (!options.quiet) print_final(options, final_stats);
  return kExitOk;
}

// -------------------------------------------------------------------------------------- record

struct RecordOptions {
  std::string url;
  std::string out;
  std::uint64_t count = 0;  // 0: no limit
  double duration_s = 0;    // 0: no limit
  std::string interface_name;
  bool quiet = false;
};

std::string default_interface_name(const std::string& url) {
  if (url.starts_with(kSocketCanScheme)) return url.substr(kSocketCanScheme.size());
  return std::string(kVirtualInterfaceName);
}

void check_interface_name(const std::string& name) {
  const bool bad_character = name.find_first_of(" \t\r\n()#") != std::string::npos;
  if (name.empty() || name.size() > can::kMaxInterfaceNameLength || bad_character) {
    throw config::ConfigError("legbench bus record: --interface-name '" + name + "': a log's interface name has 1 to " +
                              std::to_string(can::kMaxInterfaceNameLength) +
                              " characters without spaces, '(', ')' or '#', e.g. can0");
  }
}

// The log being written: a file (or stdout for "-") written with write(2), one whole line per
// call, so that every line recorded is in the kernel's hands before the next frame is awaited and
// survives the recorder being killed.
class LogOutput {
 public:
  explicit LogOutput(const std::string& path) : path_(path) {
    if (path == "-") {
      fd_ = STDOUT_FILENO;
      return;
    }
    const fs::path parent = fs::path(path).parent_path();
    std::error_code ec;
    if (!parent.empty()) fs::create_directories(parent, ec);
    if (ec)
      throw std::runtime_error("--out " + path + ": cannot create directory " + parent.string() + ": " + ec.message());
    owned_.reset(::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
    if (!owned_) throw std::runtime_error("--out " + path + ": " + can::system_error_text("open", errno));
    fd_ = owned_.get();
  }
  bool to_stdout() const { return !owned_; }
  const std::string& path() const { return path_; }

  // False with errno set if the line could not be written whole.
  bool write_line(std::span<const char> line) {
    std::size_t done = 0;
    while (done < line.size()) {
      const ssize_t written = ::write(fd_, line.data() + done, line.size() - done);
      if (written < 0) {
        if (errno == EINTR) continue;
        return false;
      }
      done += static_cast<std::size_t>(written);
    }
    return true;
  }

 private:
  std::string path_;
  FileDescriptor owned_;
  int fd_ = -1;
};

int run_record(const RecordOptions& options) {
  const std::string interface_name =
      options.interface_name.empty() ? default_interface_name(options.url) : options.interface_name;
  check_interface_name(interface_name);

  StopSignals signals;
  const std::unique_ptr<Bus> bus = open_bus_or_report(options.url, "record");
  if (!bus) return kExitBadInput;
  std::optional<LogOutput> out;
  try {
    out.emplace(options.out);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "legbench bus record: %s\n", error.what());
    return kExitBadInput;
  }

  const nanoseconds started = monotonic_now();
  MonotonicTimer timer;
  if (options.duration_s > 0) timer.arm_at(started + seconds_to_duration(options.duration_s));
  spdlog::info("recording {} to {} as interface {}{}; stop with Ctrl-C or SIGTERM", bus->name(),
               out->to_stdout() ? "stdout" : out->path(), interface_name,
               options.count > 0 ? fmt::format(", {} frames at most", options.count) : std::string());

  // The cyclic part: no allocation, one write per frame.
  std::array<char, can::kCandumpLineCapacity + 1> line{};
  std::uint64_t frames = 0, error_frames = 0;
  std::string stopped_by;
  int exit_code = kExitOk;
  CanFrame frame;
  const auto limit_reached = [&] { return options.count > 0 && frames >= options.count; };
  while (stopped_by.empty()) {
    // What is waiting first (a batch at most, so that a flood cannot hide a signal), then sleep
    // until the bus, a signal or the deadline.
    for (std::size_t batch = 0; batch < kRecordBatch && !limit_reached(); ++batch) {
      const can::ReceiveResult result = bus->receive(frame, nanoseconds::zero());
      if (result.status == can::ReceiveStatus::timed_out) break;
      if (!result.ok()) {
        spdlog::error(
            "legbench bus record: {}: {}{}", bus->name(),
            result.status == can::ReceiveStatus::link_down ? "the bus went away (link down)" : "receiving failed",
            result.os_error != 0 ? " (" + std::string(std::strerror(result.os_error)) + ")" : "");
        stopped_by = "the bus failing";
        exit_code = kExitSafeStop;
        break;
      }
      const std::size_t size = can::format_candump_line(
          frame, interface_name, std::span<char, can::kCandumpLineCapacity>(line.data(), can::kCandumpLineCapacity));
      line[size] = '\n';
      if (!out->write_line(std::span<const char>(line.data(), size + 1))) {
        spdlog::error("legbench bus record: {}", can::system_error_text("writing " + out->path(), errno));
        stopped_by = "a failed write";
        exit_code = kExitSafeStop;
        break;
      }
      ++frames;
      if (frame.is_error()) ++error_frames;
    }
    if (!stopped_by.empty()) break;
    if (limit_reached()) {
      stopped_by = "--count";
      break;
    }
    std::array<pollfd, 3> fds{{{bus->poll_fd(), POLLIN, 0}, {signals.fd(), POLLIN, 0}, {timer.fd(), POLLIN, 0}}};
    if (!poll_restarting(fds, -1)) {
      spdlog::error("legbench bus record: {}", can::system_error_text("poll", errno));
      stopped_by = "a failed poll";
      exit_code = kExitSafeStop;
      break;
    }
    if (const int signal_number = signals.take(); signal_number != 0)
      stopped_by = signal_name(signal_number);
    else if (timer.expired())
      stopped_by = "--duration";
  }

  const std::string summary =
      fmt::format("recorded {} ({}) from {} to {} in {:.3f} s; stopped by {}", counted(frames, "frame"),
                  counted(error_frames, "error frame"), bus->name(), out->to_stdout() ? "stdout" : out->path(),
                  to_seconds(monotonic_now() - started), stopped_by);
  if (out->to_stdout()) {
    spdlog::info("{}", summary);
  } else if (!options.quiet) {
    std::fputs((summary + "\n").c_str(), stdout);
    std::fflush(stdout);
  }
  return exit_code;
}

// -------------------------------------------------------------------------------------- replay

struct ReplayOptions {
  std::string log;
  std::string url;
  bool realtime = false;  // the default; the flag only says so
  bool fast = false;
  std::uint64_t loops = 1;  // 0: until stopped
  bool quiet = false;
};

struct LogEntry {
  CanFrame frame;
  std::size_t line = 0;
};

// The whole log, or a ConfigError "FILE:LINE:COL: what is wrong: "the line"".
std::vector<LogEntry> load_log(const std::string& path) {
  config::check_input_file(path, path, config::kMaxRecordingFileBytes);
  std::ifstream in(path);
  if (!in) throw config::ConfigError(path + ": cannot open the log (" + std::strerror(errno) + ")");
  std::vector<LogEntry> entries;
  std::string text;
  std::size_t line_number = 0;
  while (std::getline(in, text)) {
    ++line_number;
    // What read_candump_log skips: empty lines and comments.
    const std::size_t first = text.find_first_not_of(" \t\r");
    if (first == std::string::npos || text[first] == '#') continue;
    try {
      entries.push_back({can::parse_candump_line(text, line_number).frame, line_number});
    } catch (const can::CandumpError& error) {
      // The parser's message starts with "candump log line N, column C: "; FILE:LINE:COL says that.
      std::string what = error.what();
      const std::string prefix = fmt::format("candump log line {}, column {}: ", error.line_number(), error.column());
      if (what.starts_with(prefix)) what.erase(0, prefix.size());
      throw config::ConfigError(fmt::format("{}:{}:{}: {}", path, error.line_number(), error.column(), what));
    }
  }
  if (in.bad()) throw config::ConfigError(path + ": reading the log failed (" + std::strerror(errno) + ")");
  return entries;
}

struct ReplayCounts {
  std::uint64_t sent = 0;
  std::uint64_t error_frames_skipped = 0;
  std::uint64_t refused = 0;  // the bus said not_supported
  std::uint64_t waits = 0;    // would_block answers waited out
};

enum class SendOutcome { sent, refused, broken, stopped };

// Sends one frame, waiting out a full transmit queue for as long as it takes (a frame is never
// dropped for lack of room); only a signal ends the wait.
SendOutcome send_waiting(Bus& bus, const CanFrame& frame, StopSignals& signals, ReplayCounts& counts, int& stop_signal,
                         can::SendResult& result) {
  bool pollout_unreliable = false;
  for (;;) {
    result = bus.send(frame);
    switch (result.status) {
      case can::SendStatus::sent:
        return SendOutcome::sent;
      case can::SendStatus::not_supported:
        return SendOutcome::refused;
      case can::SendStatus::link_down:
      case can::SendStatus::failed:
        return SendOutcome::broken;
      case can::SendStatus::would_block:
        break;
    }
    ++counts.waits;
    // POLLOUT on the bus (the virtual bus's socket keeps that promise); where the socket says
    // writable but the interface queue is still full (SocketCAN, ENOBUFS), retry after a moment.
    std::array<pollfd, 2> fds{{{signals.fd(), POLLIN, 0}, {bus.poll_fd(), POLLOUT, 0}}};
    const std::size_t count = pollout_unreliable ? 1 : 2;
    if (!poll_restarting(std::span<pollfd>(fds.data(), count), pollout_unreliable ? kSendRetryMs : kSendWaitMs)) {
      result = {can::SendStatus::failed, errno};
      return SendOutcome::broken;
    }
    if ((stop_signal = signals.take()) != 0) return SendOutcome::stopped;
    pollout_unreliable = count == 2 && (fds[1].revents & POLLOUT) != 0;
  }
}

// Waits until the monotonic `deadline`; false if a signal came first (stop_signal says which).
bool wait_until(nanoseconds deadline, MonotonicTimer& timer, StopSignals& signals, int& stop_signal) {
  if (monotonic_now() >= deadline) return (stop_signal = signals.take()) == 0;
  timer.arm_at(deadline);
  for (;;) {
    std::array<pollfd, 2> fds{{{signals.fd(), POLLIN, 0}, {timer.fd(), POLLIN, 0}}};
    if (!poll_restarting(fds, -1)) throw_system_error("poll");
    if ((stop_signal = signals.take()) != 0) return false;
    if (timer.expired()) return true;
  }
}

// The virtual hub reads a client's socket only as fast as its bus model takes frames, and frames
// still in the socket when the client leaves are lost with it (virtual_hub.h). So before closing,
// wait until the peer has read every packet: SIOCOUTQ, the bytes sent and not yet read. Backends
// where that does not apply (SocketCAN: the kernel sends a closed socket's queued frames) refuse
// the ioctl, which ends the wait at once.
bool wait_until_taken(Bus& bus, StopSignals& signals, int& stop_signal) {
  for (bool told = false;; told = true) {
    int unread = 0;
    if (::ioctl(bus.poll_fd(), SIOCOUTQ, &unread) != 0 || unread <= 0) return true;
    if (!told) spdlog::debug("waiting for {} to take the last {} bytes", bus.name(), unread);
    std::array<pollfd, 1> fds{{{signals.fd(), POLLIN, 0}}};
    if (!poll_restarting(fds, kDrainPollMs)) return true;
    if ((stop_signal = signals.take()) != 0) return false;
  }
}

int run_replay(const ReplayOptions& options) {
  // 1. The whole log, before anything is opened or sent.
  const std::vector<LogEntry> entries = load_log(options.log);
  std::size_t sendable = 0;
  const LogEntry* first_error = nullptr;
  std::uint64_t error_frames_in_log = 0;
  for (const LogEntry& entry : entries) {
    if (!entry.frame.is_error()) {
      ++sendable;
    } else {
      ++error_frames_in_log;
      if (first_error == nullptr) first_error = &entry;
    }
  }

  // 2. The bus, and whether it can carry what the log holds.
  StopSignals signals;
  const std::unique_ptr<Bus> bus = open_bus_or_report(options.url, "replay");
  if (!bus) return kExitBadInput;
  if (!bus->supports_fd()) {
    for (const LogEntry& entry : entries) {
      if (entry.frame.is_fd()) {
        throw config::ConfigError(fmt::format(
            "{}:{}: a CAN FD frame, but {} carries classic CAN only (interface MTU {}); nothing was sent. Replay onto "
            "an FD interface (`ip link set IF type can bitrate 1000000 dbitrate 2000000 fd on`) or a virtual bus",
            options.log, entry.line, bus->name(), can::kClassicWireSize));
      }
    }
  }
  if (first_error != nullptr) {
    spdlog::warn(
        "{}: {} (the first on line {}) will not be sent: error frames are a controller's reports, no bus "
        "sends them; on a virtual bus make one with the hub's control socket, e.g. "
        "`error-frame class=crtl crtl=0x04`",
        options.log, counted(error_frames_in_log, "error frame"), first_error->line);
  }
  // Looping over nothing to send would spin.
  const std::uint64_t loops = sendable == 0 ? 1 : options.loops;
  spdlog::info("replaying {} ({}, {}, {}) to {}", options.log, counted(entries.size(), "frame"),
               loops == 0 ? std::string("passes until stopped") : counted(loops, "pass", "es"),
               options.fast ? "fast" : "realtime", bus->name());

  // 3. Send. --realtime: frame i is due at pass start + (its timestamp - the first timestamp); the
  // next pass starts where the last one's timeline ended. A timestamp earlier than its predecessor
  // counts as no gap.
  MonotonicTimer timer;
  ReplayCounts counts;
  int stop_signal = 0;
  can::SendResult last_result;
  std::string failure;
  const nanoseconds log_start = entries.empty() ? nanoseconds::zero() : entries.front().frame.timestamp();
  nanoseconds pass_start = monotonic_now();
  nanoseconds due = pass_start;
  bool go_on = true;
  for (std::uint64_t pass = 0; go_on && (loops == 0 || pass < loops); ++pass) {
    for (const LogEntry& entry : entries) {
      if (!options.fast) {
        due = std::max(due, pass_start + (entry.frame.timestamp() - log_start));
        if (!wait_until(due, timer, signals, stop_signal)) {
          go_on = false;
          break;
        }
      } else if ((stop_signal = signals.take()) != 0) {
        go_on = false;
        break;
      }
      if (entry.frame.is_error()) {
        ++counts.error_frames_skipped;
        continue;
      }
      const SendOutcome outcome = send_waiting(*bus, entry.frame, signals, counts, stop_signal, last_result);
      if (outcome == SendOutcome::sent) {
        ++counts.sent;
      } else if (outcome == SendOutcome::refused) {
        if (counts.refused++ == 0) {
          spdlog::warn("{}:{}: {} refused the frame ({}); counting it and going on", options.log, entry.line,
                       bus->name(), can::to_string(last_result.status));
        }
      } else if (outcome == SendOutcome::broken) {
        failure = fmt::format(
            "{}:{}: sending to {} failed: {}{}", options.log, entry.line, bus->name(),
            can::to_string(last_result.status),
            last_result.os_error != 0 ? fmt::format(" ({})", std::strerror(last_result.os_error)) : std::string());
        go_on = false;
        break;
      } else {
        go_on = false;
        break;
      }
    }
    pass_start = due;
  }
  if (failure.empty() && stop_signal == 0) wait_until_taken(*bus, signals, stop_signal);

  // 4. The counts, always.
  const std::uint64_t total = static_cast<std::uint64_t>(sendable) * (loops == 0 ? 0 : loops);
  std::string summary = fmt::format("replayed {} to {} ({}): {} sent", options.log, bus->name(),
                                    options.fast ? "fast" : "realtime", counted(counts.sent, "frame"));
  if (loops != 0) summary += fmt::format(" of {}", total);
  summary +=
      fmt::format(", {} not sent, {} refused by the bus, waited {} for room to send",
                  counted(counts.error_frames_skipped, "error frame"), counts.refused, counted(counts.waits, "time"));
  int exit_code = kExitOk;
  if (!failure.empty()) {
    spdlog::error("legbench bus replay: {}", failure);
    summary += "; stopped by a failed send";
    exit_code = kExitSafeStop;
  } else if (stop_signal != 0) {
    summary += fmt::format("; interrupted by {}", signal_name(stop_signal));
    // An endless replay ends this way by design.
    exit_code = loops == 0 ? kExitOk : kExitSafeStop;
  } else if (counts.refused > 0) {
    exit_code = kExitSafeStop;
  }
  if (!options.quiet) {
    std::fputs((summary + "\n").c_str(), stdout);
    std::fflush(stdout);
  }
  return exit_code;
}

// -------------------------------------------------------------------------------------- the CLI

// Validators whose messages say what is wanted (CLI11's own print the range of a double).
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

constexpr const char* kBusUrlHelp =
    "Bus URLs:\n"
    "  socketcan:IF     a SocketCAN interface, e.g. socketcan:can0, socketcan:vcan0\n"
    "  virtual:PATH     the virtual hub serving the UNIX socket PATH (start one with `legbench bus serve`)\n";

void register_serve(CLI::App& bus, CommandContext& context) {
  auto options = std::make_shared<ServeOptions>();
  CLI::App* serve = bus.add_subcommand(
      "serve",
      "Run a virtual CAN bus (hub) at virtual:PATH in the foreground until SIGINT/SIGTERM; print its bus load at "
      "exit.");
  serve->add_option("bus", options->url, "virtual:PATH, the UNIX socket to serve (control socket: PATH.ctl)")
      ->required()
      ->type_name("virtual:PATH");
  serve->add_option("--bitrate", options->bit_rate, "Nominal (arbitration and classic) bit rate, bit/s")
      ->check(CLI::Range(std::uint32_t{1}, kMaxNominalBitRate))
      ->capture_default_str()
      ->type_name("N");
  serve->add_option("--data-bitrate", options->data_bit_rate, "CAN FD data-phase bit rate (frames with BRS), bit/s")
      ->check(CLI::Range(std::uint32_t{1}, kMaxDataBitRate))
      ->capture_default_str()
      ->type_name("N");
  serve->add_flag("--pacing,!--no-pacing", options->pacing,
                  "Deliver each frame when its last bit would be on a real bus (default), or as fast as possible "
                  "(--no-pacing; bus time is still counted)");
  serve->add_option("--stats-every", options->stats_every_s, "Also print the load of every S seconds (S > 0)")
      ->check(positive_seconds())
      ->type_name("S");
  serve->add_flag("--quiet,-q", options->quiet, "Print no figures");
  serve->add_option("--priority", options->priority,
                    "Run the hub's thread SCHED_FIFO at this priority, as the bus's hardware below a real-time "
                    "daemon's loop (legbench emulate --serve takes the loop's - 1); refused: a warning, and it runs on")
      ->check(CLI::Range(1, 99))
      ->type_name("N");
  serve->footer(
      std::string("Examples:\n"
                  "  legbench bus serve virtual:/tmp/legbench.sock\n"
                  "      a 1 Mbit/s bus (2 Mbit/s FD data phase) at real-bus speed; Ctrl-C stops it and prints\n"
                  "      the figures\n"
                  "  legbench bus serve virtual:/tmp/ci.sock --no-pacing --quiet &\n"
                  "      for CI: frames move as fast as the hub can carry them; stop it with `kill %1`\n"
                  "  legbench bus serve virtual:/tmp/legbench.sock --bitrate 500000 --stats-every 5\n"
                  "      a 500 kbit/s bus; every 5 s a line with that interval's load\n"
                  "  socat - UNIX-CONNECT:/tmp/legbench.sock.ctl,type=5\n"
                  "      talk to the running hub's control socket: type `help`, `stats`, `bus-off ms=100`, ...\n"
                  "\n"
                  "Printed at exit (stdout):\n"
                  "  bus virtual:/tmp/legbench.sock at 1000000/2000000 bit/s, pacing on\n"
                  "  total 12.345 s: 5 frames, 693 bits, 56.1 bit/s (worst-case stuffing), load 0.01 %\n"
                  "  faults: 0 error frames, 0 dropped by rule, 0 corrupted, 0 dropped in bus-off, ...\n"
                  "  stats frames=5 bits=693 busy_ns=... (the control socket's `stats` reply)\n"
                  "Bits are counted with every stuff bit that can occur; load = bus time / elapsed time.\n"
                  "PATH and PATH.ctl are removed at exit; a stale socket file left by a hub that died is replaced.\n"
                  "Exit status: 0 stopped by SIGINT/SIGTERM; 2 bad flags, or PATH is served by a live hub or\n"
                  "cannot be created."));
  serve->callback([options, &context] { context.exit_code = run_serve(*options); });
}

void register_record(CLI::App& bus, CommandContext& context) {
  auto options = std::make_shared<RecordOptions>();
  CLI::App* record = bus.add_subcommand(
      "record",
      "Write every frame a bus carries, error frames included, to a candump log, one flushed line per frame, until "
      "SIGINT/SIGTERM, --count or --duration.");
  record->add_option("bus", options->url, "The bus to record, socketcan:IF or virtual:PATH")
      ->required()
      ->type_name("BUS");
  record->add_option("--out,-o", options->out, "The log to write (replaced if it exists; - for stdout)")
      ->required()
      ->type_name("FILE.log");
  record->add_option("--count,-n", options->count, "Stop after N frames (N >= 1)")
      ->check(whole_number_from(1))
      ->type_name("N");
  record->add_option("--duration", options->duration_s, "Stop after S seconds (S > 0, fractions allowed)")
      ->check(positive_seconds())
      ->type_name("S");
  record
      ->add_option("--interface-name", options->interface_name,
                   "Interface name written on each line (default: IF for socketcan:IF, can0 for a virtual bus)")
      ->type_name("NAME");
  record->add_flag("--quiet,-q", options->quiet, "No summary line at the end");
  record->footer(std::string("Examples:\n"
                             "  legbench bus record virtual:/tmp/legbench.sock --out out/run1.log\n"
                             "      until Ctrl-C; lines like `(1700000000.123456) can0 123#DEADBEEF`\n"
                             "  legbench bus record socketcan:can0 --out out/boot.log --count 100\n"
                             "      the first 100 frames on can0 (lines name can0)\n"
                             "  legbench bus record virtual:/tmp/legbench.sock --out - --duration 10 | grep '#R'\n"
                             "      10 s of traffic to stdout, remote frames only\n"
                             "\n") +
                 kBusUrlHelp +
                 "The log is candump's (`candump -l`), readable by canplayer, log2asc and `legbench bus replay`.\n"
                 "Timestamps are the host's receive times (CLOCK_REALTIME). Each line is written with one write(2)\n"
                 "as its frame arrives, so a recording that is interrupted or killed keeps every line it has.\n"
                 "At the end (stdout): `recorded N frames (E error frames) from BUS to FILE in S s; stopped by ...`.\n"
                 "Exit status: 0 stopped by SIGINT/SIGTERM, --count or --duration; 2 bad flags, a bus that cannot\n"
                 "be opened or an output that cannot be created (nothing is written); 3 the bus went away or a\n"
                 "write failed (the log keeps what was recorded).");
  record->callback([options, &context] { context.exit_code = run_record(*options); });
}

void register_replay(CLI::App& bus, CommandContext& context) {
  auto options = std::make_shared<ReplayOptions>();
  CLI::App* replay = bus.add_subcommand(
      "replay",
      "Send the frames of a candump log onto a bus, with the log's timing (--realtime) or back to back (--fast).");
  replay->add_option("log", options->log, "The candump log to send")->required()->type_name("FILE.log");
  replay->add_option("--bus", options->url, "The bus to send to, socketcan:IF or virtual:PATH")
      ->required()
      ->type_name("BUS");
  CLI::Option* realtime =
      replay->add_flag("--realtime", options->realtime, "Keep the log's gaps between frames (the default)");
  CLI::Option* fast = replay->add_flag("--fast", options->fast, "Send back to back, as fast as the bus takes frames");
  fast->excludes(realtime);
  replay->add_option("--loop", options->loops, "Send the log N times (0: until SIGINT/SIGTERM)")
      ->check(whole_number_from(0))
      ->capture_default_str()
      ->type_name("N");
  replay->add_flag("--quiet,-q", options->quiet, "No summary line at the end");
  replay->footer(std::string("Examples:\n"
                             "  legbench bus replay out/run1.log --bus virtual:/tmp/legbench.sock\n"
                             "      with the recorded timing (absolute deadlines on CLOCK_MONOTONIC, no drift)\n"
                             "  legbench bus replay out/run1.log --bus virtual:/tmp/ci.sock --fast\n"
                             "      back to back; a full transmit queue is waited out, never a frame dropped\n"
                             "  legbench bus replay out/heartbeat.log --bus socketcan:vcan0 --loop 0\n"
                             "      over and over until Ctrl-C\n"
                             "\n") +
                 kBusUrlHelp +
                 "The whole log is read first: a bad line is reported as FILE:LINE:COL: what is wrong, and nothing\n"
                 "is sent. Every frame goes to the one bus, whatever interface its line names. Error frames are\n"
                 "counted and not sent: no bus sends them (they are a controller's reports; on a virtual bus make\n"
                 "one with the control socket, `error-frame class=...`). A CAN FD frame for a classic interface is\n"
                 "bad input. At the end (stdout): `replayed FILE to BUS (fast): N frames sent of M, E error frames\n"
                 "not sent, R refused by the bus, waited W times for room to send`.\n"
                 "Exit status: 0 every frame sent (error frames aside), also an endless --loop 0 stopped by a\n"
                 "signal; 2 a bad log, bad flags or a bus that cannot be opened (nothing sent); 3 interrupted by\n"
                 "SIGINT/SIGTERM, the bus went away, or the bus refused frames (the counts say how far it got).");
  replay->callback([options, &context] { context.exit_code = run_replay(*options); });
}

}  // namespace

void register_bus_command(CLI::App& app, CommandContext& context) {
  CLI::App* bus = app.add_subcommand(
      "bus", "CAN bus tools: serve a virtual bus, record a bus to a candump log, replay a log onto a bus.");
  bus->require_subcommand(1);
  bus->footer(std::string("Examples:\n"
                          "  legbench bus serve virtual:/tmp/legbench.sock &\n"
                          "  legbench bus record virtual:/tmp/legbench.sock --out out/run1.log &\n"
                          "  legbench bus replay out/run1.log --bus virtual:/tmp/legbench.sock --fast\n"
                          "\n") +
              kBusUrlHelp + "Run `legbench bus COMMAND --help` for each command's manual.");
  register_serve(*bus, context);
  register_record(*bus, context);
  register_replay(*bus, context);
}

}  // namespace legbench::commands
