// The bus-load check of the master the daemon sets up (drive_setup.h) counts what the loop itself sends
// every SYNC beside the drives' PDOs: the hip robot's clock and bring-up set-point (docs/drives.md).
#include <legbench/bench/run/drive_setup.h>

#include <algorithm>
#include <string>

#include <gtest/gtest.h>

namespace legbench::bench {
namespace {

bool has_row(const canopen::BusLoadReport& report, std::uint32_t can_id, const std::string& frame) {
  return std::any_of(report.rows.begin(), report.rows.end(),
                     [&](const canopen::BusLoadRow& row) { return row.can_id == can_id && row.frame == frame; });
}

TEST(DriveSetupBusLoad, TheHipRobotsTwoPdosAreCountedOnItsNode) {
  config::BenchConfig bench = config::default_bench_config();
  const config::ControlScenario control{};
  const master::BusLoadCheck check = master::check_bus_load(master_config(bench, control, /*lockstep=*/false));
  EXPECT_TRUE(has_row(check.report, 0x204, "hip clock node 4")) << check.text;
  EXPECT_TRUE(has_row(check.report, 0x304, "hip bring-up node 4")) << check.text;
  // The bench's own configuration at 2 ms fits, with them.
  EXPECT_TRUE(check.within) << check.text;
  EXPECT_DOUBLE_EQ(check.report.worst_cycle_completion_fraction, 1605.0 / 2000) << check.text;

  bench.hip_node = 9;
  const master::BusLoadCheck moved = master::check_bus_load(master_config(bench, control, /*lockstep=*/false));
  EXPECT_TRUE(has_row(moved.report, 0x209, "hip clock node 9")) << moved.text;
  EXPECT_TRUE(has_row(moved.report, 0x309, "hip bring-up node 9")) << moved.text;
}

// 1 ms SYNC was refused for the drives alone; with the hip robot it still is, naming its frames.
TEST(DriveSetupBusLoad, OneMillisecondSyncIsRefusedNamingTheHipRobotsFrames) {
  config::BenchConfig bench = config::default_bench_config();
  bench.sync_period_ms = 1;
  const master::BusLoadCheck check = master::check_bus_load(master_config(bench, config::ControlScenario{}, false));
  EXPECT_FALSE(check.within);
  EXPECT_NE(check.text.find("hip clock 135, hip bring-up 135"), std::string::npos) << check.text;
}

}  // namespace
}  // namespace legbench::bench
