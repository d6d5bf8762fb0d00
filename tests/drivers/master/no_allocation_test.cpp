// The cyclic path allocates nothing: with three drives enabled and tracking, a window of lockstep
// cycles (update, set-points, service with TPDOs, heartbeats, RPDO packing, SYNC, the wait) counts
// zero heap allocations in the whole process (the test slaves' SYNC path is allocation-free too).

#include <gtest/gtest.h>

#include <cmath>

#include "master_test_support.h"
#include "tests/support/allocation_counter.h"

namespace legbench::master {
namespace {

TEST(MasterNoAllocation, LockstepCyclesWithThreeEnabledDrivesAllocateNothing) {
  test::MasterBench bench;
  bench.bring_up();
  std::vector<std::unique_ptr<Cia402Drive>> drives;
  for (std::uint8_t id : {1, 2, 3}) {
    drives.push_back(std::make_unique<Cia402Drive>(bench.master(), *canopen::NodeId::from(id),
                                                   DriveConfig{.units = test::test_units()}));
    drives.back()->enable();
  }
  const auto step = [&](int k) {
    for (auto& d : drives) {
      d->update();
      d->set_position(0.1 * std::sin(k * 0.01), 0.5);
    }
    bench.master().lockstep_cycle();
  };
  for (int k = 0; k < 100; ++k) step(k);  // enabled, TPDO2 phase learned, heartbeats flowing
  for (auto& d : drives) ASSERT_TRUE(d->enabled());
  MasterEvent event;
  while (bench.master().events().pop(event)) {
  }
  std::uint64_t allocations = 0;
  {
    legbench::test::AllocationWindow window;
    for (int k = 100; k < 400; ++k) step(k);  // 600 ms of virtual time: heartbeats both ways
    allocations = window.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_GE(bench.master().status(canopen::NodeId{3}).tpdo1_received, 390u);
  EXPECT_EQ(bench.master().stats().lockstep_waits_timed_out, 0u);
}

TEST(MasterNoAllocation, ReportingAnEventAllocatesNothing) {
  test::MasterBench bench(test::test_config({1}), {}, false);
  legbench::test::AllocationWindow window;
  for (int i = 0; i < 1000; ++i) bench.master().report(EventKind::emcy, 1, 0x8611, "EMCY 0x%04X %s", 0x8611, "x");
  EXPECT_EQ(window.count(), 0u);
}

}  // namespace
}  // namespace legbench::master
