// Every DDS reader gets every sample: a subscriber legbench did not write (tests/support/
// independent_dds_reader_main.cpp, Cyclone's C API and the IDL only), in a process of its own, started
// before a lockstep run of the real daemon, receives JointState from seq 0 without a gap, and every
// DriveStatus and Contact the daemon wrote. (Joining a real-time run late: tests/bench/realtime/.)

#include <chrono>
#include <filesystem>
#include <sstream>
#include <string>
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


TEST(DdsReaders, AReaderStartedBeforeALockstepRunGetsEverySampleFromSeqZero) {
  legbench::test::TestDirectory dir("legbench_dds_readers_");
  const std::uint32_t domain = legbench::test::process_test_domain();
  BackgroundProcess reader(legbench::test::independent_reader_command(domain), dir.dir(), "reader");
  ASSERT_TRUE(reader.wait_for_output("ready", kStartBound)) << reader.err();

  const legbench::test::CliRun run = legbench::test::run_legbench(
      "run scenarios/acceptance_gait.yaml --lockstep --cycles 1 --quiet --domain " + std::to_string(domain) +
          " --out " + shell_quote((dir.dir() / "runs").string()),
      dir.dir());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  ASSERT_TRUE(reader.wait_for_exit(kEndBound).has_value()) << "the reader did not end";
  const nlohmann::json summary = nlohmann::json::parse(read_file(only_folder(dir.dir() / "runs") / "summary.json"));
  legbench::test::expect_every_sample_received(summary, legbench::test::independent_reader_tallies(reader.out()));
}

}  // namespace
