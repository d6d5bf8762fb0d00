// The pieces of the master that need no bus: the clocks, the event queue, the cyclic PDO sets and
// the bus-load verdict.

#include <gtest/gtest.h>

#include <sstream>

#include <legbench/drivers/cia402/default_pdos.h>
#include <legbench/drivers/master/bus_clock.h>
#include <legbench/drivers/master/canopen_master.h>
#include <legbench/drivers/master/cyclic_pdos.h>
#include <legbench/drivers/master/master_event.h>
#include "master_test_support.h"

namespace legbench::master {
namespace {

using namespace std::chrono_literals;

TEST(BusClock, LockstepTimeIsSyncCountTimesPeriod) {
  LockstepBusClock clock;
  EXPECT_EQ(clock.now(), 0ns);
  EXPECT_TRUE(clock.is_lockstep());
  for (int i = 0; i < 5; ++i) clock.on_sync(2ms);
  EXPECT_EQ(clock.now(), 10ms);
  EXPECT_EQ(clock.syncs(), 5u);
}

TEST(BusClock, SteadyClockIsMonotonicAndIgnoresSyncs) {
  SteadyBusClock clock;
  const auto a = clock.now();
  clock.on_sync(1h);
  EXPECT_FALSE(clock.is_lockstep());
  EXPECT_GE(clock.now(), a);
  EXPECT_LT(clock.now(), 1h) << "a SYNC does not move real time";
}

TEST(EventQueue, DropsTheOldestWhenFullAndCountsIt) {
  EventQueue queue(3);
  for (std::uint32_t i = 0; i < 5; ++i) {
    MasterEvent event;
    event.code = i;
    event.set_text("event %u", static_cast<unsigned>(i));
    queue.push(event);
  }
  EXPECT_EQ(queue.size(), 3u);
  EXPECT_EQ(queue.dropped(), 2u);
  MasterEvent event;
  ASSERT_TRUE(queue.pop(event));
  EXPECT_EQ(event.code, 2u);
  EXPECT_EQ(event.text(), "event 2");
}

TEST(MasterEvent, LongTextIsCutNotOverrun) {
  MasterEvent event;
  const std::string long_text(500, 'x');
  event.set_text("%s", long_text.c_str());
  EXPECT_EQ(event.text().size(), MasterEvent::kTextCapacity - 1);
  event.kind = EventKind::emcy;
  event.node = 2;
  event.time = 1500ms;
  event.set_text("EMCY 0x8611");
  std::ostringstream out;
  out << event;
  EXPECT_EQ(out.str(), "1.500000 s node 2 emcy: EMCY 0x8611");
}

TEST(CyclicPdos, DefaultSetConfiguresExactlyTheDefaultPdos) {
  for (std::uint8_t id : {1, 2, 3, 127}) {
    const auto node = *canopen::NodeId::from(id);
    EXPECT_EQ(configuration_writes(node, CyclicPdoSet{}), cia402::default_pdos::pdo_configuration(node));
  }
}

TEST(CyclicPdos, EachModeHasAnEightByteRpdo1WithItsTargetAndTheControlword) {
  namespace o = cia402::object;
  struct Case {
    cia402::Mode mode;
    canopen::ObjectAddress target;
  };
  for (const Case c : {Case{cia402::Mode::cyclic_sync_position, o::kTargetPosition.address},
                       Case{cia402::Mode::cyclic_sync_velocity, o::kTargetVelocity.address},
                       Case{cia402::Mode::cyclic_sync_torque, o::kTargetTorque.address}}) {
    const auto mapping = rpdo1_mapping_for(c.mode);
    EXPECT_EQ(mapping.byte_length(), 8u) << c.mode;
    EXPECT_EQ(find_entry(mapping, c.target), 0u) << c.mode;
    EXPECT_TRUE(find_entry(mapping, o::kControlword.address).has_value()) << c.mode;
    EXPECT_TRUE(find_entry(mapping, o::kTorqueOffset.address).has_value()) << c.mode;
  }
  EXPECT_EQ(find_entry(kCstRpdo1Mapping, o::kMaxTorque.address), 3u);
  EXPECT_FALSE(find_entry(kCsvRpdo1Mapping, o::kTargetPosition.address).has_value());
}

TEST(CyclicPdos, Tpdo2OffIsSwitchedOffOnTheNode) {
  CyclicPdoSet set;
  set.tpdo2 = {};
  const auto writes = configuration_writes(canopen::NodeId{4}, set);
  bool tpdo2_off = false;
  for (const auto& write : writes) {
    if (write.object == canopen::ObjectAddress{0x1801, 1}) {
      const auto cob = canopen::PdoCobId::from_u32(canopen::from_le_bytes<std::uint32_t>(
          std::span<const std::uint8_t, 4>(write.data.data(), 4)));
      tpdo2_off = !cob.valid && cob.can_id == 0x284;
    }
  }
  EXPECT_TRUE(tpdo2_off);
}

TEST(BusLoad, TheDefaultThreeDrivesAt2msFitAndAHundredKbitBusDoesNot) {
  const MasterConfig fits = test::test_config();
  const BusLoadCheck ok = check_bus_load(fits);
  EXPECT_TRUE(ok.within) << ok.text;
  EXPECT_GT(ok.report.load_fraction, 0.1);

  MasterConfig slow = test::test_config();
  slow.bitrate_bps = 125'000;
  const BusLoadCheck over = check_bus_load(slow);
  EXPECT_FALSE(over.within);
  EXPECT_NE(over.text.find("TPDO1"), std::string::npos) << over.text;
}

TEST(BusLoad, MasterRefusesToConfigureAConfigurationOverBudgetWithTheExplanation) {
  MasterConfig slow = test::test_config({1});
  slow.bitrate_bps = 125'000;
  slow.sync_period = 1ms;
  test::MasterBench bench(slow, {}, false);
  const auto result = bench.master().configure_node(canopen::NodeId{1});
  ASSERT_FALSE(result);
  EXPECT_NE(result.error().find("does not fit the bus"), std::string::npos) << result.error();
  EXPECT_NE(result.error().find("SYNC"), std::string::npos) << result.error();
  EXPECT_TRUE(bench.log().has(EventKind::bus_load, 1));
  EXPECT_TRUE(bench.master().sdo_idle()) << "nothing was queued";
}

TEST(MasterConfig, RejectsANodeTwiceAndTheMastersOwnId) {
  can::VirtualHub hub(test::unpaced_hub("cfg"));
  hub.start();
  can::VirtualBus bus(hub.socket_path());
  LockstepBusClock clock;
  MasterConfig twice = test::test_config({1, 1});
  EXPECT_THROW(CanopenMaster(bus, clock, twice), std::invalid_argument);
  MasterConfig own = test::test_config({127});
  EXPECT_THROW(CanopenMaster(bus, clock, own), std::invalid_argument);
}

}  // namespace
}  // namespace legbench::master
