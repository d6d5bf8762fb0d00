// `legbench emulate`, as the built binary: --help, bad flags and fault specs (exit 2 with the message),
// and a live run on a virtual hub this test hosts: boot-ups, SDO, NMT, SYNC -> TPDO, a fault planned
// with --fault (a silent node), a fault at run time through the hub's control channel, the log of it,
// and SIGTERM -> exit 0. Waits are bounded receives; the child is killed and reaped however the test ends.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include <legbench/drivers/can/hub_control.h>
#include <legbench/drivers/can/virtual_bus.h>
#include <legbench/drivers/can/virtual_hub.h>
#include <legbench/drivers/canopen/emcy.h>
#include <legbench/drivers/canopen/nmt.h>
#include <legbench/drivers/canopen/sdo_client.h>
#include <legbench/drivers/canopen/sync.h>
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

extern char** environ;

namespace legbench {
namespace {

using namespace std::chrono_literals;
using test::run_legbench;
constexpr std::chrono::nanoseconds kPatience = 10s;  // a bound for a failing test, not a timing

TEST(EmulateCommand, HelpIsTheManual) {
  const test::TestDirectory dir("emulate-help");
  const test::CliRun run = run_legbench("emulate --help", dir.dir());
  EXPECT_EQ(run.exit_code, 0);
  for (const char* text : {"Examples:", "--bus", "--config", "--nodes", "--scenario", "--fault", "--lockstep", "--serve", "home pose",
                           "following-error", "bus-off[=MS]", "plant-divergence", "emulator fault SPEC"}) {
    EXPECT_NE(run.out.find(text), std::string::npos) << text;
  }
}

TEST(EmulateCommand, BadArgumentsAreExit2WithTheReason) {
  const test::TestDirectory dir("emulate-bad");
  const auto expect_bad = [&](const std::string& args, const std::string& message) {
    const test::CliRun run = run_legbench(args, dir.dir());
    EXPECT_EQ(run.exit_code, 2) << args;
    EXPECT_NE(run.err.find(message), std::string::npos) << args << "\n" << run.err;
  };
  expect_bad("emulate", "--bus is required");
  expect_bad("emulate --bus virtual:/tmp/lb-none.sock --fault knee:explode",
             "legbench emulate: fault spec 'knee:explode': unknown kind 'explode'");
  expect_bad("emulate --bus virtual:/tmp/lb-none.sock --fault 9:silent",
             "legbench emulate: fault spec '9:silent': node 9 is not emulated (nodes 1, 2, 3)");
  expect_bad("emulate --bus virtual:/tmp/lb-none.sock --nodes knee=0", "--nodes: node-id '0' for knee is not 1..127");
  expect_bad("emulate --bus virtual:/tmp/lb-none.sock --nodes knee=2", "--nodes: knee and ankle_pf both have node-id 2");
  expect_bad("emulate --bus virtual:/tmp/lb-none.sock --nodes hip=4", "--nodes: unknown joint 'hip'");
  // The hip robot's scenario clock is RPDO 200h + hip_node: a drive there would take it for its RPDO1.
  expect_bad("emulate --bus virtual:/tmp/lb-none.sock --nodes ankle_ie=4",
             "--nodes: node-id 4 for ankle_ie is the hip robot's (hip_node 4)");
  expect_bad("emulate --bus virtual:/tmp/lb-none.sock --config nowhere-bench.yaml", "nowhere-bench.yaml");
  expect_bad("emulate --bus socketcan:can0 --serve", "--serve hosts a virtual hub and needs a virtual:PATH bus");
  expect_bad("emulate --bus virtual:/tmp/lb-nobody-serves-this.sock", "legbench emulate: virtual:/tmp/lb-nobody");
  expect_bad("emulate --bus virtual:/tmp/lb-none.sock --scenario nowhere.yaml", "nowhere.yaml");
}

// The child, spawned with stderr to a file; killed and reaped at the end.
class Child {
 public:
  Child(const std::vector<std::string>& args, const std::string& err_path) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(LEGBENCH_CLI));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, LEGBENCH_CLI, &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Child() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  bool started() const { return pid_ > 0; }
  // SIGTERM, then the exit code (-1: killed by a signal).
  int terminate() {
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

 private:
  pid_t pid_ = -1;
};

std::optional<can::CanFrame> wait_for(can::Bus& bus, std::uint32_t id) {
  const auto deadline = std::chrono::steady_clock::now() + kPatience;
  can::CanFrame frame;
  while (std::chrono::steady_clock::now() < deadline) {
    if (bus.receive(frame, 100ms).ok() && !frame.is_error() && frame.id() == id) return frame;
  }
  return std::nullopt;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(EmulateCommand, LiveRunOnAVirtualHub) {
  const test::TestDirectory dir("emulate-live");
  can::VirtualHubOptions hub_options;
  hub_options.socket_path = "/tmp/lb-emulate-" + std::to_string(::getpid()) + ".sock";
  hub_options.pacing = false;
  can::VirtualHub hub(hub_options);
  hub.start();
  can::VirtualBus master(hub.socket_path());
  const std::string err = dir.path("stderr.txt");
  Child child({"emulate", "--bus", "virtual:" + hub.socket_path(), "--lockstep", "--fault", "3:silent"}, err);
  ASSERT_TRUE(child.started());

  ASSERT_TRUE(wait_for(master, 0x701));
  ASSERT_TRUE(wait_for(master, 0x702));
  // SDO upload of the serial number (= node-id) of node 2.
  canopen::SdoClient client(2);
  ASSERT_TRUE(master.send(*client.start_upload({canopen::od::kIdentity, canopen::od::kIdentitySerialNumber}, 0ns)).ok());
  const auto response = wait_for(master, 0x582);
  ASSERT_TRUE(response);
  const auto event = client.on_frame(*response, 0ns);
  ASSERT_TRUE(std::holds_alternative<canopen::SdoCompleted>(event));
  EXPECT_EQ(std::get<canopen::SdoCompleted>(event).data, (std::vector<std::uint8_t>{2, 0, 0, 0}));

  ASSERT_TRUE(master.send(canopen::encode_nmt_all(canopen::NmtCommand::start_remote_node)).ok());
  ASSERT_TRUE(master.send(canopen::encode_sync()).ok());
  ASSERT_TRUE(wait_for(master, 0x181));  // factory TPDO1 (statusword) of the knee

  // At run time: the emulate process listens on the hub's control channel.
  can::HubControl control(hub.control_path());
  std::string reply;
  for (int k = 0; k < 100 && reply != "ok relayed=1"; ++k) {
    reply = control.command("emulator fault knee:over-temperature");
    if (reply != "ok relayed=1") (void)wait_for(master, 0x7FF);  // not yet listening: wait a little (bounded)
  }
  ASSERT_EQ(reply, "ok relayed=1");
  std::optional<can::CanFrame> emcy;
  for (int k = 0; k < 50 && !emcy; ++k) {
    ASSERT_TRUE(master.send(canopen::encode_sync()).ok());
    can::CanFrame frame;
    const auto until = std::chrono::steady_clock::now() + 200ms;
    while (!emcy && std::chrono::steady_clock::now() < until) {
      if (master.receive(frame, 20ms).ok() && frame.id() == 0x081) emcy = frame;
    }
  }
  ASSERT_TRUE(emcy);
  EXPECT_EQ(canopen::decode_emcy(*emcy)->error_code, 0x4210);
  EXPECT_EQ(child.terminate(), 0);
  hub.stop();
  const std::string log = read_text(err);
  for (const char* text : {"emulating knee, ankle_pf, ankle_ie as nodes 1, 2, 3", "fault planned: 3:silent",
                           "knee (node 1): NMT operational", "knee (node 1): FAULT, EMCY 0x4210",
                           "ankle_ie (node 3): fault injected: silent", "stopping on SIGTERM"}) {
    EXPECT_NE(log.find(text), std::string::npos) << text << "\n" << log;
  }
}

}  // namespace
}  // namespace legbench
