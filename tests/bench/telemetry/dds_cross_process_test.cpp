// Two processes discover each other through the loopback config (unicast to 127.0.0.1; this
// machine's lo cannot multicast): the test binary re-executes itself as a publisher, and the parent
// records what that child publishes.
//
// The child is this same executable started with LEGBENCH_TELEMETRY_TEST_PUBLISHER="DOMAIN RUN N":
// a static initializer below sees the variable, publishes N JointStates and one RunStatus on
// DOMAIN under run id RUN, and exits before GoogleTest starts (exit code 0 when every sample was
// written and acknowledged).

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <legbench/bench/telemetry/cyclone_config.h>
#include <legbench/bench/telemetry/dds_publisher.h>
#include <legbench/bench/telemetry/dds_recorder.h>
#include "tests/bench/telemetry/telemetry_test_support.h"

extern char** environ;

namespace {

using namespace legbench::telemetry;
using namespace std::chrono_literals;

constexpr const char* kPublisherVariable = "LEGBENCH_TELEMETRY_TEST_PUBLISHER";

enum ChildExit : int { kChildOk = 0, kChildBadArguments = 10, kChildNoReader = 11, kChildWriteErrors = 12, kChildNoAcks = 13, kChildThrew = 14 };

int run_publisher_child(const char* spec) {
  std::istringstream in(spec);
  std::uint32_t domain = 0;
  std::string run;
  std::uint64_t count = 0;
  if (!(in >> domain >> run >> count) || count > 4096) return kChildBadArguments;
  try {
    TelemetryQueue queue;
    DdsPublisher publisher(queue, {.domain_id = domain, .run_id = run});
    if (!publisher.wait_for_readers(Topic::joint_state, 1, 20s)) return kChildNoReader;
    for (std::uint64_t i = 0; i < count; ++i) {
      JointStateSample s;
      s.run_time_ns = static_cast<std::int64_t>(i) * 2'000'000;
      s.joints[0].actual_position_rad = static_cast<double>(i) * 1e-3;
      queue.try_push(s);
    }
    RunStatusSample status;
    status.phase = "report";
    status.cycles = static_cast<std::uint32_t>(count);
    queue.post(status);
    publisher.start();
    publisher.stop();
    const DdsPublisherStats stats = publisher.stats();
    if (stats.write_errors != 0 || stats.samples_written != count + 1) return kChildWriteErrors;
    if (!publisher.wait_for_acks(20s)) return kChildNoAcks;
  } catch (const std::exception&) {
    return kChildThrew;
  }
  return kChildOk;
}

// Runs before main() in the child only.
const bool kIsPublisherChild = [] {
  const char* spec = std::getenv(kPublisherVariable);
  if (spec == nullptr) return false;
  std::exit(run_publisher_child(spec));
}();

pid_t spawn_publisher(std::uint32_t domain, const std::string& run, std::uint64_t count) {
  std::vector<std::string> env_text;
  for (char** e = environ; *e != nullptr; ++e) env_text.emplace_back(*e);
  env_text.push_back(std::string(kPublisherVariable) + "=" + std::to_string(domain) + " " + run + " " +
                     std::to_string(count));
  std::vector<char*> env;
  for (std::string& e : env_text) env.push_back(e.data());
  env.push_back(nullptr);
  std::string exe = "/proc/self/exe";
  std::vector<char*> argv = {exe.data(), nullptr};
  pid_t pid = -1;
  if (posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), env.data()) != 0) return -1;
  return pid;
}

TEST(DdsCrossProcess, ASecondProcessSeesTheSamplesThroughTheLoopbackConfig) {
  // Given this process's recorder on the loopback config (CYCLONEDDS_URI unset, as for a user
  // without a config of their own), which the child inherits
  ::unsetenv(kCycloneUriVariable);
  ASSERT_EQ(ensure_cyclone_config().source, CycloneConfigSource::loopback);
  const std::uint32_t domain = test::unique_domain();
  const std::string run = test::unique_run_id("xproc");
  DdsRecorder recorder({.domain_id = domain, .run_id = run});
  // When another process publishes 1000 JointStates and a RunStatus on the same domain
  constexpr std::uint64_t kSamples = 1000;
  const pid_t child = spawn_publisher(domain, run, kSamples);
  ASSERT_GT(child, 0);
  const bool all_arrived = recorder.wait_until(
      [&](const DdsRecorder& r) { return r.joint_states().size() >= kSamples && !r.run_statuses().empty(); }, 30s);
  if (!all_arrived) ::kill(child, SIGKILL);  // do not wait 20 s for a child that will fail anyway
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  // Then every sample arrived, in order, and the child saw its writes acknowledged
  ASSERT_TRUE(all_arrived) << recorder.joint_states().size() << " of " << kSamples;
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), kChildOk);
  recorder.poll();
  ASSERT_EQ(recorder.joint_states().size(), kSamples);
  for (std::uint64_t i = 0; i < kSamples; ++i) {
    ASSERT_EQ(recorder.joint_states()[i].seq, i);
    ASSERT_EQ(recorder.joint_states()[i].sample.joints[0].actual_position_rad, static_cast<double>(i) * 1e-3);
  }
  EXPECT_EQ(recorder.run_statuses().back().sample.phase.view(), "report");
  EXPECT_EQ(recorder.run_statuses().back().run_id, run);
}

}  // namespace
