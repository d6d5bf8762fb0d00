// `legbench serve`, `submit` and `status` as a lab uses them: real processes on a random DDS domain —
// the service on its embedded emulator, CI's submits, a person's Ctrl-C, systemd's SIGTERM. Waits are
// bounded only so that a failing test cannot hang; no test asserts how long anything takes.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include <legbench/drivers/can/hub_control.h>
#include "tests/support/background_process.h"
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace legbench {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using test::BackgroundProcess;
using test::CliRun;
using test::shell_quote;

std::string cli() { return shell_quote(LEGBENCH_CLI); }
std::string scenario(const std::string& name) { return shell_quote(std::string(LEGBENCH_SOURCE_DIR) + "/scenarios/" + name); }

// The service, on its embedded emulator, in a process of its own.
class Service {
 public:
  Service(const fs::path& dir, std::uint32_t domain, const std::string& env = "", const std::string& name = "serve")
      : out_(dir / "runs"), domain_(domain) {
    process_ = std::make_unique<BackgroundProcess>(
        (env.empty() ? "" : "env " + env + " ") + cli() + " serve --domain " + std::to_string(domain) + " --out " + shell_quote(out_.string()), dir, name);
  }
  // Ready for requests: the log says the drives are watched (the request would wait in the queue
  // otherwise; this only keeps a test's first submit from counting the service's start-up time).
  bool wait_until_idle() { return process_->wait_for_output("bench idle", 60000ms); }
  BackgroundProcess& process() { return *process_; }
  const fs::path& out() const { return out_; }
  std::uint32_t domain() const { return domain_; }
  std::string submit_args() const { return " --domain " + std::to_string(domain_); }

 private:
  fs::path out_;
  std::uint32_t domain_;
  std::unique_ptr<BackgroundProcess> process_;
};

CliRun submit(const Service& service, const std::string& args, const fs::path& capture) {
  return test::run_command(cli() + " submit " + args + service.submit_args() + " --timeout 60", capture);
}

std::vector<nlohmann::json> summaries(const fs::path& out) {
  std::vector<nlohmann::json> all;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(out, ec)) {
    const std::string text = test::read_file(entry.path() / "summary.json");
    if (!text.empty()) all.push_back(nlohmann::json::parse(text));
  }
  return all;
}

TEST(BenchService, RunsRequestsAsLegbenchRunWouldAndRecoversAfterASafeStop) {
  const test::TestDirectory dir("service_runs_");
  Service service(dir.dir(), test::process_test_domain());
  ASSERT_TRUE(service.wait_until_idle()) << service.process().err();

  const CliRun pass = submit(service, scenario("acceptance_gait.yaml") + " --lockstep --cycles 2", dir.dir());
  EXPECT_EQ(pass.exit_code, 0) << pass.err << pass.out;
  EXPECT_NE(pass.out.find("PASS"), std::string::npos) << pass.out;  // the verdict table, as `legbench run` prints it
  EXPECT_NE(pass.out.find("run folder"), std::string::npos) << pass.out;

  const CliRun fault =
      submit(service, scenario("acceptance_gait.yaml") + " --lockstep --cycles 2 --fault knee:following-error@1.0", dir.dir());
  EXPECT_EQ(fault.exit_code, 3) << fault.err << fault.out;

  const CliRun again = submit(service, scenario("acceptance_gait.yaml") + " --lockstep --cycles 2", dir.dir());
  EXPECT_EQ(again.exit_code, 0) << again.err << again.out;

  // Each run has the run folder `legbench run` leaves: its summary, its report, its verdict.
  const auto runs = summaries(service.out());
  ASSERT_EQ(runs.size(), 3u);
  int safe_stops = 0;
  for (const auto& s : runs) {
    EXPECT_EQ(s["mode"], "lockstep");
    if (!s["stop"].is_null()) ++safe_stops;
  }
  EXPECT_EQ(safe_stops, 1);

  service.process().terminate();
  EXPECT_EQ(service.process().wait_for_exit(60000ms), 0) << service.process().err();
}

TEST(BenchService, RefusesABadScenarioWithItsLocationAndStaysUp) {
  const test::TestDirectory dir("service_bad_");
  const fs::path bad = dir.dir() / "bad_gait.yaml";
  {
    std::ofstream out(bad);
    out << test::read_file(std::string(LEGBENCH_SOURCE_DIR) + "/scenarios/acceptance_gait.yaml") << "\nno_such_key: 3\n";
  }
  Service service(dir.dir(), test::process_test_domain());
  ASSERT_TRUE(service.wait_until_idle()) << service.process().err();
  const CliRun refused = submit(service, shell_quote(bad.string()) + " --lockstep", dir.dir());
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("refused"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find(bad.string() + ":"), std::string::npos) << refused.err;  // FILE:LINE:COL
  EXPECT_NE(refused.err.find("no_such_key"), std::string::npos) << refused.err;
  EXPECT_TRUE(summaries(service.out()).empty());  // nothing moved, no run folder

  const CliRun status = test::run_command(cli() + " status --domain " + std::to_string(service.domain()), dir.dir());
  EXPECT_EQ(status.exit_code, 0) << status.err;
  EXPECT_NE(status.out.find("idle"), std::string::npos) << status.out;
  // Between runs the drives are watched: seen, pre-operational, never enabled.
  EXPECT_NE(status.out.find("pre-operational"), std::string::npos) << status.out;
  EXPECT_EQ(status.out.find("Operation enabled"), std::string::npos) << status.out;
  EXPECT_EQ(status.out.find("not seen"), std::string::npos) << status.out;
}

TEST(BenchService, TakesTwoRequestsAtOnceOneAfterTheOther) {
  const test::TestDirectory dir("service_two_");
  Service service(dir.dir(), test::process_test_domain());
  ASSERT_TRUE(service.wait_until_idle()) << service.process().err();
  const std::string args = scenario("acceptance_gait.yaml") + " --lockstep --cycles 2" + service.submit_args() + " --timeout 60";
  BackgroundProcess first(cli() + " submit " + args, dir.dir(), "first");
  BackgroundProcess second(cli() + " submit " + args, dir.dir(), "second");
  EXPECT_EQ(first.wait_for_exit(300000ms), 0) << first.err();
  EXPECT_EQ(second.wait_for_exit(300000ms), 0) << second.err();
  // One waited in the queue for the other.
  const bool one_queued = first.err().find("queue position 1") != std::string::npos ||
                          second.err().find("queue position 1") != std::string::npos;
  EXPECT_TRUE(one_queued) << first.err() << second.err();
  const auto runs = summaries(service.out());
  ASSERT_EQ(runs.size(), 2u);
  // One at a time: the later run started after the earlier one ended (whole seconds: not before).
  std::vector<std::pair<std::string, std::string>> spans;
  for (const auto& s : runs) spans.emplace_back(s["started_utc"].get<std::string>(), s["ended_utc"].get<std::string>());
  std::sort(spans.begin(), spans.end());
  EXPECT_LE(spans[0].second, spans[1].first);
}

TEST(BenchService, CancelDropsAQueuedRequestAndStopsARunningOneSafely) {
  const test::TestDirectory dir("service_cancel_");
  Service service(dir.dir(), test::process_test_domain());
  ASSERT_TRUE(service.wait_until_idle()) << service.process().err();
  const std::string args = service.submit_args() + " --timeout 60";
  // A long real-time run (it is cancelled long before its end), then a request behind it.
  BackgroundProcess running(cli() + " submit " + scenario("acceptance_gait.yaml") + " --cycles 200" + args, dir.dir(), "running");
  ASSERT_TRUE(running.wait_for_output("started", 120000ms)) << running.err();
  BackgroundProcess queued(cli() + " submit " + scenario("acceptance_gait.yaml") + " --lockstep --cycles 1" + args, dir.dir(), "queued");
  ASSERT_TRUE(queued.wait_for_output("queue position 1", 60000ms)) << queued.err();
  queued.terminate();  // SIGTERM, as Ctrl-C: cancels its request
  EXPECT_EQ(queued.wait_for_exit(60000ms), 2) << queued.err();
  EXPECT_NE(queued.err().find("cancelled before it started"), std::string::npos) << queued.err();
  running.terminate();
  EXPECT_EQ(running.wait_for_exit(120000ms), 3) << running.err();  // a safe stop
  const auto runs = summaries(service.out());
  ASSERT_EQ(runs.size(), 1u);  // the queued one never ran
  EXPECT_FALSE(runs[0]["stop"].is_null());  // a safe stop, the report says why
}

TEST(BenchService, StopsOnSigtermWithASafeStopAndRefusesWhatWaits) {
  const test::TestDirectory dir("service_sigterm_");
  Service service(dir.dir(), test::process_test_domain());
  ASSERT_TRUE(service.wait_until_idle()) << service.process().err();
  const std::string args = service.submit_args() + " --timeout 60";
  BackgroundProcess running(cli() + " submit " + scenario("acceptance_gait.yaml") + " --cycles 200" + args, dir.dir(), "running");
  ASSERT_TRUE(running.wait_for_output("started", 120000ms)) << running.err();
  BackgroundProcess queued(cli() + " submit " + scenario("acceptance_gait.yaml") + " --lockstep" + args, dir.dir(), "queued");
  ASSERT_TRUE(queued.wait_for_output("queue position 1", 60000ms)) << queued.err();
  service.process().terminate();
  EXPECT_EQ(service.process().wait_for_exit(120000ms), 0) << service.process().err();
  EXPECT_EQ(running.wait_for_exit(60000ms), 3) << running.err();
  EXPECT_EQ(queued.wait_for_exit(60000ms), 2) << queued.err();
  EXPECT_NE(queued.err().find("service stopping"), std::string::npos) << queued.err();
}

TEST(BenchService, SubmitWithoutAServiceSaysSoWithinItsTimeout) {
  const test::TestDirectory dir("service_none_");
  const CliRun none = test::run_command(cli() + " submit " + scenario("acceptance_gait.yaml") + " --lockstep --timeout 1 --domain " +
                                            std::to_string(test::process_test_domain()),
                                        dir.dir());
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("no service answered"), std::string::npos) << none.err;
  const CliRun status =
      test::run_command(cli() + " status --timeout 1 --domain " + std::to_string(test::process_test_domain()), dir.dir());
  EXPECT_EQ(status.exit_code, 2);
}

// systemd's notify protocol, on a datagram socket the test owns as NOTIFY_SOCKET.
TEST(BenchService, TellsSystemdItIsReadyItsStatusAndItsWatchdog) {
  const test::TestDirectory dir("service_notify_");
  const std::string path = "/tmp/lb-notify-" + std::to_string(::getpid()) + ".sock";
  ::unlink(path.c_str());
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::snprintf(address.sun_path, sizeof address.sun_path, "%s", path.c_str());
  ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
  timeval timeout{1, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);

  Service service(dir.dir(), test::process_test_domain(), "NOTIFY_SOCKET=" + path + " WATCHDOG_USEC=400000");
  std::string received;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  auto has = [&](const char* what) { return received.find(what) != std::string::npos; };
  while (std::chrono::steady_clock::now() < deadline && !(has("READY=1") && has("STATUS=idle") && has("WATCHDOG=1"))) {
    char buffer[4096];
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n > 0) received.append(buffer, static_cast<std::size_t>(n)).append("\n");
  }
  EXPECT_TRUE(has("READY=1")) << received;
  EXPECT_TRUE(has("STATUS=idle")) << received;
  EXPECT_TRUE(has("WATCHDOG=1")) << received;
  service.process().terminate();
  EXPECT_EQ(service.process().wait_for_exit(60000ms), 0);
  for (int i = 0; i < 20 && !has("STOPPING=1"); ++i) {
    char buffer[4096];
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n > 0) received.append(buffer, static_cast<std::size_t>(n)).append("\n");
  }
  EXPECT_TRUE(has("STOPPING=1")) << received;
  ::close(fd);
  ::unlink(path.c_str());
}

// A service killed during a run (kill -9: no safe stop, no clean-up): a service started again brings its
// drives up afresh and the next request passes.
TEST(BenchService, ARestartedServiceRunsAgainAfterBeingKilledDuringARun) {
  const test::TestDirectory dir("service_kill_");
  const std::uint32_t domain = test::process_test_domain();
  {
    Service service(dir.dir(), domain, "", "serve_killed");
    ASSERT_TRUE(service.wait_until_idle()) << service.process().err();
    BackgroundProcess running(cli() + " submit " + scenario("acceptance_gait.yaml") + " --cycles 200" + service.submit_args() +
                                  " --timeout 60",
                              dir.dir(), "running");
    ASSERT_TRUE(running.wait_for_output("started", 120000ms)) << running.err();
    service.process().kill();
    EXPECT_EQ(service.process().wait_for_exit(60000ms), -1);
    running.kill();  // it would wait for the lost service's lease to end; what it says then is not this test's
  }
  Service again(dir.dir(), domain, "", "serve_again");
  ASSERT_TRUE(again.wait_until_idle()) << again.process().err();
  const CliRun pass = submit(again, scenario("acceptance_gait.yaml") + " --lockstep --cycles 1", dir.dir());
  EXPECT_EQ(pass.exit_code, 0) << pass.err << pass.out;
}


// Operator arm (a real bench needs it; --require-arm asks for it on the emulated one): a requested run
// waits, "armed?" in the queue, until `legbench arm ID` on the bench host through the arm socket.
TEST(BenchService, ARequestedRunWaitsUntilAnOperatorArmsIt) {
  const test::TestDirectory dir("service_arm_");
  const std::uint32_t domain = test::process_test_domain();
  const std::string socket = (dir.dir() / "arm.sock").string();
  BackgroundProcess service(cli() + " serve --require-arm --arm-socket " + shell_quote(socket) + " --domain " +
                                std::to_string(domain) + " --out " + shell_quote((dir.dir() / "runs").string()),
                            dir.dir(), "serve");
  ASSERT_TRUE(service.wait_for_output("bench idle", 60000ms)) << service.err();
  struct stat info {};
  ASSERT_EQ(::stat(socket.c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0660u);  // only its owner and group may connect

  BackgroundProcess waiting(cli() + " submit " + scenario("acceptance_gait.yaml") + " --lockstep --cycles 1 --domain " +
                                std::to_string(domain) + " --timeout 60",
                            dir.dir(), "submit");
  ASSERT_TRUE(waiting.wait_for_output("waiting to be armed", 60000ms)) << waiting.err();
  const CliRun status = test::run_command(cli() + " status --domain " + std::to_string(domain), dir.dir());
  EXPECT_NE(status.out.find("armed?"), std::string::npos) << status.out;
  std::this_thread::sleep_for(500ms);
  EXPECT_FALSE(waiting.wait_for_exit(0ms).has_value());  // not started without an arm
  EXPECT_TRUE(summaries(dir.dir() / "runs").empty());

  const CliRun wrong = test::run_command(cli() + " arm no-such-request --socket " + shell_quote(socket), dir.dir());
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_NE(wrong.err.find("no request no-such-request is waiting"), std::string::npos) << wrong.err;

  // The request's id, as the queue lists it.
  const std::string marker = "request ";
  const std::string err = waiting.err();
  const std::size_t at = err.find(marker);
  ASSERT_NE(at, std::string::npos) << err;
  const std::string id = err.substr(at + marker.size(), err.find(' ', at + marker.size()) - at - marker.size());
  const CliRun armed = test::run_command(cli() + " arm " + shell_quote(id) + " --socket " + shell_quote(socket), dir.dir());
  EXPECT_EQ(armed.exit_code, 0) << armed.err;
  EXPECT_EQ(waiting.wait_for_exit(120000ms), 0) << waiting.err();
  EXPECT_NE(service.err().find("armed by"), std::string::npos) << service.err();
  service.terminate();
  EXPECT_EQ(service.wait_for_exit(60000ms), 0);
}

// Between runs on a bus of its own (a `legbench bus serve` hub with `legbench emulate` on it), the watch
// reports the bus's state and its controller's error counters as error frames tell them.
TEST(BenchService, ShowsTheBussErrorStateAndCountersBetweenRuns) {
  const test::TestDirectory dir("service_bus_errors_");
  const std::string socket = "/tmp/lb-svcerr-" + std::to_string(::getpid()) + ".sock";
  const std::string bus = "virtual:" + socket;
  BackgroundProcess hub(cli() + " bus serve " + shell_quote(bus) + " --quiet", dir.dir(), "hub");
  for (int i = 0; i < 400 && !fs::exists(socket); ++i) std::this_thread::sleep_for(50ms);
  ASSERT_TRUE(fs::exists(socket)) << hub.err();
  BackgroundProcess drives(cli() + " emulate --bus " + shell_quote(bus), dir.dir(), "emulate");
  ASSERT_TRUE(drives.wait_for_output("emulating knee", 60000ms)) << drives.err();
  const std::uint32_t domain = test::process_test_domain();
  BackgroundProcess service(cli() + " serve --bus " + shell_quote(bus) + " --domain " + std::to_string(domain) + " --out " +
                                shell_quote((dir.dir() / "runs").string()),
                            dir.dir(), "serve");
  ASSERT_TRUE(service.wait_for_output("bench idle", 60000ms)) << service.err();
  const std::string status_command = cli() + " status --domain " + std::to_string(domain);
  const CliRun before = test::run_command(status_command, dir.dir());
  EXPECT_NE(before.out.find("error-active, TEC/REC not reported"), std::string::npos) << before.out;

  can::HubControl control(can::control_socket_path(socket));
  ASSERT_EQ(control.command("error-frame class=cnt tx-errors=130 rx-errors=7"), "ok");
  std::string shown;
  for (int i = 0; i < 100 && shown.find("TEC 130 REC 7") == std::string::npos; ++i) {
    std::this_thread::sleep_for(100ms);
    shown = test::run_command(status_command, dir.dir()).out;
  }
  EXPECT_NE(shown.find("error-passive, TEC 130 REC 7"), std::string::npos) << shown;
  service.terminate();
  EXPECT_EQ(service.wait_for_exit(60000ms), 0);
  drives.terminate();
  hub.terminate();
}

}  // namespace
}  // namespace legbench
