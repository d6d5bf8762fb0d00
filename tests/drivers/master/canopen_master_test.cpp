// CanopenMaster against real slaves over a VirtualHub (pacing off), lockstep: boot-up, identity
// check, PDO configuration, SDO results and aborts, heartbeat loss, missing TPDOs, bus errors.

#include <gtest/gtest.h>

#include <legbench/drivers/cia402/objects.h>
#include "master_test_support.h"

namespace legbench::master {
namespace {

using namespace std::chrono_literals;
using test::MasterBench;
using test::test_config;

constexpr canopen::NodeId kNode1{1};
constexpr canopen::NodeId kNode2{2};

TEST(CanopenMaster, BootsConfiguresAndStartsThreeNodes) {
  MasterBench bench;
  bench.bring_up();
  auto& log = bench.log();
  for (std::uint8_t id : {1, 2, 3}) {
    const auto node = *canopen::NodeId::from(id);
    EXPECT_TRUE(log.has(EventKind::boot_up, id)) << log.dump();
    EXPECT_TRUE(log.has(EventKind::configured, id)) << log.dump();
    const NodeStatus& status = bench.master().status(node);
    EXPECT_EQ(status.device_type, kCia402DeviceType);
    EXPECT_EQ(status.vendor_id, test::kTestVendorId);
    EXPECT_EQ(status.product_code, test::kTestProductCode);
    // The slave's dictionary holds the configuration the master wrote.
    auto& od = bench.slaves().node(id).dictionary;
    EXPECT_EQ(od.value<std::uint32_t>({0x1600, 1}), 0x607A0020u);
    EXPECT_EQ(od.value<std::uint32_t>({0x1600, 3}), 0x60400010u);
    EXPECT_EQ(od.value<std::uint8_t>({0x1600, 0}), 3u);
    EXPECT_EQ(od.value<std::uint32_t>({0x1A01, 2}), 0x30D10220u);
    EXPECT_EQ(od.value<std::uint8_t>({0x1801, 2}), 5u) << "TPDO2 every 5th SYNC";
    EXPECT_EQ(od.value<std::uint32_t>({0x1800, 1}), 0x40000180u + id) << "valid, no RTR";
    EXPECT_EQ(od.value<std::uint32_t>({0x1401, 1}), 0x80000300u + id) << "RPDO2 off";
    EXPECT_EQ(od.value<std::uint16_t>({0x1017, 0}), 100u);
  }
  EXPECT_TRUE(log.of(EventKind::sdo_abort).empty()) << log.dump();
  // Started: TPDO1 every SYNC, TPDO2 every 5th once its phase is known.
  ASSERT_TRUE(bench.cycle_until([&] { return bench.master().status(kNode1).tpdo1_received >= 60; }, 80));
  EXPECT_TRUE(bench.log().has(EventKind::nmt_state, 1)) << "the heartbeat reported operational";
  const auto& status = bench.master().status(kNode1);
  EXPECT_GE(status.tpdo2_received, 11u);
  EXPECT_LE(status.tpdo2_received, 12u);
  EXPECT_EQ(status.tpdo_missed, 0u);
  EXPECT_EQ(bench.master().stats().lockstep_waits_timed_out, 0u);
  EXPECT_EQ(bench.master().tpdo1_values(kNode1)[cia402::default_pdos::tpdo1::kPositionActualValue], 12345);
  EXPECT_EQ(bench.master().status(kNode1).nmt_state, canopen::NmtState::operational);
}

TEST(CanopenMaster, Tpdo2ValuesArriveOnTheirSyncsAndAreWaitedForOnceThePhaseIsKnown) {
  MasterBench bench;
  bench.bring_up();
  // Let the phase be learned, then every 5th cycle the TPDO2 counter must have moved by 5.
  ASSERT_TRUE(bench.cycle_until([&] { return bench.master().status(kNode2).tpdo2_received >= 2; }, 20));
  std::int64_t last = bench.master().tpdo2_values(kNode2)[1];
  for (int i = 0; i < 20; ++i) {
    bench.master().lockstep_cycle();
    const std::int64_t now = bench.master().tpdo2_values(kNode2)[1];
    EXPECT_TRUE(now == last || now == last + 5) << now << " after " << last;
    last = now;
  }
  EXPECT_EQ(bench.master().status(kNode2).tpdo_missed, 0u);
}

TEST(CanopenMaster, IdentityMismatchIsReportedAndStopsTheConfiguration) {
  MasterConfig config = test_config({1});
  config.nodes[0].expected_product_code = 0x12345678;
  MasterBench bench(config, {.nodes = {1}});
  bench.master().reset_communication_all();
  ASSERT_TRUE(bench.serve_until([&] { return bench.master().status(kNode1).setup == NodeSetup::booted; }));
  ASSERT_TRUE(bench.master().configure_node(kNode1));
  ASSERT_TRUE(bench.cycle_until([&] { return bench.master().status(kNode1).setup == NodeSetup::failed; }, 50))
      << bench.log().dump();
  const auto mismatch = bench.log().of(EventKind::identity_mismatch, 1);
  ASSERT_EQ(mismatch.size(), 1u) << bench.log().dump();
  EXPECT_EQ(mismatch[0].code, test::kTestProductCode);
  EXPECT_NE(mismatch[0].text().find("0x1018:02 product code is 0x63500000 (4 bytes), expected 0x12345678"),
            std::string::npos)
      << mismatch[0].text();
  EXPECT_TRUE(bench.log().has(EventKind::configuration_failed, 1));
  EXPECT_EQ(bench.slaves().node(1).dictionary.value<std::uint16_t>({0x1017, 0}), 0u)
      << "nothing was written after the mismatch";
  EXPECT_TRUE(bench.master().sdo_idle());
}

TEST(CanopenMaster, SdoAbortIsReportedWithItsCia301NameAndPolledByTicket) {
  MasterBench bench(test_config({1}), {.nodes = {1}});
  bool called = false;
  const std::uint32_t missing = bench.master().sdo_write_value<std::uint32_t>(
      kNode1, {0x2FFF, 0}, 7, [&](const SdoResult& r) { called = !r.ok; });
  const std::uint32_t read_only = bench.master().sdo_write_value<std::uint32_t>(kNode1, {0x1000, 0}, 7);
  const std::uint32_t read = bench.master().sdo_read(kNode1, {0x1018, 1});
  ASSERT_TRUE(bench.cycle_until([&] { return bench.master().sdo_idle(); }, 10));
  EXPECT_TRUE(called);
  const auto r1 = bench.master().sdo_result(missing);
  ASSERT_TRUE(r1.has_value());
  EXPECT_FALSE(r1->ok);
  EXPECT_EQ(r1->abort, canopen::AbortCode::object_does_not_exist);
  EXPECT_EQ(r1->origin, canopen::AbortOrigin::server);
  EXPECT_EQ(bench.master().sdo_result(read_only)->abort, canopen::AbortCode::write_of_read_only);
  const auto r3 = bench.master().sdo_result(read);
  ASSERT_TRUE(r3 && r3->ok);
  EXPECT_EQ(r3->data, (std::vector<std::uint8_t>{0xFB, 0, 0, 0}));
  const auto aborts = bench.log().of(EventKind::sdo_abort, 1);
  ASSERT_EQ(aborts.size(), 2u);
  EXPECT_EQ(aborts[0].code, 0x06020000u);
  EXPECT_NE(aborts[0].text().find("0x2FFF:00"), std::string::npos) << aborts[0].text();
  EXPECT_NE(aborts[0].text().find("object does not exist"), std::string::npos) << aborts[0].text();
  EXPECT_FALSE(bench.master().sdo_result(12345).has_value());
}

TEST(CanopenMaster, SilentNodeTimesOutItsSdoOnVirtualTimeAndIsNotWaitedForAgain) {
  MasterConfig config = test_config({1, 2});
  config.lockstep_guard = 50ms;
  MasterBench bench(config, {.nodes = {1, 2}});
  bench.slaves().node(2).silent = true;
  const auto ticket = bench.master().sdo_read(kNode2, {0x1000, 0});
  // First cycle: waits the guard for node 2's SDO answer, then reports it missing.
  EXPECT_FALSE(bench.master().lockstep_cycle());
  EXPECT_TRUE(bench.master().status(kNode2).missing);
  EXPECT_TRUE(bench.log().has(EventKind::missing_tpdo, 2));
  // 500 ms of virtual time later (250 SYNCs of 2 ms) the SDO client gives up; no more guard waits.
  ASSERT_TRUE(bench.cycle_until([&] { return bench.master().sdo_result(ticket).has_value(); }, 300));
  EXPECT_EQ(bench.master().stats().lockstep_waits_timed_out, 1u);
  const auto result = bench.master().sdo_result(ticket);
  EXPECT_EQ(result->abort, canopen::AbortCode::protocol_timed_out);
  EXPECT_EQ(result->origin, canopen::AbortOrigin::client);
  EXPECT_EQ(bench.clock().now(), std::chrono::nanoseconds(bench.clock().syncs() * 2ms));
  EXPECT_GE(bench.clock().now(), 500ms);
  const auto aborts = bench.log().of(EventKind::sdo_abort, 2);
  ASSERT_EQ(aborts.size(), 1u);
  EXPECT_NE(aborts[0].text().find("SDO protocol timed out"), std::string::npos) << aborts[0].text();
  // Node 1 was never held up.
  EXPECT_FALSE(bench.master().status(kNode1).missing);
  // It speaks again: answering, and waited for again.
  bench.slaves().node(2).silent = false;
  bench.master().sdo_read(kNode2, {0x1000, 0});
  ASSERT_TRUE(bench.serve_until([&] { return bench.log().has(EventKind::node_answering, 2); })) << bench.log().dump();
}

TEST(CanopenMaster, SilentDriveCannotHangALockstepRun) {
  MasterConfig config = test_config();
  config.lockstep_guard = 50ms;
  MasterBench bench(config);
  bench.bring_up();
  // Heartbeat monitoring starts with the first heartbeat (every 50 SYNCs).
  ASSERT_TRUE(bench.cycle_until([&] { return bench.log().has(EventKind::nmt_state, 2); }, 60));
  bench.slaves().node(2).silent = true;
  int timed_out = 0;
  for (int i = 0; i < 200; ++i) timed_out += bench.master().lockstep_cycle() ? 0 : 1;
  EXPECT_EQ(timed_out, 1) << "one guard wait, then node 2 is not waited for";
  EXPECT_TRUE(bench.master().status(kNode2).missing);
  const auto missing = bench.log().of(EventKind::missing_tpdo, 2);
  ASSERT_GE(missing.size(), 1u);
  EXPECT_EQ(missing[0].code, 1u) << "TPDO1";
  EXPECT_FALSE(bench.log().has(EventKind::missing_tpdo, 1));
  // Node 2's heartbeat stopped with it: lost after 300 ms of virtual time.
  EXPECT_TRUE(bench.log().has(EventKind::heartbeat_lost, 2)) << bench.log().dump();
  bench.slaves().node(2).silent = false;
  ASSERT_TRUE(bench.cycle_until([&] { return !bench.master().status(kNode2).missing; }, 5));
  EXPECT_TRUE(bench.log().has(EventKind::node_answering, 2));
  ASSERT_TRUE(bench.cycle_until([&] { return bench.log().has(EventKind::heartbeat_resumed, 2); }, 60));
}

// The master's connection with a transmit queue that is full for SYNCs while `refuse_sync` is set.
class SyncRefusingBus final : public can::Bus {
 public:
  explicit SyncRefusingBus(can::Bus& bus) : bus_(bus) {}
  bool refuse_sync = false;
  int refuse_next_syncs = 0;  // this many send attempts of a SYNC refused, then taken
  std::string_view name() const override { return bus_.name(); }
  bool supports_fd() const override { return bus_.supports_fd(); }
  can::SendResult send(const can::CanFrame& frame) override {
    if (frame.id() == canopen::kCobIdSync && (refuse_sync || refuse_next_syncs > 0)) {
      if (refuse_next_syncs > 0) --refuse_next_syncs;
      return {can::SendStatus::would_block, 0};
    }
    return bus_.send(frame);
  }
  can::ReceiveResult receive(can::CanFrame& frame, std::chrono::nanoseconds timeout) override { return bus_.receive(frame, timeout); }
  int poll_fd() const override { return bus_.poll_fd(); }
  void set_filters(std::span<const can::CanFilter> filters) override { bus_.set_filters(filters); }
  can::ErrorState error_state() const override { return bus_.error_state(); }

 private:
  can::Bus& bus_;
};

TEST(CanopenMaster, ASyncTheBusDidNotTakeIsOwedNoAnswerAndLeavesNoReadingAged) {
  SyncRefusingBus* refusing = nullptr;
  MasterBench bench(test_config({1}), {.nodes = {1}}, true, [&](can::Bus& bus) {
    auto wrapper = std::make_unique<SyncRefusingBus>(bus);
    refusing = wrapper.get();
    return wrapper;
  });
  bench.bring_up();
  ASSERT_TRUE(bench.cycle_until([&] { return bench.master().status(kNode1).tpdo1_received >= 3; }, 10));
  // Three SYNCs the transmit queue refuses: no drive hears them.
  refusing->refuse_sync = true;
  for (int i = 0; i < 3; ++i) bench.master().cycle();
  refusing->refuse_sync = false;
  EXPECT_GE(bench.master().stats().send_failures, 3u);
  // From the next SYNC on, each answer is that SYNC's: the reading is fresh, not three SYNCs old.
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(bench.master().lockstep_cycle()) << bench.log().dump();
  const NodeStatus& status = bench.master().status(kNode1);
  EXPECT_EQ(status.sync_of_last_tpdo1, bench.master().syncs_sent());
  EXPECT_FALSE(bench.log().has(EventKind::duplicate_node, 1));
}

TEST(CanopenMaster, WithATransmitWaitASyncTheQueueRefusesForAMomentGoesOutLate) {
  SyncRefusingBus* refusing = nullptr;
  MasterConfig config = test_config({1});
  config.transmit_wait = 5s;  // bounds a failing test only
  MasterBench bench(config, {.nodes = {1}}, true, [&](can::Bus& bus) {
    auto wrapper = std::make_unique<SyncRefusingBus>(bus);
    refusing = wrapper.get();
    return wrapper;
  });
  bench.bring_up();
  ASSERT_TRUE(bench.cycle_until([&] { return bench.master().status(kNode1).tpdo1_received >= 3; }, 10));
  const std::uint64_t failures = bench.master().stats().send_failures;
  refusing->refuse_next_syncs = 3;
  ASSERT_TRUE(bench.master().lockstep_cycle()) << bench.log().dump();
  EXPECT_EQ(refusing->refuse_next_syncs, 0);
  EXPECT_EQ(bench.master().stats().send_failures, failures);
  EXPECT_EQ(bench.master().syncs_refused(), 0u);
  EXPECT_EQ(bench.master().status(kNode1).sync_of_last_tpdo1, bench.master().syncs_sent());
}

TEST(CanopenMaster, RealTimeCycleReportsAMissingTpdoBeforeTheNextSync) {
  MasterBench bench(test_config({1}), {.nodes = {1}});
  bench.bring_up();
  ASSERT_TRUE(bench.cycle_until([&] { return bench.master().status(kNode1).tpdo1_received >= 3; }, 10));
  bench.slaves().node(1).silent = true;
  bench.master().cycle();  // SYNC: TPDO1 owed
  bench.master().cycle();  // next SYNC: still owed -> missing
  bench.master().cycle();
  const auto missing = bench.log().of(EventKind::missing_tpdo, 1);
  ASSERT_EQ(missing.size(), 1u) << "reported once per streak, counted every time";
  EXPECT_GE(bench.master().status(kNode1).tpdo_missed, 2u);
  EXPECT_NE(missing[0].text().find("did not arrive before the next SYNC"), std::string::npos);
  EXPECT_TRUE(bench.master().status(kNode1).missing);
  bench.slaves().node(1).silent = false;
  bench.master().cycle();
  ASSERT_TRUE(bench.serve_until([&] { return !bench.master().status(kNode1).missing; }));
  EXPECT_TRUE(bench.log().has(EventKind::node_answering, 1));
}

TEST(CanopenMaster, HeartbeatLossAndResumeAreReported) {
  MasterBench bench(test_config({1}), {.nodes = {1}});
  bench.bring_up();
  ASSERT_TRUE(bench.cycle_until([&] { return bench.log().has(EventKind::nmt_state, 1); }, 100));
  bench.slaves().node(1).heartbeat_silent = true;
  ASSERT_TRUE(bench.cycle_until([&] { return bench.log().has(EventKind::heartbeat_lost, 1); }, 300));
  EXPECT_TRUE(bench.master().status(kNode1).heartbeat_lost);
  const auto lost = bench.log().of(EventKind::heartbeat_lost, 1)[0];
  bench.slaves().node(1).heartbeat_silent = false;
  ASSERT_TRUE(bench.cycle_until([&] { return bench.log().has(EventKind::heartbeat_resumed, 1); }, 100));
  EXPECT_FALSE(bench.master().status(kNode1).heartbeat_lost);
  EXPECT_FALSE(bench.master().status(kNode1).missing) << "TPDOs never stopped";
  EXPECT_NE(lost.text().find("300.0 ms"), std::string::npos) << lost.text();
}

TEST(CanopenMaster, ARestartedNodeIsReportedAndMustBeConfiguredAgain) {
  MasterBench bench(test_config({1}), {.nodes = {1}});
  bench.bring_up();
  bench.master().lockstep_cycle();
  bench.master().nmt(canopen::NmtCommand::reset_communication, kNode1);
  ASSERT_TRUE(bench.serve_until([&] { return bench.log().of(EventKind::boot_up, 1).size() == 2; }));
  EXPECT_EQ(bench.master().status(kNode1).setup, NodeSetup::booted);
  EXPECT_FALSE(bench.master().status(kNode1).pdos_expected);
  EXPECT_NE(bench.log().of(EventKind::boot_up, 1)[1].text().find("configured again"), std::string::npos);
}

TEST(CanopenMaster, ABootUpDuringConfigurationStartsTheConfigurationAgain) {
  MasterBench bench(test_config({1}), {.nodes = {1}});
  bench.master().reset_communication_all();
  ASSERT_TRUE(bench.serve_until([&] { return bench.master().status(kNode1).setup == NodeSetup::booted; }));
  ASSERT_TRUE(bench.master().configure_node(kNode1));
  bench.master().service();  // the first SDO request is out
  bench.master().nmt(canopen::NmtCommand::reset_communication, kNode1);
  ASSERT_TRUE(bench.cycle_until([&] { return bench.master().configured(kNode1); }, 50)) << bench.log().dump();
  const auto boot_ups = bench.log().of(EventKind::boot_up, 1);
  ASSERT_EQ(boot_ups.size(), 2u) << bench.log().dump();
  EXPECT_NE(boot_ups[1].text().find("configuring it again"), std::string::npos) << boot_ups[1].text();
  EXPECT_FALSE(bench.log().has(EventKind::configuration_failed, 1)) << bench.log().dump();
  EXPECT_EQ(bench.log().of(EventKind::configured, 1).size(), 1u);
  EXPECT_EQ(bench.slaves().node(1).dictionary.value<std::uint32_t>({0x1600, 1}), 0x607A0020u);
}

TEST(CanopenMaster, EmcyIsDecodedAndNamedPerNode) {
  MasterBench bench;
  bench.bring_up();
  bench.slaves().node(3).inject_emcy = canopen::emcy_code::kExcessTemperatureDevice;
  ASSERT_TRUE(bench.cycle_until([&] { return bench.log().has(EventKind::emcy, 3); }, 5));
  const auto emcy = bench.log().of(EventKind::emcy, 3)[0];
  EXPECT_EQ(emcy.code, 0x4210u);
  EXPECT_NE(emcy.text().find("0x4210"), std::string::npos) << emcy.text();
  EXPECT_NE(emcy.text().find("temperature"), std::string::npos) << emcy.text();
  EXPECT_NE(emcy.text().find("error register 0x01 (generic)"), std::string::npos) << emcy.text();
  EXPECT_EQ(bench.master().status(*canopen::NodeId::from(3)).emcy_count, 1u);
  EXPECT_FALSE(bench.log().has(EventKind::emcy, 1));
}

TEST(CanopenMaster, BusErrorStatesAreReportedAsEvents) {
  MasterBench bench(test_config({1}), {.nodes = {1}});
  ASSERT_EQ(bench.hub().command("error-frame class=crtl crtl=0x20"), "ok");  // CAN_ERR_CRTL_TX_PASSIVE
  ASSERT_TRUE(bench.serve_until([&] { return bench.log().has(EventKind::bus_error_state); }));
  ASSERT_EQ(bench.hub().command("bus-off"), "ok");
  ASSERT_TRUE(bench.serve_until([&] { return bench.master().bus_error_state() == can::ErrorState::bus_off; }));
  ASSERT_EQ(bench.hub().command("restart"), "ok");
  ASSERT_TRUE(bench.serve_until([&] { return bench.master().bus_error_state() != can::ErrorState::bus_off; }));
  const auto states = bench.log().of(EventKind::bus_error_state);
  ASSERT_GE(states.size(), 3u) << bench.log().dump();
  EXPECT_NE(states[0].text().find("passive"), std::string::npos) << states[0].text();
  EXPECT_EQ(states[1].code, static_cast<std::uint32_t>(can::ErrorState::bus_off));
  EXPECT_GE(bench.master().stats().error_frames, 3u);
}

TEST(CanopenMaster, MasterSendsItsHeartbeatAsNode127) {
  MasterBench bench(test_config({1}), {}, false);
  can::VirtualBus listener(bench.hub().socket_path());
  bench.wait_for_clients(2);
  for (int i = 0; i < 120; ++i) bench.master().lockstep_cycle();  // 240 ms: heartbeats at 0, 100, 200 ms
  int heartbeats = 0;
  can::CanFrame frame;
  while (listener.receive(frame, std::chrono::milliseconds(200)).ok()) {
    if (frame.id() != 0x77Fu) continue;
    ++heartbeats;
    ASSERT_EQ(frame.length(), 1u);
    EXPECT_EQ(frame.payload()[0], 0x05) << "operational";
  }
  EXPECT_EQ(heartbeats, 3);
}

}  // namespace
}  // namespace legbench::master
