// `legbench bus serve|record|replay`, run as the built binary (LEGBENCH_CLI) in child processes: the
// round trip serve + record + replay, record's --count, --duration and line-by-line writing, replay's
// error reporting, back-pressure and timing modes, serve's signals, figures and socket files, and
// the exit codes. Every wait polls with a generous bound; nothing asserts how fast anything is.
// Children are killed and reaped when a test ends, however it ends.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/can.h>
#include <net/if.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <legbench/drivers/can/bus.h>
#include <legbench/drivers/can/candump_log.h>
#include <legbench/drivers/can/hub_control.h>
#include <legbench/drivers/can/hub_stats.h>
#include <legbench/drivers/can/virtual_bus.h>
#include <legbench/drivers/can/virtual_hub.h>

extern char** environ;

namespace legbench::commands {
namespace {

namespace fs = std::filesystem;
using can::CanFrame;
using can::IdFormat;

constexpr std::chrono::seconds kPatience{20};      // for something to appear
constexpr std::chrono::seconds kExitPatience{60};  // for a process to end

// Polls `condition` until it holds or the patience bound passes.
template <typename Condition>
bool eventually(Condition condition, std::chrono::seconds limit = kPatience) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

// For EXPECT_PRED2, which prints both arguments when it fails.
bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }
bool matches(const std::string& text, const std::string& pattern) {
  return std::regex_search(text, std::regex(pattern));
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Complete lines only: a line being written is not counted until its newline is there.
std::size_t complete_lines(const fs::path& path) {
  const std::string text = read_file(path);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

std::vector<can::CandumpRecord> read_log(const fs::path& path) {
  std::ifstream in(path);
  return can::read_candump_log(in);
}

// A `legbench` child process with stdout and stderr in files. The destructor kills and reaps it if
// it is still running, so no test leaves a process behind.
class Child {
 public:
  Child(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) : out_(out), err_(err) {
    std::vector<std::string> argv_strings{LEGBENCH_CLI};
    argv_strings.insert(argv_strings.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& arg : argv_strings) argv.push_back(arg.data());
    argv.push_back(nullptr);

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    // Whatever the test runner inherited (ignored or blocked signals), the child starts clean.
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    sigset_t defaults, empty;
    sigemptyset(&defaults);
    for (int signal_number : {SIGINT, SIGTERM, SIGPIPE}) sigaddset(&defaults, signal_number);
    sigemptyset(&empty);
    posix_spawnattr_setsigdefault(&attributes, &defaults);
    posix_spawnattr_setsigmask(&attributes, &empty);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
    const int error = posix_spawn(&pid_, LEGBENCH_CLI, &actions, &attributes, argv.data(), environ);
    posix_spawnattr_destroy(&attributes);
    posix_spawn_file_actions_destroy(&actions);
    if (error != 0) {
      pid_ = -1;
      ADD_FAILURE() << "posix_spawn " << LEGBENCH_CLI << ": " << std::strerror(error);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() {
    if (running()) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
      }
    }
  }

  bool running() const { return pid_ > 0 && !status_; }
  void signal(int signal_number) const {
    if (running()) ::kill(pid_, signal_number);
  }

  // The exit code (128 + N if killed by signal N), or nothing if it did not end within `limit`.
  std::optional<int> wait_exit(std::chrono::seconds limit = kExitPatience) {
    if (pid_ <= 0) return std::nullopt;
    eventually(
        [&] {
          if (status_) return true;
          int status = 0;
          const pid_t done = ::waitpid(pid_, &status, WNOHANG);
          if (done == pid_) status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
          return status_.has_value();
        },
        limit);
    return status_;
  }

  std::string out() const { return read_file(out_); }
  std::string err() const { return read_file(err_); }

 private:
  fs::path out_, err_;
  pid_t pid_ = -1;
  std::optional<int> status_;
};

struct CliRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string stats_reply(const std::string& socket_path) {
  can::HubControl control(can::control_socket_path(socket_path));
  return control.command("stats");
}

// The hub at `socket_path` answers its control socket.
bool hub_answers(const std::string& socket_path) {
  try {
    return stats_reply(socket_path).starts_with("ok ");
  } catch (const std::exception&) {
    return false;
  }
}

std::optional<can::HubStats> hub_stats(const std::string& socket_path) {
  try {
    return can::parse_hub_stats(stats_reply(socket_path));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

bool clients_connected(const std::string& socket_path, std::uint64_t count) {
  return eventually([&] {
    const auto stats = hub_stats(socket_path);
    return stats && stats->clients == count;
  });
}

std::vector<std::byte> wire_bytes(const CanFrame& frame) {
  std::array<std::byte, can::kFdWireSize> packet{};
  const std::size_t size = frame.encode(packet);
  return {packet.begin(), packet.begin() + static_cast<std::ptrdiff_t>(size)};
}

// Every kind of frame the log format has. The error frame comes last: no bus sends error frames,
// so the round trip test makes it with the hub's control socket after the others have arrived.
std::vector<CanFrame> every_kind_of_frame() {
  std::vector<std::uint8_t> sixty_four(64);
  for (std::size_t i = 0; i < sixty_four.size(); ++i) sixty_four[i] = static_cast<std::uint8_t>(i * 3 + 1);
  std::vector<CanFrame> frames{
      CanFrame::data(0x123, IdFormat::standard, {0xDE, 0xAD, 0xBE, 0xEF}),
      CanFrame::data(0x0, IdFormat::standard, std::initializer_list<std::uint8_t>{}),
      CanFrame::data(0x1ABCDE01, IdFormat::extended, {0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08}),
      CanFrame::remote(0x7FF, IdFormat::standard),
      CanFrame::remote(0x601, IdFormat::standard, 5),
      CanFrame::remote(0x18FF0001, IdFormat::extended, 8),
      CanFrame::fd(0x181, IdFormat::standard, {0x11, 0x22, 0x33}, {.bit_rate_switch = true}),
      CanFrame::fd(0x1FFFFFFF, IdFormat::extended, sixty_four,
                   {.bit_rate_switch = true, .error_state_indicator = true}),
      CanFrame::fd(0x2A0, IdFormat::standard, std::span<const std::uint8_t>(sixty_four.data(), 12)),
  };
  CanFrame dlc15 = CanFrame::data(0x456, IdFormat::standard, {1, 2, 3, 4, 5, 6, 7, 8});
  dlc15.set_len8_dlc(0xF);
  frames.push_back(dlc15);
  // CAN_ERR_CRTL with data[1] = CAN_ERR_CRTL_RX_WARNING.
  frames.push_back(
      CanFrame::error_from_bytes(can::ErrorClasses::from_bits(CAN_ERR_CRTL),
                                 std::array<std::uint8_t, 8>{0, CAN_ERR_CRTL_RX_WARNING, 0, 0, 0, 0, 0, 0}));
  return frames;
}
constexpr const char* kErrorFrameCommand = "error-frame class=crtl data=0004000000000000";

void write_log(const fs::path& path, const std::vector<CanFrame>& frames, std::chrono::microseconds gap) {
  std::ofstream out(path);
  out << "# written by bus_command_test\n";
  std::chrono::nanoseconds stamp = std::chrono::seconds(1'700'000'000);
  for (CanFrame frame : frames) {
    frame.set_timestamp(stamp);
    out << can::format_candump_line({"can0", frame}) << "\n";
    stamp += gap;
  }
}

class BusCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    // Short: a UNIX socket path has at most 107 characters.
    dir_ = fs::path("/tmp") / ("lbbus-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    children_.clear();  // kills and reaps whatever still runs
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string socket_path() const { return path("hub.sock"); }

  Child& start(const std::string& name, const std::vector<std::string>& args) {
    children_.push_back(std::make_unique<Child>(args, dir_ / (name + ".out"), dir_ / (name + ".err")));
    return *children_.back();
  }

  // Runs a command to its end.
  CliRun run(const std::string& name, const std::vector<std::string>& args) {
    Child& child = start(name, args);
    CliRun result;
    const std::optional<int> code = child.wait_exit();
    EXPECT_TRUE(code.has_value()) << "legbench " << ::testing::PrintToString(args) << " did not end";
    result.exit_code = code.value_or(-1);
    result.out = child.out();
    result.err = child.err();
    return result;
  }

  // `legbench bus serve` in the background, answering its control socket.
  Child& start_serve(const std::vector<std::string>& extra = {"--no-pacing"}) {
    std::vector<std::string> args{"bus", "serve", "virtual:" + socket_path()};
    args.insert(args.end(), extra.begin(), extra.end());
    Child& serve = start("serve", args);
    EXPECT_TRUE(eventually([&] { return hub_answers(socket_path()) || !serve.running(); }) &&
                hub_answers(socket_path()))
        << "no hub at " << socket_path() << "; stderr: " << serve.err();
    return serve;
  }

  // A hub in this process, for the tests that are not about `bus serve`.
  std::unique_ptr<can::VirtualHub> start_hub(bool pacing = false) {
    can::VirtualHubOptions options;
    options.socket_path = socket_path();
    options.pacing = pacing;
    auto hub = std::make_unique<can::VirtualHub>(std::move(options));
    hub->start();
    return hub;
  }

 private:
  fs::path dir_;
  std::vector<std::unique_ptr<Child>> children_;
};

// ---------------------------------------------------------------------------------- round trip

TEST_F(BusCommand, ServeRecordReplayRoundTripIsByteIdentical) {
  // Given a served bus and a recorder on it,
  Child& serve = start_serve();
  const std::string bus = "virtual:" + socket_path();
  const fs::path recording = path("recorded.log");
  Child& record = start("record", {"bus", "record", bus, "--out", recording.string()});
  ASSERT_TRUE(clients_connected(socket_path(), 1)) << record.err();

  // when a log with every kind of frame is replayed fast,
  const std::vector<CanFrame> frames = every_kind_of_frame();
  const fs::path log = path("every_kind.log");
  write_log(log, frames, std::chrono::microseconds(1000));
  const CliRun replay = run("replay", {"bus", "replay", log.string(), "--bus", bus, "--fast"});
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  EXPECT_PRED2(contains, replay.out, "10 frames sent of 10, 1 error frame not sent");
  EXPECT_PRED2(contains, replay.err, "will not be sent");

  // the recorder writes each frame as it comes (the lines are there while it runs); the error
  // frame, which no bus can send, is made by the hub,
  ASSERT_TRUE(eventually([&] { return complete_lines(recording) == frames.size() - 1; }))
      << complete_lines(recording) << " lines; " << record.err();
  can::HubControl control(can::control_socket_path(socket_path()));
  ASSERT_EQ(control.command(kErrorFrameCommand), "ok");
  ASSERT_TRUE(eventually([&] { return complete_lines(recording) == frames.size(); })) << record.err();

  // and SIGINT ends the recording normally.
  record.signal(SIGINT);
  ASSERT_EQ(record.wait_exit(), 0) << record.err();
  EXPECT_PRED2(contains, record.out(), "recorded 11 frames (1 error frame)");
  EXPECT_PRED2(contains, record.out(), "stopped by SIGINT");

  // Then the recording holds exactly the replayed frames, byte for byte on the wire, in order.
  const std::vector<can::CandumpRecord> recorded = read_log(recording);
  ASSERT_EQ(recorded.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(i) + ": " + can::format_frame(frames[i]));
    EXPECT_EQ(recorded[i].interface, "can0");
    EXPECT_EQ(can::format_frame(recorded[i].frame), can::format_frame(frames[i]));
    EXPECT_EQ(wire_bytes(recorded[i].frame), wire_bytes(frames[i]));
    EXPECT_TRUE(can::same_frame(recorded[i].frame, frames[i]));
    EXPECT_GT(recorded[i].frame.timestamp().count(), 0);
  }

  serve.signal(SIGTERM);
  EXPECT_EQ(serve.wait_exit(), 0) << serve.err();
  EXPECT_PRED2(contains, serve.out(), "total ");
  EXPECT_PRED2(contains, serve.out(), "10 frames");
  EXPECT_PRED2(contains, serve.out(), "1 error frame");
}

// --------------------------------------------------------------------------------------- record

TEST_F(BusCommand, RecordStopsAfterCount) {
  const auto hub = start_hub();
  const fs::path recording = path("three.log");
  Child& record = start("record", {"bus", "record", "virtual:" + socket_path(), "--out", recording.string(), "--count",
                                   "3", "--interface-name", "vcan7"});
  ASSERT_TRUE(clients_connected(socket_path(), 1)) << record.err();

  can::VirtualBus sender(socket_path());
  for (std::uint32_t id = 1; id <= 5; ++id) {
    ASSERT_TRUE(sender.send(CanFrame::data(id, IdFormat::standard, {static_cast<std::uint8_t>(id)})).ok());
  }
  ASSERT_EQ(record.wait_exit(), 0) << record.err();
  EXPECT_PRED2(contains, record.out(), "stopped by --count");
  const std::vector<can::CandumpRecord> recorded = read_log(recording);
  ASSERT_EQ(recorded.size(), 3u);
  for (std::uint32_t i = 0; i < 3; ++i) {
    EXPECT_EQ(recorded[i].interface, "vcan7");
    EXPECT_TRUE(can::same_frame(recorded[i].frame,
                                CanFrame::data(i + 1, IdFormat::standard, {static_cast<std::uint8_t>(i + 1)})));
  }
}

TEST_F(BusCommand, RecordStopsAfterDurationAndQuietPrintsNothing) {
  const auto hub = start_hub();
  const CliRun record =
      run("record", {"bus", "record", "virtual:" + socket_path(), "--out", path("empty.log"), "--duration", "0.2"});
  EXPECT_EQ(record.exit_code, 0) << record.err;
  EXPECT_PRED2(contains, record.out, "recorded 0 frames");
  EXPECT_PRED2(contains, record.out, "stopped by --duration");
  EXPECT_TRUE(fs::exists(path("empty.log")));

  const CliRun quiet = run(
      "quiet", {"bus", "record", "virtual:" + socket_path(), "--out", path("q.log"), "--duration", "0.1", "--quiet"});
  EXPECT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_EQ(quiet.out, "");
}

TEST_F(BusCommand, RecordKeepsEveryLineWhenKilled) {
  const auto hub = start_hub();
  const fs::path recording = path("killed.log");
  Child& record = start("record", {"bus", "record", "virtual:" + socket_path(), "--out", recording.string()});
  ASSERT_TRUE(clients_connected(socket_path(), 1)) << record.err();
  can::VirtualBus sender(socket_path());
  for (std::uint32_t id = 0x100; id < 0x104; ++id)
    ASSERT_TRUE(sender.send(CanFrame::remote(id, IdFormat::standard)).ok());
  ASSERT_TRUE(eventually([&] { return complete_lines(recording) == 4; })) << complete_lines(recording);

  record.signal(SIGKILL);
  EXPECT_EQ(record.wait_exit(), 128 + SIGKILL);
  const std::vector<can::CandumpRecord> recorded = read_log(recording);
  ASSERT_EQ(recorded.size(), 4u);
  EXPECT_TRUE(can::same_frame(recorded[3].frame, CanFrame::remote(0x103, IdFormat::standard)));
}

TEST_F(BusCommand, RecordRejectsABadInterfaceName) {
  const auto hub = start_hub();
  const CliRun record = run("record", {"bus", "record", "virtual:" + socket_path(), "--out", path("x.log"),
                                       "--interface-name", "a name with spaces"});
  EXPECT_EQ(record.exit_code, 2);
  EXPECT_PRED2(contains, record.err, "--interface-name 'a name with spaces'");
  EXPECT_FALSE(fs::exists(path("x.log")));
}

// --------------------------------------------------------------------------------------- replay

TEST_F(BusCommand, ReplayOfABadLogNamesTheLineAndSendsNothing) {
  const auto hub = start_hub();
  can::VirtualBus listener(socket_path());
  const fs::path log = path("bad.log");
  {
    std::ofstream out(log);
    out << "(1700000000.000000) can0 123#DEADBEEF\n"
           "# a comment\n"
           "(1700000000.001000) can0 12G#00\n";
  }
  const CliRun replay = run("replay", {"bus", "replay", log.string(), "--bus", "virtual:" + socket_path(), "--fast"});
  EXPECT_EQ(replay.exit_code, 2);
  EXPECT_PRED2(matches, replay.err, "bad\\.log:3:[0-9]+: .*12G#00");
  EXPECT_EQ(replay.out, "");

  CanFrame frame;
  EXPECT_EQ(listener.receive(frame, std::chrono::milliseconds(100)).status, can::ReceiveStatus::timed_out);
  const can::HubStats stats = hub->stats();
  EXPECT_EQ(stats.frames, 0u);
}

TEST_F(BusCommand, ReplayOfAMissingLogIsBadInput) {
  const CliRun replay = run("replay", {"bus", "replay", path("nowhere.log"), "--bus", "virtual:" + socket_path()});
  EXPECT_EQ(replay.exit_code, 2);
  EXPECT_PRED2(contains, replay.err, "nowhere.log: cannot open: No such file or directory");
}

// A paced bus takes frames at 1 Mbit/s; a fast replay of more than its queues and socket buffers
// hold must wait for room (would_block) and still deliver every frame, in order.
TEST_F(BusCommand, ReplayFastWaitsOutBackPressureAndLosesNothing) {
  const auto hub = start_hub(/*pacing=*/true);
  can::VirtualBus listener(socket_path());
  constexpr std::uint32_t kFrames = 3000;
  std::vector<CanFrame> frames;
  for (std::uint32_t i = 0; i < kFrames; ++i) {
    frames.push_back(
        CanFrame::data(0x100 + (i % 0x80), IdFormat::standard,
                       {static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(i >> 8), 0, 0, 0, 0, 0, 0}));
  }
  const fs::path log = path("many.log");
  write_log(log, frames, std::chrono::microseconds(0));

  const CliRun replay = run("replay", {"bus", "replay", log.string(), "--bus", "virtual:" + socket_path(), "--fast"});
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  EXPECT_PRED2(contains, replay.out, "3000 frames sent of 3000");

  for (std::uint32_t i = 0; i < kFrames; ++i) {
    CanFrame frame;
    ASSERT_TRUE(listener.receive(frame, kPatience).ok()) << "frame " << i;
    ASSERT_FALSE(frame.is_error()) << frame;
    ASSERT_TRUE(can::same_frame(frame, frames[i])) << "frame " << i << ": " << frame;
  }
}

TEST_F(BusCommand, ReplayRealtimeLoopsInOrder) {
  const auto hub = start_hub();
  can::VirtualBus listener(socket_path());
  const std::vector<CanFrame> frames{CanFrame::data(0x10, IdFormat::standard, {1}),
                                     CanFrame::data(0x11, IdFormat::standard, {2}),
                                     CanFrame::data(0x12, IdFormat::standard, {3})};
  const fs::path log = path("gaps.log");
  write_log(log, frames, std::chrono::microseconds(2000));
  const CliRun replay =
      run("replay", {"bus", "replay", log.string(), "--bus", "virtual:" + socket_path(), "--realtime", "--loop", "2"});
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  EXPECT_PRED2(contains, replay.out, "(realtime): 6 frames sent of 6");
  for (std::size_t i = 0; i < 6; ++i) {
    CanFrame frame;
    ASSERT_TRUE(listener.receive(frame, kPatience).ok()) << "frame " << i;
    EXPECT_TRUE(can::same_frame(frame, frames[i % 3])) << "frame " << i << ": " << frame;
  }
}

TEST_F(BusCommand, ReplayInterruptedBySignalReportsHowFarItGot) {
  const auto hub = start_hub();
  // Two frames an hour apart: the replay waits for the second until SIGINT.
  const fs::path log = path("slow.log");
  {
    std::ofstream out(log);
    out << "(1700000000.000000) can0 123#01\n"
           "(1700003600.000000) can0 123#02\n";
  }
  can::VirtualBus listener(socket_path());
  Child& replay = start("replay", {"bus", "replay", log.string(), "--bus", "virtual:" + socket_path()});
  CanFrame frame;
  ASSERT_TRUE(listener.receive(frame, kPatience).ok()) << replay.err();
  replay.signal(SIGINT);
  EXPECT_EQ(replay.wait_exit(), 3);
  EXPECT_PRED2(contains, replay.out(), "1 frame sent of 2");
  EXPECT_PRED2(contains, replay.out(), "interrupted by SIGINT");
}

// ----------------------------------------------------------------------------- buses that fail

TEST_F(BusCommand, SocketCanOnThisHostIsBadInputWithTheKernelsReason) {
  std::string expected;
  const int probe = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (probe < 0) {
    expected = "this kernel has no CAN support";
  } else {
    ::close(probe);
    if (::if_nametoindex("can0") != 0) GTEST_SKIP() << "this host has a can0";
    expected = "there is no network interface 'can0'";
  }
  const CliRun record = run("record", {"bus", "record", "socketcan:can0", "--out", path("can0.log")});
  EXPECT_EQ(record.exit_code, 2);
  EXPECT_PRED2(contains, record.err, expected);
  EXPECT_FALSE(fs::exists(path("can0.log")));

  const fs::path log = path("one.log");
  write_log(log, {CanFrame::data(0x1, IdFormat::standard, {1})}, std::chrono::microseconds(0));
  const CliRun replay = run("replay", {"bus", "replay", log.string(), "--bus", "socketcan:can0"});
  EXPECT_EQ(replay.exit_code, 2);
  EXPECT_PRED2(contains, replay.err, expected);
}

TEST_F(BusCommand, AVirtualBusWithoutHubIsBadInput) {
  const CliRun record = run("record", {"bus", "record", "virtual:" + socket_path(), "--out", path("x.log")});
  EXPECT_EQ(record.exit_code, 2);
  EXPECT_PRED2(contains, record.err, "no virtual CAN hub is running");
  const CliRun bad_scheme = run("scheme", {"bus", "record", "tcp:localhost", "--out", path("x.log")});
  EXPECT_EQ(bad_scheme.exit_code, 2);
  EXPECT_PRED2(contains, bad_scheme.err, "unknown scheme 'tcp'");
}

// ---------------------------------------------------------------------------------------- serve

TEST_F(BusCommand, ServeStopsOnSigtermPrintsItsFiguresAndRemovesItsSockets) {
  Child& serve = start_serve({"--no-pacing", "--bitrate", "500000"});
  ASSERT_TRUE(fs::exists(socket_path()));
  ASSERT_TRUE(fs::exists(socket_path() + ".ctl"));
  {
    can::VirtualBus a(socket_path()), b(socket_path());
    ASSERT_TRUE(a.send(CanFrame::data(0x123, IdFormat::standard, {1, 2, 3, 4, 5, 6, 7, 8})).ok());
    ASSERT_TRUE(a.send(CanFrame::data(0x124, IdFormat::standard, {1, 2, 3, 4, 5, 6, 7, 8})).ok());
    CanFrame frame;
    ASSERT_TRUE(b.receive(frame, kPatience).ok());
    ASSERT_TRUE(b.receive(frame, kPatience).ok());
  }
  serve.signal(SIGTERM);
  ASSERT_EQ(serve.wait_exit(), 0) << serve.err();
  const std::string out = serve.out();
  EXPECT_PRED2(contains, out, "at 500000/2000000 bit/s, pacing off");
  // Two standard 8-byte frames: 135 worst-case bits each.
  EXPECT_PRED2(matches, out,
               "total [0-9.]+ s: 2 frames, 270 bits, [0-9.]+ bit/s \\(worst-case stuffing\\), load [0-9.]+ %");
  EXPECT_PRED2(contains, out, "stats frames=2 bits=270 ");
  EXPECT_PRED2(contains, serve.err(), "SIGTERM");
  EXPECT_FALSE(fs::exists(socket_path()));
  EXPECT_FALSE(fs::exists(socket_path() + ".ctl"));
}

TEST_F(BusCommand, ServePrintsPeriodicFiguresAndNothingWhenQuiet) {
  Child& serve = start_serve({"--no-pacing", "--stats-every", "0.05"});
  ASSERT_TRUE(eventually([&] { return serve.out().find("interval ") != std::string::npos; })) << serve.err();
  serve.signal(SIGINT);
  EXPECT_EQ(serve.wait_exit(), 0) << serve.err();
  EXPECT_PRED2(contains, serve.out(), "total ");

  Child& quiet = start("quiet", {"bus", "serve", "virtual:" + socket_path(), "--quiet", "--stats-every", "0.05"});
  ASSERT_TRUE(eventually([&] { return hub_answers(socket_path()); })) << quiet.err();
  quiet.signal(SIGTERM);
  EXPECT_EQ(quiet.wait_exit(), 0) << quiet.err();
  EXPECT_EQ(quiet.out(), "");
}

TEST_F(BusCommand, ServeRefusesAPathALiveHubServes) {
  const auto hub = start_hub();
  const CliRun serve = run("serve", {"bus", "serve", "virtual:" + socket_path()});
  EXPECT_EQ(serve.exit_code, 2);
  EXPECT_PRED2(contains, serve.err, "another virtual CAN hub already serves " + socket_path());
  EXPECT_TRUE(hub_answers(socket_path()));  // and the live hub is untouched
}

TEST_F(BusCommand, ServeReplacesAStaleSocketFile) {
  // A socket file nobody listens on, as a hub that was killed leaves behind.
  {
    const int stale = ::socket(AF_UNIX, SOCK_SEQPACKET, 0);
    ASSERT_GE(stale, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::strncpy(address.sun_path, socket_path().c_str(), sizeof address.sun_path - 1);
    ASSERT_EQ(::bind(stale, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0) << std::strerror(errno);
    ::close(stale);
  }
  ASSERT_TRUE(fs::exists(socket_path()));
  Child& serve = start_serve();
  serve.signal(SIGTERM);
  EXPECT_EQ(serve.wait_exit(), 0) << serve.err();
  EXPECT_FALSE(fs::exists(socket_path()));
}

TEST_F(BusCommand, ServeTakesOnlyVirtualBuses) {
  const CliRun serve = run("serve", {"bus", "serve", "socketcan:vcan0"});
  EXPECT_EQ(serve.exit_code, 2);
  EXPECT_PRED2(contains, serve.err, "is not a virtual bus");
}

// ------------------------------------------------------------------------------------ the manual

TEST_F(BusCommand, EverySubcommandHasHelpWithExamples) {
  for (const std::string command : {"serve", "record", "replay"}) {
    SCOPED_TRACE(command);
    const CliRun help = run("help-" + command, {"bus", command, "--help"});
    EXPECT_EQ(help.exit_code, 0) << help.err;
    EXPECT_PRED2(contains, help.out, "Examples:");
    EXPECT_PRED2(contains, help.out, "legbench bus " + command + " ");
    EXPECT_PRED2(contains, help.out, "Exit status:");
  }
  const CliRun bus_help = run("help-bus", {"bus", "--help"});
  EXPECT_EQ(bus_help.exit_code, 0);
  EXPECT_PRED2(contains, bus_help.out, "socketcan:IF");
  EXPECT_PRED2(contains, bus_help.out, "virtual:PATH");
}

TEST_F(BusCommand, UnknownFlagsAndMissingArgumentsExitTwo) {
  EXPECT_EQ(run("a", {"bus", "serve", "virtual:" + socket_path(), "--no-such-flag"}).exit_code, 2);
  EXPECT_EQ(run("b", {"bus", "record", "virtual:" + socket_path(), "--out", path("x.log"), "--bogus"}).exit_code, 2);
  EXPECT_EQ(run("c", {"bus", "replay", path("x.log"), "--bus", "virtual:x", "--fast", "--realtime"}).exit_code, 2);
  EXPECT_EQ(run("d", {"bus", "record", "virtual:" + socket_path()}).exit_code, 2);  // no --out
  EXPECT_EQ(run("e", {"bus", "record", "virtual:x", "--out", path("x.log"), "--count", "0"}).exit_code, 2);
  EXPECT_EQ(run("f", {"bus", "serve", "virtual:" + socket_path(), "--bitrate", "2000000"}).exit_code, 2);
  EXPECT_EQ(run("g", {"bus"}).exit_code, 2);
  EXPECT_FALSE(fs::exists(socket_path()));
}

}  // namespace
}  // namespace legbench::commands
