// `legbench run` when the world is against it, as the built binary (real processes, real frames on
// the embedded virtual bus, lockstep): a file-size limit that the recording runs into in the middle of
// the run (RLIMIT_FSIZE, as a full disk: every write beyond it fails with EFBIG) and from the start; a
// run the bench refuses (exit 2) leaves no folder; stale sockets of a killed embedded daemon are removed.

#include <fcntl.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace {

namespace fs = std::filesystem;
using legbench::test::CliRun;
using legbench::test::read_file;
using legbench::test::shell_quote;

constexpr const char* kScenario = "scenarios/acceptance_gait.yaml";

std::vector<fs::path> run_folders(const fs::path& out) {
  std::vector<fs::path> folders;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(out, ec)) folders.push_back(entry.path());
  return folders;
}

// `legbench ARGS` with its files limited to `limit_blocks` x 512 bytes (dash's `ulimit -f`) and SIGXFSZ
// ignored, so that a write beyond the limit fails with EFBIG as on a full disk. Its stdout and stderr
// reach the test through a pipe (the limit does not apply to pipes); the exit status is the last line.
CliRun run_with_file_size_limit(const std::string& args, int limit_blocks, const fs::path& capture_dir) {
  const std::string command = "cd " + shell_quote(LEGBENCH_SOURCE_DIR) + " && (ulimit -f " + std::to_string(limit_blocks) +
                              " && trap '' XFSZ && " + shell_quote(LEGBENCH_CLI) + " " + args +
                              "; echo \"legbench-exit=$?\") 2>&1 | cat";
  CliRun run = legbench::test::run_command(command, capture_dir);
  const std::size_t at = run.out.rfind("legbench-exit=");
  run.exit_code = at == std::string::npos ? -1 : std::stoi(run.out.substr(at + 14));
  return run;
}

std::size_t commas(const std::string& line) { return static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')); }

class RunRobustness : public ::testing::Test {
 protected:
  legbench::test::TestDirectory dir_{"legbench_robust_"};
  fs::path out() const { return dir_.dir() / "out"; }
  std::string run_args(const std::string& extra = "") const {
    return std::string("run ") + kScenario + " --lockstep --cycles 1 --no-dds --out " + shell_quote(out().string()) + extra;
  }
};

TEST_F(RunRobustness, AFileSizeLimitHitInTheMiddleStopsTheLegAndTheReportSaysWhatWasLost) {
  // 800 blocks = 400 KB: samples.csv and bus.log of a 1-cycle acceptance run grow past it within the
  // gait (about 300 bytes a row, 500 rows a second; the bus log faster), the reports stay under it.
  const CliRun run = run_with_file_size_limit(run_args(), 800, dir_.dir());
  ASSERT_EQ(run.exit_code, 3) << run.out;
  const std::vector<fs::path> folders = run_folders(out());
  ASSERT_EQ(folders.size(), 1u);
  const fs::path folder = folders.front();
  const nlohmann::json report = nlohmann::json::parse(read_file(folder / "summary.json"));
  EXPECT_EQ(report["stop"]["reason"], "recording_failed") << report["stop"].dump();
  EXPECT_EQ(report["verdict"]["passed"], false);
  bool complete_check = false;
  for (const auto& c : report["verdict"]["checks"]) {
    if (c["name"] != "recording_complete") continue;
    complete_check = true;
    EXPECT_EQ(c["passed"], false);
    EXPECT_GT(c["measured"].get<double>(), 0.0) << "counts what was lost";
  }
  EXPECT_TRUE(complete_check) << report["verdict"].dump(2);
  // The losses name the file, how many, and why.
  ASSERT_FALSE(report["recording"]["losses"].empty()) << report["recording"].dump(2);
  for (const auto& loss : report["recording"]["losses"]) {
    EXPECT_FALSE(loss["file"].get<std::string>().empty());
    EXPECT_FALSE(loss["unit"].get<std::string>().empty());
  }
  EXPECT_NE(report["recording"]["losses"].dump().find("File too large"), std::string::npos) << report["recording"].dump(2);
  EXPECT_NE(run.out.find("NOT RECORDED"), std::string::npos) << run.out;
  EXPECT_NE(read_file(folder / "report.md").find("The recording is incomplete"), std::string::npos);
  // What is on disk is whole: every row of samples.csv has the header's columns, bus.log ends with a line.
  std::istringstream samples(read_file(folder / "samples.csv"));
  std::string header;
  ASSERT_TRUE(std::getline(samples, header));
  std::size_t rows = 0;
  for (std::string line; std::getline(samples, line); ++rows) ASSERT_EQ(commas(line), commas(header)) << "row " << rows;
  EXPECT_EQ(report["recording"]["rows"].get<std::size_t>(), rows) << "the rows the report counts are the rows on disk";
  const std::string bus_log = read_file(folder / "bus.log");
  ASSERT_FALSE(bus_log.empty());
  EXPECT_EQ(bus_log.back(), '\n');
  EXPECT_FALSE(fs::exists(folder / "summary.json.tmp"));
}

TEST_F(RunRobustness, NoRoomForAnythingIsASafeStopAtOnceAndSaysSoWithoutA0ByteSummary) {
  const CliRun run = run_with_file_size_limit(run_args(), 0, dir_.dir());
  EXPECT_EQ(run.exit_code, 3) << run.out;
  EXPECT_NE(run.out.find("summary.json: cannot write the run report"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("the run's outcome is not on disk"), std::string::npos) << run.out;
  // The supervisor stopped the run before the drives were enabled: nothing moved without a recording.
  EXPECT_TRUE(std::regex_search(run.out, std::regex(R"(0\.0[0-9]+ s supervisor: a file of the run's recording could not be written)")))
      << run.out;
  for (const fs::path& folder : run_folders(out())) {
    EXPECT_FALSE(fs::exists(folder / "summary.json")) << "a summary.json that could not be written must not be there at all";
    EXPECT_FALSE(fs::exists(folder / "summary.json.tmp"));
  }
}

TEST_F(RunRobustness, ARunTheBusLoadCheckRefusesLeavesNoFolder) {
  const std::string bench = dir_.write("bench.yaml", "sync_period_ms: 1\n");
  const CliRun run = legbench::test::run_legbench(run_args(" --quiet --config " + shell_quote(bench)), dir_.dir());
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("bus load"), std::string::npos) << run.err;
  EXPECT_TRUE(run_folders(out()).empty()) << "a refused run leaves no folder (docs/run.md)";
}

TEST_F(RunRobustness, ADriveSilentFromTheStartIsRefusedAndLeavesNoFolder) {
  const CliRun run = legbench::test::run_legbench(run_args(" --quiet --fault knee:silent"), dir_.dir());
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("boot-up"), std::string::npos) << run.err;
  EXPECT_TRUE(run_folders(out()).empty());
}

// A UNIX socket file at `path` with nobody serving it, as a killed hub leaves it.
void leave_socket_file(const fs::path& path) {
  const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  const std::string text = path.string();
  ASSERT_LT(text.size(), sizeof address.sun_path);
  std::copy(text.begin(), text.end(), address.sun_path);
  ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0) << path;
  ::close(fd);
}

TEST_F(RunRobustness, AnEmbeddedRunRemovesTheSocketsADeadDaemonLeftAndKeepsALiveOnes) {
  // A PID that is certainly dead: a child that has exited and been reaped.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(0);
  ASSERT_EQ(::waitpid(child, nullptr, 0), child);
  const fs::path tmp = fs::temp_directory_path();
  const fs::path dead = tmp / ("legbench-" + std::to_string(child) + "-0.sock");
  const fs::path dead_ctl = tmp / ("legbench-" + std::to_string(child) + "-0.sock.ctl");
  const fs::path live = tmp / ("legbench-" + std::to_string(::getpid()) + "-7.sock");  // this test lives
  for (const fs::path& p : {dead, dead_ctl, live}) {
    fs::remove(p);
    leave_socket_file(p);
    ASSERT_TRUE(fs::exists(p));
  }
  const std::string bench = dir_.write("bench.yaml", "sync_period_ms: 1\n");  // refused at once, after the bench is up
  (void)legbench::test::run_legbench(run_args(" --quiet --config " + shell_quote(bench)), dir_.dir());
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_FALSE(fs::exists(dead_ctl));
  EXPECT_TRUE(fs::exists(live)) << "the socket of a live process is not ours to remove";
  fs::remove(live);
}

TEST_F(RunRobustness, AKilledEmbeddedDaemonsSocketsAreGoneAfterTheNextRun) {
  // A real daemon in real time (a 10-cycle gait: long enough), a child of this test so that it is
  // reaped here once killed with SIGKILL, after its hub is up.
  const std::string out_dir = out().string();
  const pid_t daemon = ::fork();
  ASSERT_GE(daemon, 0);
  if (daemon == 0) {
    if (::chdir(LEGBENCH_SOURCE_DIR) != 0) ::_exit(127);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDOUT_FILENO);
    ::dup2(null, STDERR_FILENO);
    ::execl(LEGBENCH_CLI, LEGBENCH_CLI, "run", kScenario, "--no-dds", "--quiet", "--out", out_dir.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const fs::path socket = fs::temp_directory_path() / ("legbench-" + std::to_string(daemon) + "-0.sock");
  for (int i = 0; i < 1200 && !fs::exists(socket); ++i) ::usleep(50'000);  // not a timing assertion: a wait
  const bool started = fs::exists(socket);
  ::kill(daemon, SIGKILL);
  ASSERT_EQ(::waitpid(daemon, nullptr, 0), daemon);
  ASSERT_TRUE(started) << socket;
  ASSERT_TRUE(fs::exists(socket)) << "a killed daemon cannot remove its sockets (the case under test)";
  const std::string bench = dir_.write("bench.yaml", "sync_period_ms: 1\n");
  (void)legbench::test::run_legbench(run_args(" --quiet --config " + shell_quote(bench)), dir_.dir());
  EXPECT_FALSE(fs::exists(socket));
  EXPECT_FALSE(fs::exists(socket.string() + ".ctl"));
}

}  // namespace

namespace {

// Numbers that would make a run that never ends or a plant that blows up are refused at load, with the
// file, line, column and key (exit 2), and no folder.
struct OutOfRange {
  const char* name;
  const char* flag;  // --config or --plant
  const char* file_text;
  const char* key;
};

class RunRefusesOutOfRange : public ::testing::TestWithParam<OutOfRange> {
 protected:
  legbench::test::TestDirectory dir_{"legbench_range_"};
};

TEST_P(RunRefusesOutOfRange, AtLoadWithFileLineAndKey) {
  const OutOfRange& c = GetParam();
  const std::string file = dir_.write("input.yaml", c.file_text);
  const fs::path out = dir_.dir() / "out";
  const CliRun run = legbench::test::run_legbench(std::string("run ") + kScenario + " --lockstep --cycles 1 --no-dds --quiet " + c.flag +
                                                      " " + shell_quote(file) + " --out " + shell_quote(out.string()),
                                                  dir_.dir());
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find(file + ":2:"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find(c.key), std::string::npos) << run.err;
  EXPECT_TRUE(run_folders(out).empty());
}

INSTANTIATE_TEST_SUITE_P(
    Inputs, RunRefusesOutOfRange,
    ::testing::Values(OutOfRange{"ramp_that_never_ends", "--config", "limits:\n  ramp_speed_deg_per_s: 1e-300\n", "limits.ramp_speed_deg_per_s"},
                      OutOfRange{"tiny_hard_margin", "--config", "limits:\n  hard_margin_deg: 1e-300\n", "limits.hard_margin_deg"},
                      OutOfRange{"huge_gravity", "--plant", "parameters:\n  gravity_mps2: 1e10\n", "parameters.gravity_mps2"},
                      OutOfRange{"huge_friction", "--plant", "parameters:\n  contact: {static_friction: 1e12, dynamic_friction: 1e12}\n",
                                 "parameters.contact.static_friction"}),
    [](const ::testing::TestParamInfo<OutOfRange>& info) { return std::string(info.param.name); });

TEST(RunRefusesAGround, AboveTheFootAtLoad) {
  legbench::test::TestDirectory dir("legbench_ground_");
  std::string text = read_file(fs::path(LEGBENCH_SOURCE_DIR) / kScenario);
  const std::size_t at = text.find("ground_y_m: -0.946");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 18, "ground_y_m: -0.2");
  const std::string file = dir.write("ground.yaml", text);
  const CliRun run = legbench::test::run_legbench("run " + shell_quote(file) + " --lockstep --cycles 1 --no-dds --quiet --out " +
                                                      shell_quote((dir.dir() / "out").string()),
                                                  dir.dir());
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("contact.ground_y_m"), std::string::npos) << run.err;
}

}  // namespace
