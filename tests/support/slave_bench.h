#pragma once
// The independent CiA 402 slave (independent_cia402_slave.h) as the bench of a test: a `legbench bus
// serve` hub, the slave in a process of its own on it, then `legbench run scenarios/seed_swing.yaml`
// against them as a user runs it, optionally recorded by `legbench record`. For the tests that include
// it, which define LEGBENCH_INDEPENDENT_SLAVE (tests/CMakeLists.txt).

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/background_process.h"
#include "tests/support/legbench_child.h"
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace legbench::test {

struct SlaveRun {
  CliRun cli;
  nlohmann::json summary;  // null: no run folder
  std::string bus_log;
  std::string slave_err;
  std::filesystem::path run_folder;   // empty: none
  std::filesystem::path recording;    // `legbench record`'s folder of the run; empty: not recorded
};

struct SlaveBench {
  std::string slave_args;
  std::string bench_yaml;  // empty: the built-in bench (profile epos4)
  bool lockstep = true;    // false: real time, on a paced hub
  bool record = false;     // `legbench record` on a domain of the test's own (the run then publishes)
};

// A hub, the slave on it, then `legbench run seed_swing` against it (recorded when asked).
inline SlaveRun run_against_slave(const TestDirectory& dir, const SlaveBench& bench) {
  SlaveRun run;
  const std::string socket = "/tmp/lb-profile-" + std::to_string(::getpid()) + ".sock";
  // Lockstep needs no pacing (virtual time); real time runs at the real bus's speed.
  // Real time: the hub and the slave SCHED_FIFO below the daemon's loop (80), as the bus's hardware and
  // a drive's firmware are never late for a busy host (where granted; else they run as they are).
  std::vector<std::string> hub_args{"bus", "serve", "virtual:" + socket};
  if (bench.lockstep) {
    hub_args.emplace_back("--no-pacing");
  } else {
    hub_args.insert(hub_args.end(), {"--priority", "79"});
  }
  LegbenchChild hub(hub_args, dir.dir() / "hub.err");
  if (!hub.started() || !hub.wait_for_stderr("serving")) {
    ADD_FAILURE() << "legbench bus serve did not come up:\n" << hub.stderr_text();
    return run;
  }
  BackgroundProcess slave(std::string(LEGBENCH_INDEPENDENT_SLAVE) + " --bus " + shell_quote("virtual:" + socket) +
                                    " --nodes 1,2,3 " + (bench.lockstep ? "--lockstep-period-ms 2 " : "--priority 78 ") +
                                    bench.slave_args,
                                dir.dir(), "slave");
  if (!slave.started() || !slave.wait_for_output("independent slave: nodes", std::chrono::seconds(30))) {
    ADD_FAILURE() << "the slave did not come up:\n" << slave.err();
    return run;
  }
  const std::filesystem::path out = dir.dir() / "runs";
  std::filesystem::create_directories(out);
  std::string flags = bench.lockstep ? " --lockstep" : "";
  std::optional<BackgroundProcess> recorder;
  if (bench.record) {
    const std::string domain = std::to_string(process_test_domain());
    recorder.emplace(shell_quote(LEGBENCH_CLI) + " record --domain " + domain + " --out " +
                         shell_quote((dir.dir() / "rec").string()),
                     dir.dir(), "record");
    if (!recorder->wait_for_output("recording domain", std::chrono::seconds(30))) {
      ADD_FAILURE() << "the recorder did not come up:\n" << recorder->err();
      return run;
    }
    flags += " --domain " + domain;
  } else {
    flags += " --no-dds";
  }
  std::string config;
  if (!bench.bench_yaml.empty()) config = " --config " + shell_quote(dir.write("bench.yaml", bench.bench_yaml));
  run.cli = run_legbench("run " + shell_quote(std::string(LEGBENCH_SOURCE_DIR) + "/scenarios/seed_swing.yaml") +
                                   " --bus " + shell_quote("virtual:" + socket) + config + flags + " --quiet --out " +
                                   shell_quote(out.string()),
                               out);
  slave.terminate();
  (void)slave.wait_for_exit(std::chrono::seconds(10));
  run.slave_err = slave.err();
  (void)hub.terminate();
  for (const auto& entry : std::filesystem::directory_iterator(out)) {
    const std::string text = read_file(entry.path() / "summary.json");
    if (text.empty()) continue;
    run.summary = nlohmann::json::parse(text);
    run.bus_log = read_file(entry.path() / "bus.log");
    run.run_folder = entry.path();
  }
  if (recorder) {
    // It ends by itself with the run's verdict (bounded only so that a failing test does not hang).
    const std::optional<int> exit = recorder->wait_for_exit(std::chrono::seconds(60));
    EXPECT_EQ(exit.value_or(-1), 0) << "the recorder did not end with the verdict:\n" << recorder->err();
    if (run.summary.is_object()) run.recording = dir.dir() / "rec" / run.summary.value("run_id", std::string());
  }
  return run;
}

}  // namespace legbench::test
