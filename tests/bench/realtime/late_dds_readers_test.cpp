// Every DDS reader gets every sample, also one that joins late: a subscriber legbench did not write
// (tests/support/independent_dds_reader_main.cpp) and `legbench record`, each in a process of its own,
// join a real-time run of the daemon 1 s after it started, and still get JointState from seq 0 without
// a gap and every DriveStatus and Contact (the stream topics are transient-local, 2000 samples deep:
// bench/telemetry/dds_topics.h). The run's own verdict is not what is tested (the host's timing is in it).

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/background_process.h"
#include "tests/support/independent_dds_reader.h"
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace {

namespace fs = std::filesystem;
using legbench::test::only_folder;
using namespace std::chrono_literals;
using legbench::test::BackgroundProcess;
using legbench::test::read_file;
using legbench::test::shell_quote;

// Bounds that only keep a failing test from hanging.
constexpr auto kStartBound = 30000ms;
constexpr auto kEndBound = 120000ms;


TEST(DdsReaders, ReadersJoiningARealTimeRunOneSecondLateGetEverySampleFromSeqZero) {
  legbench::test::TestDirectory dir("legbench_dds_readers_");
  const std::uint32_t domain = legbench::test::process_test_domain();
  BackgroundProcess daemon(shell_quote(LEGBENCH_CLI) + " run scenarios/acceptance_gait.yaml --cycles 3 --quiet --domain " +
                               std::to_string(domain) + " --out " + shell_quote((dir.dir() / "runs").string()),
                           dir.dir(), "daemon", LEGBENCH_SOURCE_DIR);
  // 1 s after its start (it has published since its first cycle by then: its log says the folder).
  ASSERT_TRUE(daemon.wait_for_output("folder", kStartBound)) << daemon.err();
  std::this_thread::sleep_for(1s);
  BackgroundProcess reader(legbench::test::independent_reader_command(domain), dir.dir(), "reader");
  BackgroundProcess recorder(shell_quote(LEGBENCH_CLI) + " record --quiet --domain " + std::to_string(domain) + " --out " +
                                 shell_quote((dir.dir() / "recordings").string()),
                             dir.dir(), "recorder", LEGBENCH_SOURCE_DIR);
  const std::optional<int> daemon_exit = daemon.wait_for_exit(kEndBound);
  ASSERT_TRUE(daemon_exit.has_value()) << "the daemon did not end";
  // Its verdict is the host's timing as much as the leg's (a stalled host can even safe-stop a real-time
  // run, exit 3); what is tested here is what the readers got of what it wrote.
  ASSERT_TRUE(*daemon_exit == 0 || *daemon_exit == 1 || *daemon_exit == 3) << daemon.err();
  ASSERT_TRUE(reader.wait_for_exit(kEndBound).has_value()) << "the reader did not end";
  ASSERT_TRUE(recorder.wait_for_exit(kEndBound).has_value()) << "the recorder did not end";

  const nlohmann::json summary = nlohmann::json::parse(read_file(only_folder(dir.dir() / "runs") / "summary.json"));
  const auto tallies = legbench::test::independent_reader_tallies(reader.out());
  if (!summary.at("stop").is_null() && tallies.count("JointState") != 0 && tallies.at("JointState").at("samples") == 0) {
    // The run ended before the readers had joined: nothing to judge here (the host, not the telemetry).
    GTEST_SKIP() << "the run safe-stopped before the readers joined: " << summary.at("stop").dump();
  }
  legbench::test::expect_every_sample_received(summary, tallies);
  const nlohmann::json recording =
      nlohmann::json::parse(read_file(only_folder(dir.dir() / "recordings") / "recording.json"));
  EXPECT_EQ(recording.at("telemetry_lost"), 0u) << recording.dump(2);
  EXPECT_EQ(recording.at("first_seq"), 0u);
  EXPECT_EQ(recording.at("joint_states_received"), summary.at("telemetry").at("written").at("JointState"));
  EXPECT_EQ(recording.at("complete"), true);
}

}  // namespace
