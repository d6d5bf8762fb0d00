// `legbench bus replay`: a candump log onto a bus, with its timing or back to back (bus_command.cpp: the
// `bus` command; bus_tool.h: what the tools share).

#include <linux/sockios.h>
#include <poll.h>
#include <signal.h>
#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>
#include <sys/ioctl.h>
#include <time.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <span>
#include <string>
#include <system_error>
#include <vector>

#include <legbench/bench/commands/bus_tool.h>
#include <legbench/bench/commands/command.h>
#include <legbench/bench/commands/stop_signals.h>
#include <legbench/bench/config/config_error.h>
#include <legbench/bench/config/input_file.h>
#include <legbench/drivers/can/bus.h>
#include <legbench/drivers/can/bus_url.h>
#include <legbench/drivers/can/candump_log.h>

namespace legbench::commands::bus_tool {

namespace {

using can::Bus;
using can::CanFrame;
using std::chrono::nanoseconds;

// Waiting for room in a transmit queue: POLLOUT, or this long where POLLOUT is not a promise
// (SocketCAN reports a full interface queue as ENOBUFS while the socket itself is writable).
constexpr int kSendRetryMs = 1;
constexpr int kSendWaitMs = 100;
constexpr int kDrainPollMs = 10;           // how often the end of a replay checks that the bus took everything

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

}  // namespace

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

}  // namespace legbench::commands::bus_tool
