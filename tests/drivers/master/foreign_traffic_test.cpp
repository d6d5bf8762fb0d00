// CanopenMaster against foreign traffic (canopen_master.h, "Foreign traffic"): real slaves on a
// VirtualHub, lockstep, and a second client that sends what another master, a spoofer or a node with a
// duplicate id would send. Each case is an event naming it; the control cases (the master's own
// commands, a nominal run) are none.

#include <gtest/gtest.h>

#include "master_test_support.h"

namespace legbench::master {
namespace {

using namespace std::chrono_literals;
using test::MasterBench;
using test::test_config;

constexpr canopen::NodeId kNode1{1};

can::CanFrame frame(std::uint32_t id, std::vector<std::uint8_t> data) {
  return can::CanFrame::data(id, can::IdFormat::standard, std::span<const std::uint8_t>(data.data(), data.size()));
}

// The bench brought up and running, its heartbeats seen (operational confirmed), and a second client.
class ForeignTraffic : public ::testing::Test {
 protected:
  void SetUp() override {
    bench_.bring_up();
    bench_.wait_for_clients(3);
    ASSERT_TRUE(bench_.cycle_until([&] {
      return bench_.master().status(kNode1).nmt_state == canopen::NmtState::operational;
    }, 200)) << bench_.log().dump();
  }
  void send(const can::CanFrame& f) {
    while (other_.send(f).status == can::SendStatus::would_block) bench_.master().service();
  }
  // A few lockstep cycles, for the frame to arrive and be handled.
  void cycles(int n = 3) {
    for (int i = 0; i < n; ++i) bench_.master().lockstep_cycle();
  }
  std::vector<MasterEvent> events(EventKind kind, std::uint8_t node = 0) { return bench_.log().of(kind, node); }

  MasterBench bench_{test_config({1, 2}), {.nodes = {1, 2}}};
  can::VirtualBus other_{bench_.hub().socket_path()};
};

TEST_F(ForeignTraffic, ANominalRunShowsNoneOfIt) {
  cycles(400);  // 0.8 s: 8 heartbeats and 400 TPDO1 of each node
  for (EventKind kind : {EventKind::foreign_master, EventKind::foreign_sdo_request, EventKind::duplicate_node,
                         EventKind::unexpected_nmt_state, EventKind::unexpected_boot_up, EventKind::tpdo_length,
                         EventKind::unexpected_sdo_response}) {
    EXPECT_TRUE(events(kind).empty()) << to_string(kind) << "\n" << bench_.log().dump();
  }
}

TEST_F(ForeignTraffic, AnNmtCommandFromAnotherMasterIsNamedWithItsCommandAndNode) {
  // To node 5, not ours: still another master (and our slaves go on, so the lockstep never waits).
  send(frame(canopen::kCobIdNmt, {0x80, 0x05}));
  cycles();
  const auto found = events(EventKind::foreign_master);
  ASSERT_EQ(found.size(), 1u) << bench_.log().dump();
  EXPECT_EQ(found[0].code, 0x000u | 0x80u << 16 | 0x05u << 24);
  EXPECT_EQ(found[0].node, 5);
  EXPECT_EQ(found[0].text(),
            "NMT command (enter pre-operational, node 5) that this master did not send: another master on the bus");
}

TEST_F(ForeignTraffic, ASyncOrAnRpdoFromAnotherMasterIsNamed) {
  send(frame(canopen::kCobIdSync, {}));
  send(frame(0x201, {0, 0, 0, 0, 0, 0, 0x0F, 0}));
  send(frame(0x205, {0}));  // node 5 is not ours: not our business
  cycles();
  const auto found = events(EventKind::foreign_master);
  ASSERT_EQ(found.size(), 2u) << bench_.log().dump();
  EXPECT_EQ(found[0].code, canopen::kCobIdSync);
  EXPECT_EQ(found[1].code, 0x201u);
  EXPECT_EQ(found[1].node, 1);
}

TEST_F(ForeignTraffic, AnSdoRequestOfAnotherClientIsLoggedAndItsAnswerIsNotTakenForOurs) {
  send(frame(0x601, {0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0}));  // upload 1000h:00
  cycles();
  const auto requests = events(EventKind::foreign_sdo_request, 1);
  ASSERT_EQ(requests.size(), 1u) << bench_.log().dump();
  EXPECT_EQ(requests[0].text(),
            "SDO request 0x601 (read 0x1000:00) to node 1 that this master did not send: another SDO client on the bus");
  // The slave answered it; no transfer of ours was running, so the answer is named, not used.
  const auto answers = events(EventKind::unexpected_sdo_response, 1);
  ASSERT_EQ(answers.size(), 1u) << bench_.log().dump();
  EXPECT_EQ(answers[0].code, 0x581u);
}

TEST_F(ForeignTraffic, AnEmcyFromAnUnknownNodeIsNamed) {
  send(frame(0x085, {0x10, 0x42, 0x08, 0, 0, 0, 0, 0}));
  cycles();
  const auto found = events(EventKind::unknown_node_emcy);
  ASSERT_EQ(found.size(), 1u) << bench_.log().dump();
  EXPECT_EQ(found[0].code, 0x4210u);
  EXPECT_NE(found[0].text().find("from node 5, which this master does not run"), std::string_view::npos)
      << found[0].text();
  EXPECT_TRUE(events(EventKind::emcy).empty()) << "not one of our drives' EMCYs";
}

TEST_F(ForeignTraffic, ATpdoOfAnotherLengthIsNamedAndItsValuesAreNotTaken) {
  bench_.master().lockstep_cycle();  // the slaves' TPDO1 of this SYNC is in; no SYNC follows
  const std::int64_t position = bench_.master().tpdo1_values(kNode1)[0];
  send(frame(0x181, {0x55, 0x66, 0x77, 0x08, 0x00, 0x00}));  // 6 bytes of 8 mapped
  ASSERT_TRUE(bench_.serve_until([&] { return bench_.log().has(EventKind::tpdo_length, 1); }, 2000ms))
      << bench_.log().dump();
  const auto found = events(EventKind::tpdo_length, 1);
  EXPECT_EQ(found[0].code, 1u | 6u << 8 | 8u << 16);
  EXPECT_EQ(found[0].text(), "TPDO1 of 6 bytes, 8 mapped: not the mapping this master configured");
  EXPECT_EQ(bench_.master().tpdo1_values(kNode1)[0], position) << "a short TPDO1 is not taken";
}

TEST_F(ForeignTraffic, AStateTheMasterDidNotCommandIsNamedAndOneItCommandedIsNot) {
  send(frame(0x701, {0x7F}));
  cycles();
  auto found = events(EventKind::unexpected_nmt_state, 1);
  ASSERT_EQ(found.size(), 1u) << bench_.log().dump();
  EXPECT_EQ(found[0].code, 0x7Fu);
  EXPECT_EQ(found[0].text(), "heartbeat reports NMT pre-operational, but this master put the node in operational");
  // The master's own command: node 2 goes pre-operational and says so; that is no finding.
  bench_.master().nmt(canopen::NmtCommand::enter_pre_operational, canopen::NodeId{2});
  ASSERT_TRUE(bench_.cycle_until([&] {
    return bench_.master().status(canopen::NodeId{2}).nmt_state == canopen::NmtState::pre_operational;
  }, 200)) << bench_.log().dump();
  EXPECT_TRUE(events(EventKind::unexpected_nmt_state, 2).empty()) << bench_.log().dump();
}

TEST_F(ForeignTraffic, ABootUpTheMasterDidNotCauseIsNamedAndOneItCausedIsNot) {
  send(frame(0x701, {0x00}));
  cycles();
  ASSERT_EQ(events(EventKind::unexpected_boot_up, 1).size(), 1u) << bench_.log().dump();
  EXPECT_TRUE(bench_.master().status(kNode1).pdos_expected) << "the RPDOs go on: the safe stop needs them";
  bench_.master().nmt(canopen::NmtCommand::reset_communication, canopen::NodeId{2});
  ASSERT_TRUE(bench_.serve_until([&] { return bench_.log().has(EventKind::boot_up, 2); }));
  EXPECT_TRUE(events(EventKind::unexpected_boot_up, 2).empty()) << bench_.log().dump();
}

TEST_F(ForeignTraffic, TwoHeartbeatsInOnePeriodOrAHeartbeatWithTheMastersIdAreADuplicateNodeId) {
  send(frame(0x701, {0x05}));
  send(frame(0x701, {0x05}));
  send(frame(0x77F, {0x05}));
  cycles();
  const auto on_1 = events(EventKind::duplicate_node, 1);
  ASSERT_EQ(on_1.size(), 1u) << bench_.log().dump();
  EXPECT_EQ(on_1[0].code, 0x701u);
  const auto on_master = events(EventKind::duplicate_node, 127);
  ASSERT_EQ(on_master.size(), 1u) << bench_.log().dump();
  EXPECT_EQ(on_master[0].code, 0x77Fu);
}

TEST_F(ForeignTraffic, TwoTpdo1AfterOneSyncAreADuplicateNodeId) {
  bench_.master().lockstep_cycle();  // the slaves' TPDO1 of this SYNC is in
  send(frame(0x181, {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x37, 0x02}));
  ASSERT_TRUE(bench_.serve_until([&] { return bench_.log().has(EventKind::duplicate_node, 1); }, 2000ms))
      << bench_.log().dump();
  EXPECT_EQ(events(EventKind::duplicate_node, 1)[0].code, 0x181u);
}

// Late answers are not a second node: TPDO1s that come one SYNC late for a while (none after one SYNC,
// then one, ..., then two after one SYNC as the node catches up) are still one per SYNC. Counting TPDO1s
// per period took the catching-up period for a duplicate (a real-time run on a loaded host did).
TEST_F(ForeignTraffic, TpdosThatComeLateAndCatchUpAreNoDuplicate) {
  bench_.slaves().node(1).late_tpdo1 = 5;
  cycles(20);
  EXPECT_TRUE(events(EventKind::duplicate_node).empty()) << bench_.log().dump();
  EXPECT_EQ(bench_.slaves().node(1).late_tpdo1.load(), 0);  // the late answers were all sent
}

// The heartbeat is due from the moment 1017h is written, not from the first one heard: a node whose
// heartbeat never comes is lost too (before, it was never watched).
TEST(CanopenMasterHeartbeat, ANodeWhoseFirstHeartbeatNeverComesIsLost) {
  MasterBench bench(test_config({1}), {.nodes = {1}});
  bench.slaves().node(1).heartbeat_silent = true;
  bench.bring_up();
  // Consumer time 300 ms: 150 cycles of 2 ms from the write; 200 is enough, and more would not help.
  ASSERT_TRUE(bench.cycle_until([&] { return bench.log().has(EventKind::heartbeat_lost, 1); }, 200)) << bench.log().dump();
  EXPECT_TRUE(bench.master().status(kNode1).heartbeat_lost);
}

}  // namespace
}  // namespace legbench::master
