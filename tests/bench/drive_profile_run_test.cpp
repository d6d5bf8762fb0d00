// The daemon against drives legbench did not write: the independent CiA 402 slave
// (tests/support/independent_cia402_slave.h) in a process of its own on a `legbench bus serve` hub, and
// `legbench run` as a user runs it, on virtual time (--lockstep; the slave counts its heartbeat and
// RPDO deadline in SYNC periods then; (c) in real time: tests/bench/realtime/). What each test pins is the drive-profile
// table (bench/run/drive_profile.h, docs/drive-profiles.md): a required object missing refuses the run
// before anything is enabled, naming node, object and abort code; an optional one turns its feature
// off and the report says so; and `legbench check` of such a run, from its folder and from a
// `legbench record` recording, leaves out the checks the run left out.
//
// The slave has no leg: its position follows the target, its torque is 0. The model check is judged
// all the same and fails (torque residual = the whole model torque): the bench cannot tell an unloaded
// drive from a wrong model. So these runs end with exit 1, and the tests check that nothing but the
// torque-residual checks failed.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/background_process.h"
#include "tests/support/legbench_child.h"
#include "tests/support/run_command.h"
#include "tests/support/slave_bench.h"
#include "tests/support/summary_checks.h"
#include "tests/support/test_directory.h"

namespace legbench {
namespace {

namespace fs = std::filesystem;
using test::CliRun;
using test::shell_quote;

constexpr const char* kCia402Bench =
    "nodes:\n"
    "  knee: {id: 1, profile: cia402}\n"
    "  ankle_pf: {id: 2, profile: cia402}\n"
    "  ankle_ie: {id: 3, profile: cia402}\n";

using test::SlaveBench;
using test::SlaveRun;

SlaveRun run_against_slave(const test::TestDirectory& dir, const std::string& slave_args, const std::string& bench_yaml) {
  return test::run_against_slave(dir, SlaveBench{.slave_args = slave_args, .bench_yaml = bench_yaml});
}

std::vector<std::string> failed_checks(const SlaveRun& run) { return legbench::test::failed_checks(run.summary); }

std::set<std::string> check_names(const SlaveRun& run) {
  std::set<std::string> names;
  for (const auto& check : run.summary["verdict"]["checks"]) names.insert(check["name"].get<std::string>());
  return names;
}

// Walked to the end: no stop, every gait cycle, no fault; only the model check may fail (no leg).
void expect_walked(const SlaveRun& run) {
  ASSERT_TRUE(run.summary.is_object()) << "no summary.json; exit " << run.cli.exit_code << ":\n" << run.cli.err;
  EXPECT_TRUE(run.summary["stop"].is_null()) << run.summary["stop"].dump();
  for (const auto& check : run.summary["verdict"]["checks"]) {
    if (check["name"] == "completed") {
      EXPECT_EQ(check["measured"], 1.0);
    }
    if (check["name"] == "faults") {
      EXPECT_EQ(check["measured"], 0.0);
    }
  }
  for (const std::string& name : failed_checks(run)) {
    EXPECT_EQ(name.rfind("torque_residual_", 0), 0u) << name << " failed:\n" << run.summary["verdict"].dump(2);
  }
  EXPECT_TRUE(run.cli.exit_code == 0 || run.cli.exit_code == 1) << run.cli.err;
}

// (a) CiA 402's mandatory objects only: refused before anything is enabled, every missing required
// object named with its node and the slave's own abort code; no run folder. (Before the profiles the
// run failed at the first write of 1016h:01 with "the events say which object refused what".)
TEST(DriveProfileRun, AMandatoryOnlySlaveIsRefusedNamingNodeObjectAndAbortCode) {
  const test::TestDirectory dir("profile-mandatory");
  const SlaveRun run = run_against_slave(dir, "--objects mandatory", kCia402Bench);
  EXPECT_EQ(run.cli.exit_code, 2) << run.cli.err;
  EXPECT_TRUE(run.summary.is_null()) << "a refused run keeps no folder";
  const std::string& err = run.cli.err;
  EXPECT_NE(err.find("knee (node 1, profile cia402): required object 6077h:00 torque actual value is missing: SDO "
                     "abort 0x06020000"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("ankle_ie (node 3, profile cia402): required object 6072h:00 max torque (the gearhead's limit) "
                     "is missing: SDO abort 0x06020000"),
            std::string::npos)
      << err;
  // The RPDO1 watchdog: the record is there, its sub-index is not.
  EXPECT_NE(err.find("required object 1400h:05 RPDO1 communication (event timer: the RPDO1 watchdog) is missing: SDO "
                     "abort 0x06090011"),
            std::string::npos)
      << err;
  const std::string refusal = err.substr(std::min(err.find("the bench refused the run:"), err.size()));
  EXPECT_EQ(refusal.find("1016h:01"), std::string::npos) << "optional objects are no reason to refuse:\n" << refusal;
}

// (a) The standard objects the cia402 profile requires, none of its optional ones: the run walks with
// those features off, each said once per drive and in the report; 1016h:01 is never written.
TEST(DriveProfileRun, ASlaveWithoutTheOptionalObjectsRunsWithThoseFeaturesOff) {
  const test::TestDirectory dir("profile-bench-objects");
  const SlaveRun run = run_against_slave(dir, "--objects bench", kCia402Bench);
  expect_walked(run);
  if (!run.summary.is_object()) return;
  std::string features;
  for (const auto& line : run.summary["features_off"]) features += line.get<std::string>() + "\n";
  for (const char* expected :
       {"knee (node 1, profile cia402): optional object 1016h:01 consumer heartbeat time (the master's heartbeat) is "
        "missing: SDO abort 0x06020000 (object does not exist in the object dictionary): the drive does not watch the "
        "master's heartbeat; the RPDO1 watchdog (1400h:05, 50 ms) stops it when the set-points stop",
        "ankle_pf (node 2, profile cia402): optional object 60C2h:01", "ankle_ie (node 3, profile cia402): optional object 6065h:00",
        "optional object 6080h:00", "optional object 605Ah:00", "optional object 1018h:02",
        "ankle_ie (node 3, profile cia402): the motor current is not measured"}) {
    EXPECT_NE(features.find(expected), std::string::npos) << expected << "\nin:\n" << features;
  }
  const std::set<std::string> names = check_names(run);
  EXPECT_EQ(names.count("drive_temperature_knee"), 0u) << "a cia402 drive's temperature is not measured";
  // No SDO download of 1016h:01 (23 16 10 01) to any node: the object was found missing before.
  EXPECT_EQ(run.bus_log.find("#23161001"), std::string::npos);
  EXPECT_NE(run.bus_log.find("#2B17100064"), std::string::npos) << "1017h is written (100 ms)";
}

// (a) The default profile (epos4) on a drive without maxon's objects: refused, naming 30D1h:02 (mapped
// into TPDO2, so required), while 3201h:02 and 3001h:02 would only turn their features off.
TEST(DriveProfileRun, TheEpos4ProfileOnAGenericDriveIsRefusedForItsMappedManufacturerObject) {
  const test::TestDirectory dir("profile-epos4-generic");
  const SlaveRun run = run_against_slave(dir, "--objects full", "");
  EXPECT_EQ(run.cli.exit_code, 2) << run.cli.err;
  EXPECT_NE(run.cli.err.find("knee (node 1, profile epos4): required object 30D1h:02 current actual value (maxon, "
                             "TPDO2) is missing: SDO abort 0x06020000"),
            std::string::npos)
      << run.cli.err;
  EXPECT_EQ(run.cli.err.find("required object 3201h:02"), std::string::npos) << run.cli.err;
}

// (b) The slave's counter stands at +30 000 increments at power-on (44 deg at ankle_ie, outside its
// hard range): the daemon homes every joint at the home pose and walks the seed swing; no hard-limit
// judgement is made on the raw count before (before 148a5c4 this stopped in configure: hard_limit).
TEST(DriveProfileRun, BAPositionCounterAt30000AtPowerOnIsHomedAndTheSwingWalked) {
  const test::TestDirectory dir("profile-offset-counter");
  const SlaveRun run = run_against_slave(dir, "--objects full --initial-position 30000", kCia402Bench);
  expect_walked(run);
}

// (b) An absolute encoder: the bench file's stored offset holds from the first TPDO1 and no homing
// replaces it. With the offset the counter's (joint angle 0) the run walks; with a wrong one the angle
// is judged at once and the run stops on the hard limit before any drive is enabled.
TEST(DriveProfileRun, BAnAbsoluteEncodersStoredOffsetHoldsFromTheStart) {
  const auto bench = [](int offset) {
    const std::string node = ", profile: cia402, absolute_encoder: true, home_offset_counts: " + std::to_string(offset) + "}\n";
    return "nodes:\n  knee: {id: 1" + node + "  ankle_pf: {id: 2" + node + "  ankle_ie: {id: 3" + node;
  };
  {
    const test::TestDirectory dir("profile-absolute-right");
    const SlaveRun run = run_against_slave(dir, "--objects full --initial-position 30000", bench(30000));
    expect_walked(run);
  }
  {
    const test::TestDirectory dir("profile-absolute-wrong");
    const SlaveRun run = run_against_slave(dir, "--objects full --initial-position 30000", bench(-30000));
    EXPECT_EQ(run.cli.exit_code, 3) << run.cli.err;
    ASSERT_TRUE(run.summary.is_object()) << run.cli.err;
    EXPECT_EQ(run.summary["stop"]["reason"], "hard_limit") << run.summary["stop"].dump();
    for (const auto& phase : run.summary["phases"]) EXPECT_NE(phase["phase"], "enable") << "stopped before enabling";
  }
}

// (c) A slave as some real ones are: SDO answers 20 ms late, uploads segmented where expedited would
// do, a boot-up sent twice (the second lands in the daemon's probe of the objects). It still
// configures and walks.
TEST(DriveProfileRun, CALateSegmentedTwiceBootingSlaveStillConfiguresAndRuns) {
  const test::TestDirectory dir("profile-quirky");
  const SlaveRun run = run_against_slave(dir, "--objects full --sdo-delay-ms 20 --segmented-uploads --boot-up-twice", kCia402Bench);
  expect_walked(run);
  // Segmented upload responses (scs 2, size indicated, not expedited: 41h) are on the bus.
  EXPECT_NE(run.bus_log.find("581#41"), std::string::npos);
}

// `legbench check` of a run whose drives lack the optional objects (the cia402 profile's required ones
// only: current and temperature not measured, five features off), from the run folder and from its
// `legbench record` recording (which has no summary.json: the events carry the features off): the same
// checks in the same states as the run, no drive_temperature or current check judged where the run had
// none. (Before, both were re-judged as an epos4's: drive_temperature_* "judged here, not by the
// daemon", exit 4.)
TEST(DriveProfileRun, CheckJudgesARunWithFeaturesOffAsTheRunDid) {
  const test::TestDirectory dir("profile-check");
  const SlaveRun run =
      test::run_against_slave(dir, SlaveBench{.slave_args = "--objects bench", .bench_yaml = kCia402Bench, .record = true});
  expect_walked(run);
  ASSERT_FALSE(run.run_folder.empty());
  ASSERT_FALSE(run.recording.empty());
  ASSERT_FALSE(run.summary["features_off"].empty());
  const auto states_of = [](const nlohmann::json& checks) {
    std::map<std::string, std::string> states;
    for (const auto& check : checks) states[check["name"]] = check["state"];
    return states;
  };
  const std::map<std::string, std::string> daemon = states_of(run.summary["verdict"]["checks"]);
  EXPECT_EQ(daemon.count("drive_temperature_knee"), 0u);
  // The recording's verdict is the run's.
  const nlohmann::json acceptance = nlohmann::json::parse(test::read_file(run.recording / "acceptance.json"));
  EXPECT_EQ(states_of(acceptance["checks"]), daemon);
  for (const fs::path& folder : {run.run_folder, run.recording}) {
    const CliRun check = test::run_legbench("check " + shell_quote(folder.string()), dir.dir());
    EXPECT_EQ(check.exit_code, run.cli.exit_code) << folder << "\n" << check.out << check.err;
    EXPECT_NE(check.out.find("agrees with the daemon (" + std::to_string(daemon.size()) + " checks"), std::string::npos)
        << folder << "\n" << check.out;
    EXPECT_NE(check.out.find("knee: its drive did not measure the motor current and temperature"), std::string::npos)
        << check.out;
    EXPECT_EQ(check.out.find("drive_temperature_"), std::string::npos) << check.out;
    // Every check the run judged, in the run's state, in check's table.
    for (const auto& [name, state] : daemon) {
      const std::string shown = state == "passed" ? "ok" : state == "failed" ? "FAILED" : "not judged";
      const std::size_t at = check.out.find("  " + name + " ");
      ASSERT_NE(at, std::string::npos) << name << "\n" << check.out;
      const std::string line = check.out.substr(at, check.out.find('\n', at) - at);
      EXPECT_NE(line.find(shown), std::string::npos) << line;
    }
  }
  // A report that names no drive profile there is bad input, named.
  nlohmann::json tampered = run.summary;
  tampered["bench_config"]["profiles"]["knee"] = "maxon";
  {
    std::ofstream out(run.run_folder / "summary.json");
    out << tampered.dump(2);
  }
  const CliRun bad = test::run_legbench("check " + shell_quote(run.run_folder.string()), dir.dir());
  EXPECT_EQ(bad.exit_code, 2) << bad.out << bad.err;
  EXPECT_NE(bad.err.find("summary.json: `bench_config.profiles.knee`: 'maxon' is not a drive profile (epos4 or cia402)"),
            std::string::npos)
      << bad.err;
}

}  // namespace
}  // namespace legbench
