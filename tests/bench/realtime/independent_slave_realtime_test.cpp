// The daemon against a drive legbench did not write, in real time: the independent CiA 402 slave
// (tests/support/independent_cia402_slave.h) with a real slave's quirks, on a paced `legbench bus serve`
// hub, and `legbench run` without --lockstep (test (c) of tests/bench/drive_profile_run_test.cpp, which
// runs it on virtual time). Here, with the real-time tests, because it runs alone (RUN_SERIAL): beside
// the suite's other real-time runs (their loops and in-process drives SCHED_FIFO) the hub and the slave
// were kept from the bus for more than the drives' 50 ms RPDO watchdog.

#include <algorithm>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/slave_bench.h"
#include "tests/support/test_directory.h"

namespace legbench {
namespace {

constexpr const char* kCia402Bench =
    "nodes:\n"
    "  knee: {id: 1, profile: cia402}\n"
    "  ankle_pf: {id: 2, profile: cia402}\n"
    "  ankle_ie: {id: 3, profile: cia402}\n";

// (c) in real time: the same quirky slave, `legbench run` without --lockstep on a paced hub. What a
// loaded 2-core host decides is left out: the timing checks (wake-up latency, overruns, late TPDOs) may
// fail, and with late TPDOs the following error may; the bench file gives the host's stalls room
// (missing TPDO1s, overruns in a row, the following-error stop: the slave has no leg to protect). What
// is asserted is what the slave's quirks could break: configure succeeds (20 ms late SDO answers in
// real time, a boot-up twice, segmented uploads), the swing is walked to the end without a stop or a
// fault, and the cia402 profile's check states hold (no current or temperature checks).
TEST(IndependentSlaveRealTime, ALateSegmentedTwiceBootingSlaveStillConfiguresAndRuns) {
  const test::TestDirectory dir("profile-quirky-realtime");
  const std::string bench = std::string(kCia402Bench) +
                            "limits: {missing_tpdo_cycles: 1000, overruns_in_a_row: 100000, following_error_stop_deg: 45}\n";
  const test::SlaveRun run = test::run_against_slave(
      dir, test::SlaveBench{.slave_args = "--objects full --sdo-delay-ms 20 --segmented-uploads --boot-up-twice",
                      .bench_yaml = bench,
                      .lockstep = false});
  ASSERT_TRUE(run.summary.is_object()) << "no summary.json; exit " << run.cli.exit_code << ":\n"
                                       << run.cli.err << "\nslave:\n" << run.slave_err;
  EXPECT_EQ(run.summary["mode"], "real-time");
  EXPECT_TRUE(run.summary["stop"].is_null()) << run.summary["stop"].dump();
  EXPECT_TRUE(run.cli.exit_code == 0 || run.cli.exit_code == 1) << run.cli.err;
  std::set<std::string> phases;
  for (const auto& phase : run.summary["phases"]) phases.insert(phase["phase"].get<std::string>());
  for (const char* phase : {"configure", "home", "enable", "gait", "rest", "disable"}) {
    EXPECT_EQ(phases.count(phase), 1u) << phase << " missing: " << run.summary["phases"].dump();
  }
  std::map<std::string, std::string> state;
  for (const auto& check : run.summary["verdict"]["checks"]) state[check["name"]] = check["state"];
  EXPECT_EQ(state["completed"], "passed");
  EXPECT_EQ(state["faults"], "passed");
  const std::set<std::string> timing{"overruns", "wakeup_latency_p999", "late_tpdos"};
  const bool host_was_late = std::any_of(timing.begin(), timing.end(), [&](const std::string& name) {
    return state.count(name) != 0 && state.at(name) == "failed";
  });
  for (const auto& [name, value] : state) {
    EXPECT_EQ(name.rfind("current_", 0), std::string::npos) << "a cia402 drive's current is not measured";
    EXPECT_EQ(name.rfind("drive_temperature_", 0), std::string::npos) << "nor its temperature";
    if (value != "failed" || name.rfind("torque_residual_", 0) == 0 || timing.count(name) != 0) continue;
    // Judged on measurements a late TPDO made stale: the host's timing, when it was late.
    if (host_was_late && (name.rfind("following_error_", 0) == 0 || name == "model_check_coverage")) continue;
    ADD_FAILURE() << name << " failed:\n" << run.summary["verdict"].dump(2);
  }
  for (const char* timing_check : {"overruns", "wakeup_latency_p999"}) {
    EXPECT_EQ(state.count(timing_check), 1u) << timing_check << ": judged in real time";
  }
  EXPECT_NE(run.bus_log.find("581#41"), std::string::npos) << "segmented upload responses on the bus";
}

}  // namespace
}  // namespace legbench
