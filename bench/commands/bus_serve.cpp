// `legbench bus serve`: a virtual hub (drivers/can/virtual_hub.h) in the foreground, and its bus load
// (bus_command.cpp: the `bus` command; bus_tool.h: what the tools share).

#include <poll.h>
#include <signal.h>
#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

#include <legbench/bench/commands/bus_tool.h>
#include <legbench/bench/commands/command.h>
#include <legbench/bench/commands/stop_signals.h>
#include <legbench/bench/config/config_error.h>
#include <legbench/drivers/can/bus_error.h>
#include <legbench/drivers/can/hub_stats.h>
#include <legbench/drivers/can/virtual_hub.h>

namespace legbench::commands::bus_tool {

namespace {

using can::BusError;
using can::HubStats;
using std::chrono::nanoseconds;

constexpr std::string_view kVirtualScheme = "virtual:";
constexpr std::uint32_t kMaxNominalBitRate = 1'000'000;  // ISO 11898: arbitration phase at most 1 Mbit/s
constexpr std::uint32_t kMaxDataBitRate = 20'000'000;    // beyond any CAN FD transceiver in use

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

}  // namespace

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

}  // namespace legbench::commands::bus_tool
