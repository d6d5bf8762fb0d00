// The real bench, emulated: drives on a bus of their own (`legbench emulate` in real time on a
// `legbench bus serve` hub) and `legbench serve` on that bus, as on the lab's bench PC. Killed during a
// run (kill -9: no safe stop), the service leaves the drives to themselves: they fault on the master's
// silence (heartbeat 8130h / RPDO 8250h) and disable. A service started again finds them in Fault, resets
// them (an emulated bus needs no person) and enables them for the next request. Real time, so alone on
// the machine (RUN_SERIAL); the test asserts what the drives and the service do, not the run's timing.

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "tests/support/background_process.h"
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace {

namespace fs = std::filesystem;
namespace test = legbench::test;
using namespace std::chrono_literals;
using test::BackgroundProcess;
using test::shell_quote;

std::string cli() { return shell_quote(LEGBENCH_CLI); }
std::string scenario(const std::string& name) { return shell_quote(std::string(LEGBENCH_SOURCE_DIR) + "/scenarios/" + name); }

TEST(ServiceOnARealBench, DrivesDisableThemselvesWhenTheServiceDiesAndARestartedOneRecoversThem) {
  const test::TestDirectory dir("service_realbench_");
  const std::string socket = "/tmp/lb-svc-" + std::to_string(::getpid()) + ".sock";
  const std::string bus = "virtual:" + socket;
  BackgroundProcess hub(cli() + " bus serve " + shell_quote(bus) + " --quiet", dir.dir(), "hub");
  ASSERT_TRUE(hub.started());
  for (int i = 0; i < 400 && !fs::exists(socket); ++i) std::this_thread::sleep_for(50ms);
  ASSERT_TRUE(fs::exists(socket)) << hub.err();
  BackgroundProcess drives(cli() + " emulate --bus " + shell_quote(bus) + " --scenario " + scenario("acceptance_gait.yaml"),
                           dir.dir(), "emulate");
  ASSERT_TRUE(drives.wait_for_output("emulating knee", 60000ms)) << drives.err();
  const std::uint32_t domain = test::process_test_domain();
  const std::string service_command = cli() + " serve --bus " + shell_quote(bus) + " --domain " + std::to_string(domain) +
                                      " --out " + shell_quote((dir.dir() / "runs").string());
  const std::string submit = cli() + " submit " + scenario("acceptance_gait.yaml") + " --domain " + std::to_string(domain) +
                             " --timeout 60";
  {
    BackgroundProcess service(service_command, dir.dir(), "serve_killed");
    ASSERT_TRUE(service.wait_for_output("bench idle", 60000ms)) << service.err();
    BackgroundProcess running(submit + " --cycles 200", dir.dir(), "running");
    ASSERT_TRUE(drives.wait_for_output("ankle_ie (node 3): CiA 402 Operation enabled", 180000ms)) << drives.err() << running.err();
    service.kill();
    EXPECT_EQ(service.wait_for_exit(60000ms), -1);
    running.kill();  // it would wait out the lost service's lease; what it says then is not this test's
    // Left alone, the drives fault on the master's silence, and a faulted drive is disabled.
    EXPECT_TRUE(drives.wait_for_output("FAULT, EMCY", 60000ms)) << drives.err();
  }
  const std::size_t before_restart = drives.err().size();
  BackgroundProcess service(service_command, dir.dir(), "serve_again");
  EXPECT_TRUE(service.wait_for_output("fault reset", 60000ms)) << service.err();
  ASSERT_TRUE(service.wait_for_output("bench idle", 60000ms)) << service.err();
  const test::CliRun status = test::run_command(cli() + " status --domain " + std::to_string(domain), dir.dir());
  EXPECT_EQ(status.exit_code, 0) << status.err;
  EXPECT_EQ(status.out.find("Fault"), std::string::npos) << status.out;
  // The next request is taken, and brings the drives up from where the reset left them.
  const test::CliRun next = test::run_command(submit + " --cycles 1", dir.dir());
  EXPECT_NE(next.exit_code, 2) << next.err << next.out;
  // Not stopped by a fault left over from the kill (a loaded machine may stop it on timing: not judged here).
  EXPECT_EQ(next.out.find("SAFE STOP: drive_fault"), std::string::npos) << next.out;
  EXPECT_EQ(next.out.find("SAFE STOP: drive_emcy"), std::string::npos) << next.out;
  if (next.exit_code != 3) {
    EXPECT_NE(drives.err().find("CiA 402 Operation enabled", before_restart), std::string::npos) << drives.err();
  }
  service.terminate();
  EXPECT_EQ(service.wait_for_exit(60000ms), 0) << service.err();
  drives.terminate();
  hub.terminate();
}

}  // namespace
