// A host that does not run the emulated drives for a while (a VM's stall, a CPU hog) is this machine's
// timing, not a drive fault: on the embedded bench the daemon sees its drives answer late, counts it in
// the timing checks and walks on with the leg checks as on a quiet host; past kHostStallLimit_s it stops,
// saying the host did. Against drives on a bus of their own (`legbench emulate`, as on a real bus) the
// supervisor stays as strict as ever. The stall is rehearsed with the emulator's `host-stall` fault (its
// thread sleeps), so that what happens does not depend on how loaded this machine is; only the outcome
// is asserted, never a duration.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/legbench_child.h"
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace {

namespace fs = std::filesystem;
namespace test = legbench::test;

struct StalledRun {
  test::CliRun cli;
  nlohmann::json summary;
};

StalledRun read_run(const test::CliRun& cli, const fs::path& out) {
  StalledRun run{cli, nullptr};
  if (!fs::is_directory(out)) return run;
  std::ifstream in(test::only_folder(out) / "summary.json");
  run.summary = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  return run;
}

StalledRun run_embedded(const test::TestDirectory& dir, const std::string& fault) {
  const fs::path out = dir.dir() / "runs";
  const test::CliRun cli = test::run_legbench(
      "run scenarios/acceptance_gait.yaml --cycles 1 --no-dds --quiet --fault " + fault + " --out " + test::shell_quote(out.string()),
      dir.dir());
  return read_run(cli, out);
}

const nlohmann::json* check(const StalledRun& run, const std::string& name) {
  if (!run.summary.is_object()) return nullptr;
  for (const auto& c : run.summary["verdict"]["checks"]) {
    if (c["name"] == name) return &c;
  }
  return nullptr;
}

// The checks that judge this host rather than the leg.
const std::set<std::string> kTimingChecks{"wakeup_latency_p999", "overruns", "late_tpdos"};

TEST(HostStall, AStarvedEmbeddedBenchIsTheHostsTimingAndTheLegChecksHold) {
  const test::TestDirectory dir("legbench_host_stall_");
  // 150 ms: 75 SYNCs without an answer, far beyond missing_tpdo_cycles (3) and the old RPDO watchdog (50 ms).
  const StalledRun run = run_embedded(dir, "knee:host-stall=150@1.0");
  ASSERT_TRUE(run.cli.exit_code == 0 || run.cli.exit_code == 1) << "exit " << run.cli.exit_code << "\n" << run.cli.err;
  ASSERT_TRUE(run.summary.is_object()) << "no summary.json";
  EXPECT_TRUE(run.summary["stop"].is_null()) << run.summary["stop"].dump();
  int leg_checks = 0;
  for (const auto& c : run.summary["verdict"]["checks"]) {
    if (kTimingChecks.count(c["name"]) != 0 || c["state"] == "not_judged") continue;  // telemetry_loss: --no-dds
    EXPECT_TRUE(c["passed"].get<bool>()) << c.dump();
    ++leg_checks;
  }
  EXPECT_GE(leg_checks, 10);
  const nlohmann::json* late = check(run, "late_tpdos");
  ASSERT_NE(late, nullptr) << "no late_tpdos check";
  // The stall's SYNCs at least once each (2 ms period); the host may add its own.
  EXPECT_GE((*late)["measured"].get<double>(), 50.0) << late->dump();
  EXPECT_FALSE((*late)["passed"].get<bool>());
  // The model check left out the windows that hold them, and says where.
  const nlohmann::json& excluded = run.summary["model_check_timing_excluded"];
  EXPECT_GE(excluded["rows"].get<double>(), 50.0) << excluded.dump();
  ASSERT_FALSE(excluded["from_s"].empty()) << excluded.dump();
  const std::string report = test::read_file(test::only_folder(dir.dir() / "runs") / "report.md");
  EXPECT_NE(report.find("gait rows left out for timing"), std::string::npos) << report;
}

TEST(HostStall, AHostThatStallsTheEmbeddedBenchTooLongStopsTheRunSayingSo) {
  const test::TestDirectory dir("legbench_host_stall_long_");
  const StalledRun run = run_embedded(dir, "knee:host-stall=900@1.0");
  ASSERT_EQ(run.cli.exit_code, 3) << run.cli.out << run.cli.err;
  ASSERT_TRUE(run.summary.is_object()) << "no summary.json";
  EXPECT_EQ(run.summary["stop"]["reason"], "host_stall") << run.summary["stop"].dump();
  EXPECT_NE(run.summary["stop"]["detail"].get<std::string>().find("this machine's timing"), std::string::npos);
}

TEST(HostStall, DrivesOnABusOfTheirOwnAreJudgedAsStrictlyAsRealOnes) {
  const test::TestDirectory dir("legbench_host_stall_external_");
  const std::string socket = "/tmp/lb-hoststall-" + std::to_string(::getpid()) + ".sock";
  test::LegbenchChild emulator({"emulate", "--serve", "--scenario", std::string(LEGBENCH_SOURCE_DIR) + "/scenarios/acceptance_gait.yaml", "--bus",
                                "virtual:" + socket, "--fault", "knee:host-stall=150@1.0"},
                               dir.dir() / "emulate.err");
  ASSERT_TRUE(emulator.started() && emulator.wait_for_stderr("emulating knee, ankle_pf, ankle_ie"))
      << "legbench emulate did not come up:\n" << emulator.stderr_text();
  const fs::path out = dir.dir() / "runs";
  const test::CliRun cli = test::run_legbench("run scenarios/acceptance_gait.yaml --cycles 1 --no-dds --quiet --bus " +
                                                  test::shell_quote("virtual:" + socket) + " --out " + test::shell_quote(out.string()),
                                              dir.dir());
  emulator.terminate();
  const StalledRun run = read_run(cli, out);
  ASSERT_EQ(cli.exit_code, 3) << cli.out << cli.err;
  ASSERT_TRUE(run.summary.is_object()) << "no summary.json";
  const std::string reason = run.summary["stop"]["reason"];
  // What a real drive that falls silent gets: the TPDO1s (or, first, the heartbeats) missing.
  EXPECT_TRUE(reason == "tpdo_missing" || reason == "heartbeat_lost") << run.summary["stop"].dump();
}

}  // namespace
