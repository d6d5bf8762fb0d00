// `legbench dashboard` as a process, flooded with connections held open (issue 13): over its
// connection cap, and out of file descriptors (a low RLIMIT_NOFILE, through prlimit(1)). It must
// not spin meanwhile (its CPU time, from /proc, over a period of the flood) and must serve new
// clients once the flood is gone. Real sockets, the real binary; no times asserted, only a generous
// share of the wall time the test measured itself.

#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <legbench/bench/commands/child_process.h>
#include "tests/support/raw_connection.h"
#include "tests/support/test_directory.h"

namespace legbench::test {
namespace {

namespace fs = std::filesystem;
using commands::ChildProcess;
using namespace std::chrono_literals;

constexpr auto kStartTimeout = 60s;
constexpr auto kServeTimeout = 60s;   // for the server to serve again once the flood is gone
constexpr int kFloodConnections = 300;
constexpr auto kMeasuredPeriod = 3s;
// A server that waits uses next to nothing (measured: ~0.01 s of CPU per s); one that spins on
// accept() uses a whole core whenever it gets one. A quarter is far from both, even on a loaded
// machine where the spinning server would get less than its core.
constexpr double kMostCpuShare = 0.25;

// utime + stime of a process, in seconds (/proc/<pid>/stat, fields 14 and 15).
double cpu_seconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream fields(stat.substr(stat.rfind(')') + 2));  // after "(comm) "
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> field; ++i) {
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

// The status of GET /api/live on a connection of its own; 0 for none (refused, reset, no answer yet).
int status_now(std::uint16_t port, std::chrono::milliseconds timeout) {
  try {
    RawConnection c(port);
    c.send("GET /api/live HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
    return http_status(c.read_some(12, timeout));
  } catch (const std::runtime_error&) {
    return 0;
  }
}

class DashboardFlood : public ::testing::Test {
 protected:
  // `legbench dashboard` with `args`, through `wrapper` (e.g. prlimit), on any free port.
  void start(const std::vector<std::string>& wrapper, const std::vector<std::string>& args) {
    std::vector<std::string> argv = wrapper;
    for (const std::string& a : std::vector<std::string>{LEGBENCH_CLI, "dashboard", "--port", "0", "--port-file",
                                                         dir_.path("port"), "--runs", dir_.path("runs"), "--quiet"}) {
      argv.push_back(a);
    }
    argv.insert(argv.end(), args.begin(), args.end());
    dashboard_ = std::make_unique<ChildProcess>(argv, dir_.path("dashboard.out"), dir_.path("dashboard.err"));
    const auto deadline = std::chrono::steady_clock::now() + kStartTimeout;
    std::string port;
    while ((port = read_file(dir_.path("port"))).empty()) {
      ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "no port file; stderr:\n" << err();
      std::this_thread::sleep_for(50ms);
    }
    port_ = static_cast<std::uint16_t>(std::stoi(port));
  }
  std::string err() const { return read_file(dir_.path("dashboard.err")); }

  void flood() {
    for (int i = 0; i < kFloodConnections; ++i) flood_.push_back(std::make_unique<RawConnection>(port_));
  }

  // The server's share of CPU over kMeasuredPeriod of wall time, both measured here.
  double cpu_share_while_flooded() const {
    std::this_thread::sleep_for(500ms);  // the flood's first wave taken
    const double cpu0 = cpu_seconds(dashboard_->pid());
    const auto t0 = std::chrono::steady_clock::now();
    std::this_thread::sleep_for(kMeasuredPeriod);
    const double cpu1 = cpu_seconds(dashboard_->pid());
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return (cpu1 - cpu0) / wall;
  }

  // After the flood has closed, a new client is served (200) within kServeTimeout.
  ::testing::AssertionResult serves_again() const {
    const auto deadline = std::chrono::steady_clock::now() + kServeTimeout;
    int status = 0;
    while ((status = status_now(port_, 5s)) != 200 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(50ms);
    }
    if (status == 200) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "last status " << status << "; stderr:\n" << err();
  }

  TestDirectory dir_{"legbench_dashboard_flood_"};
  std::unique_ptr<ChildProcess> dashboard_;
  std::uint16_t port_ = 0;
  std::vector<std::unique_ptr<RawConnection>> flood_;
};

TEST_F(DashboardFlood, OverItsCapItRefusesQuicklyAndDoesNotSpin) {
  ASSERT_NO_FATAL_FAILURE(start({}, {"--domain", "81", "--max-connections", "16"}));
  flood();
  const double share = cpu_share_while_flooded();
  std::printf("[ flood    ] %d connections held, cap 16: the server used %.3f s of CPU per s\n", kFloodConnections, share);
  EXPECT_LT(share, kMostCpuShare);
  // A new client meanwhile is answered at once, with a 503, not left hanging.
  EXPECT_EQ(status_now(port_, 20s), 503);
  flood_.clear();
  EXPECT_TRUE(serves_again());
}

TEST_F(DashboardFlood, OutOfFileDescriptorsItWaitsWithoutSpinningAndRecovers) {
  const fs::path prlimit = commands::find_on_path("prlimit");
  if (prlimit.empty()) GTEST_SKIP() << "no prlimit (util-linux) on PATH";
  // 64 descriptors: DDS and the listening socket take some; the cap (1000) is never reached.
  ASSERT_NO_FATAL_FAILURE(start({prlimit.string(), "--nofile=64:64", "--"}, {"--domain", "82", "--max-connections", "1000"}));
  flood();
  const double share = cpu_share_while_flooded();
  std::printf("[ flood    ] %d connections held, 64 descriptors: the server used %.3f s of CPU per s\n",
              kFloodConnections, share);
  EXPECT_NE(err().find("out of file descriptors"), std::string::npos) << "the flood did not exhaust them:\n" << err();
  EXPECT_LT(share, kMostCpuShare);
  flood_.clear();
  EXPECT_TRUE(serves_again());
}

}  // namespace
}  // namespace legbench::test
