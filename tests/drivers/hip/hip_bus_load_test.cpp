// The hip robot's two PDOs in the bus-load calculator: each an 8-byte frame every SYNC on its own
// COB-ID, by hand beside the three drives at 2 ms and 1 Mbit/s.
#include <legbench/drivers/hip/hip_bus_load.h>

#include <algorithm>

#include <gtest/gtest.h>

#include <legbench/drivers/hip/hip_bring_up_pdo.h>
#include <legbench/drivers/hip/hip_time_pdo.h>

namespace {

using namespace legbench;

const canopen::BusLoadRow* row_with_id(const canopen::BusLoadReport& report, std::uint32_t can_id) {
  const auto it = std::find_if(report.rows.begin(), report.rows.end(),
                               [&](const canopen::BusLoadRow& row) { return row.can_id == can_id; });
  return it == report.rows.end() ? nullptr : &*it;
}

TEST(HipBusLoad, TheClockAndTheBringUpSetPointAreEightBytesEverySyncOnTheirCobIds) {
  const canopen::NodeLoad hip = hip::hip_robot_bus_load(canopen::NodeId{4});
  EXPECT_EQ(hip.node.value(), 4);
  EXPECT_EQ(hip.heartbeat_period.count(), 0);
  ASSERT_EQ(hip.pdos.size(), 2u);
  EXPECT_EQ(hip.pdos[0].cob_id->can_id, hip::scenario_clock_cob_id(canopen::NodeId{4}));
  EXPECT_EQ(hip.pdos[1].cob_id->can_id, hip::bring_up_cob_id(canopen::NodeId{4}));
  for (const canopen::PdoLoad& pdo : hip.pdos) {
    EXPECT_EQ(pdo.direction, canopen::PdoDirection::receive);
    EXPECT_EQ(pdo.data_bytes, 8u);
    EXPECT_EQ(std::get<canopen::SyncEvery>(pdo.transmission).every_n, 1u);
  }
}

TEST(HipBusLoad, BesideTheThreeDrivesAt2msTheyAdd270BitsToEveryCycle) {
  canopen::BusLoadConfig config = canopen::legbench_default_config();
  const canopen::BusLoadReport drives = canopen::calculate_bus_load(config);
  config.nodes.push_back(hip::hip_robot_bus_load(canopen::NodeId{4}));
  const canopen::BusLoadReport report = canopen::calculate_bus_load(config);

  const canopen::BusLoadRow* clock = row_with_id(report, 0x204);
  const canopen::BusLoadRow* bring_up = row_with_id(report, 0x304);
  ASSERT_NE(clock, nullptr);
  ASSERT_NE(bring_up, nullptr);
  EXPECT_EQ(clock->frame, "hip clock node 4");
  EXPECT_EQ(bring_up->frame, "hip bring-up node 4");
  for (const canopen::BusLoadRow* row : {clock, bring_up}) {
    EXPECT_EQ(row->bits_per_frame, 135u);
    EXPECT_DOUBLE_EQ(row->frames_per_s, 500.0);
    EXPECT_EQ(row->cycle_role, canopen::CycleRole::burst);
  }
  // 475 600 bit/s of the drives (SYNC, PDOs, heartbeats) + 2 x 135 x 500.
  EXPECT_DOUBLE_EQ(drives.total_bits_per_s, 475'600);
  EXPECT_DOUBLE_EQ(report.total_bits_per_s, 475'600 + 135'000);
  // The burst: SYNC 55 + 9 x 135 of the drives + 2 x 135; one heartbeat may block it.
  EXPECT_EQ(report.worst_cycle_bits, 1270u + 270u);
  EXPECT_EQ(report.worst_cycle_completion_bits, 1270u + 270u + 65u);
  EXPECT_DOUBLE_EQ(report.worst_cycle_completion_fraction, 1605.0 / 2000);
  // Over the 70 % the drives alone fit in, within the master's cycle budget of 85 %.
  EXPECT_TRUE(drives.within(0.70));
  EXPECT_FALSE(report.within(0.70));
  EXPECT_TRUE(report.within(0.70, 0.85));
  const std::string text = report.explain(0.70, 0.85);
  EXPECT_EQ(text.rfind("within the bus-load budget of 70.00 % (load) and 85.00 % (SYNC cycle): load 61.06 %, worst "
                       "SYNC cycle 80.25 %",
                       0),
            0u)
      << text;
  EXPECT_NE(text.find("hip clock 135, hip bring-up 135"), std::string::npos) << text;
}

}  // namespace
