// `legbench bus record`: every frame a bus carries, to a candump log, line by line (bus_command.cpp: the
// `bus` command; bus_tool.h: what the tools share).

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

#include <legbench/bench/commands/bus_tool.h>
#include <legbench/bench/commands/command.h>
#include <legbench/bench/commands/stop_signals.h>
#include <legbench/bench/config/config_error.h>
#include <legbench/drivers/can/bus.h>
#include <legbench/drivers/can/bus_error.h>
#include <legbench/drivers/can/bus_url.h>
#include <legbench/drivers/can/candump_log.h>
#include <legbench/drivers/can/file_descriptor.h>

namespace legbench::commands::bus_tool {

namespace {

namespace fs = std::filesystem;
using can::Bus;
using can::CanFrame;
using can::FileDescriptor;
using std::chrono::nanoseconds;

constexpr std::string_view kSocketCanScheme = "socketcan:";
// The interface name written to a log recorded from a virtual bus (a log needs one; candump users
// expect a SocketCAN-like name, and canplayer maps it with can0=IF).
constexpr std::string_view kVirtualInterfaceName = "can0";
constexpr std::size_t kRecordBatch = 256;  // frames recorded between two looks at the signals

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

}  // namespace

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

}  // namespace legbench::commands::bus_tool
