// One emulated drive from the bus side: NMT and boot-up, heartbeat producer and consumer, the CiA 301
// PDO mapping procedure through a real SdoClient (cia402::default_pdos::pdo_configuration) and its
// rules, SYNC -> TPDOs with the OD's content, and every CiA 402 transition driven by controlwords.

#include <legbench/drivers/emulator/emulated_drive.h>

#include <gtest/gtest.h>

#include <legbench/drivers/canopen/heartbeat.h>
#include <legbench/drivers/cia402/controlword.h>
#include <legbench/drivers/cia402/default_pdos.h>
#include <legbench/drivers/cia402/homing.h>
#include <legbench/drivers/cia402/state_machine.h>
#include "tests/drivers/emulator/emulator_harness.h"

namespace legbench::emulator {
namespace {

using canopen::NmtCommand;
using canopen::NmtState;
using cia402::State;
using test::SingleDrive;
namespace cw = cia402::controlword;
namespace od = canopen::od;
namespace object = cia402::object;
namespace epos4 = cia402::epos4;
namespace dp = cia402::default_pdos;
using namespace std::chrono_literals;
constexpr canopen::NodeId kNode = 5;

TEST(EmulatedDriveNmt, BootUpAndStatesAndResets) {
  SingleDrive d(kNode);
  ASSERT_EQ(d.wire.sent.size(), 1u);
  EXPECT_EQ(d.wire.sent[0], canopen::encode_boot_up(kNode));
  EXPECT_EQ(d.drive.nmt_state(), NmtState::pre_operational);
  EXPECT_EQ(d.drive.state(), State::switch_on_disabled);  // initialisation is instant (transition 1)
  d.wire.nmt(NmtCommand::start_remote_node, kNode);
  EXPECT_EQ(d.drive.nmt_state(), NmtState::operational);
  d.wire.nmt(NmtCommand::stop_remote_node, 6);  // another node: ignored
  EXPECT_EQ(d.drive.nmt_state(), NmtState::operational);
  d.wire.nmt_all(NmtCommand::stop_remote_node);
  EXPECT_EQ(d.drive.nmt_state(), NmtState::stopped);
  // Stopped: no SDO.
  EXPECT_EQ(d.wire.upload(kNode, {od::kDeviceType, 0}).abort, AbortCode::protocol_timed_out);
  d.wire.nmt(NmtCommand::enter_pre_operational, kNode);
  EXPECT_EQ(d.drive.nmt_state(), NmtState::pre_operational);
  // Reset communication restores the communication objects (1017h here), not the 402 ones (605Ah).
  ASSERT_TRUE(d.wire.write<std::uint16_t>(kNode, {od::kProducerHeartbeatTime, 0}, 50).ok);
  ASSERT_TRUE(d.wire.write<std::int16_t>(kNode, object::kQuickStopOptionCode.address, 6).ok);
  d.wire.take();
  d.wire.nmt(NmtCommand::reset_communication, kNode);
  ASSERT_EQ(d.wire.sent.size(), 1u);
  EXPECT_EQ(d.wire.sent[0], canopen::encode_boot_up(kNode));
  EXPECT_EQ(d.wire.read<std::uint16_t>(kNode, {od::kProducerHeartbeatTime, 0}), 0u);
  EXPECT_EQ(d.wire.read<std::int16_t>(kNode, object::kQuickStopOptionCode.address), 6);
  d.wire.take();
  d.wire.nmt(NmtCommand::reset_node, kNode);
  EXPECT_EQ(d.wire.sent.size(), 1u);
  EXPECT_EQ(d.wire.read<std::int16_t>(kNode, object::kQuickStopOptionCode.address), 2);  // the factory value
}

TEST(EmulatedDriveNmt, HeartbeatProducerPer1017) {
  SingleDrive d(kNode);
  d.wire.take();
  d.wire.advance(1s);
  EXPECT_TRUE(d.wire.sent.empty());  // 1017h = 0: no heartbeat
  ASSERT_TRUE(d.wire.write<std::uint16_t>(kNode, {od::kProducerHeartbeatTime, 0}, 100).ok);
  d.wire.take();
  for (int k = 0; k < 10; ++k) d.wire.advance(50ms);  // 500 ms
  const auto beats = d.wire.on_id(0x700 + kNode.value());
  EXPECT_GE(beats.size(), 5u);
  EXPECT_LE(beats.size(), 6u);
  EXPECT_EQ(beats.back(), canopen::encode_heartbeat(kNode, NmtState::pre_operational));
  d.wire.nmt(NmtCommand::start_remote_node, kNode);
  d.wire.take();
  d.wire.advance(100ms);
  EXPECT_EQ(d.wire.on_id(0x700 + kNode.value()).back(), canopen::encode_heartbeat(kNode, NmtState::operational));
}

TEST(EmulatedDriveNmt, LostMasterHeartbeatIsEmcy8130AndFault) {
  SingleDrive d(kNode);
  constexpr canopen::NodeId kMaster = 0x7F;
  ASSERT_TRUE(d.wire.write<std::uint32_t>(kNode, {od::kConsumerHeartbeatTime, 1}, od::consumer_heartbeat_entry(0x7F, 50)).ok);
  d.wire.take();
  for (int k = 0; k < 5; ++k) {
    d.wire.send(canopen::encode_heartbeat(kMaster, NmtState::operational));
    d.wire.advance(40ms);
  }
  EXPECT_TRUE(d.wire.emcys(kNode).empty());
  d.wire.advance(40ms);  // 80 ms since the last one
  const auto emcys = d.wire.emcys(kNode);
  ASSERT_EQ(emcys.size(), 1u);
  EXPECT_EQ(emcys[0].error_code, 0x8130);
  EXPECT_EQ(emcys[0].error_register, canopen::kErrorRegisterGeneric | canopen::kErrorRegisterCommunication);
  d.wire.advance(1ms);
  EXPECT_EQ(d.drive.state(), State::fault);
  EXPECT_EQ(d.drive.error_code(), 0x8130);
  // A reset while the heartbeat is still missing keeps the fault; once it is back, the reset clears it.
  ASSERT_TRUE(d.wire.write<std::uint16_t>(kNode, object::kControlword.address, cw::kFaultReset).ok);
  EXPECT_EQ(d.drive.state(), State::fault);
  ASSERT_TRUE(d.wire.write<std::uint16_t>(kNode, object::kControlword.address, 0).ok);
  d.wire.send(canopen::encode_heartbeat(kMaster, NmtState::operational));
  d.wire.take();
  ASSERT_TRUE(d.wire.write<std::uint16_t>(kNode, object::kControlword.address, cw::kFaultReset).ok);
  EXPECT_EQ(d.drive.state(), State::switch_on_disabled);
  ASSERT_EQ(d.wire.emcys(kNode).size(), 1u);
  EXPECT_EQ(d.wire.emcys(kNode)[0].error_code, 0x0000);
  EXPECT_EQ(d.drive.error_register(), 0u);
}

// Watched from the moment 1016h is written: a master heartbeat that never comes is a loss too (before
// this, monitoring started only with the first heartbeat heard, so a drive deaf from the start never
// faulted: `--fault knee:heartbeat-loss@0.012` ran to exit 0).
TEST(EmulatedDriveNmt, AMasterHeartbeatThatNeverComesIsEmcy8130Too) {
  SingleDrive d(kNode);
  ASSERT_TRUE(d.wire.write<std::uint32_t>(kNode, {od::kConsumerHeartbeatTime, 1}, od::consumer_heartbeat_entry(0x7F, 50)).ok);
  d.wire.take();
  d.wire.advance(40ms);
  EXPECT_TRUE(d.wire.emcys(kNode).empty()) << "within the consumer time";
  d.wire.advance(20ms);
  const auto emcys = d.wire.emcys(kNode);
  ASSERT_EQ(emcys.size(), 1u);
  EXPECT_EQ(emcys[0].error_code, 0x8130);
}

TEST(EmulatedDrivePdo, DefaultConfigurationByTheCia301Procedure) {
  SingleDrive d(kNode);
  d.wire.configure_default_pdos(kNode);
  EXPECT_EQ(d.wire.read<std::uint8_t>(kNode, {0x1A01, 0}), 2u);
  EXPECT_EQ(d.wire.read<std::uint32_t>(kNode, {0x1A01, 2}), 0x30D10220u);
  EXPECT_EQ(d.wire.read<std::uint8_t>(kNode, {0x1801, 2}), 5u);
  EXPECT_NE(d.wire.read<std::uint32_t>(kNode, {0x1402, 1}) & canopen::kPdoCobIdInvalidBit, 0u);

  // Operational: SYNC -> TPDO1 every SYNC, TPDO2 every 5th, with the OD's values.
  d.drive.objects().set(object::kPositionActualValue.address, -123456);
  d.drive.objects().set(object::kTorqueActualValue.address, -77);
  d.drive.objects().set(epos4::kCurrentActualValue.address, 1500);
  d.wire.nmt(NmtCommand::start_remote_node, kNode);
  d.wire.take();
  for (int k = 0; k < 10; ++k) d.wire.sync();
  const auto tpdo1 = d.wire.on_id(0x180 + kNode.value());
  const auto tpdo2 = d.wire.on_id(0x280 + kNode.value());
  ASSERT_EQ(tpdo1.size(), 10u);
  ASSERT_EQ(tpdo2.size(), 2u);
  const auto values = dp::kTpdo1Mapping.unpack(tpdo1.back());
  ASSERT_TRUE(values.has_value());
  // SingleDrive feeds zero actual values at each sync_end; the first TPDO still carries the set ones.
  const auto first = dp::kTpdo1Mapping.unpack(tpdo1.front());
  EXPECT_EQ((*first)[dp::tpdo1::kPositionActualValue], -123456);
  EXPECT_EQ((*first)[dp::tpdo1::kTorqueActualValue], -77);
  EXPECT_EQ((*values)[dp::tpdo1::kStatusword], d.drive.statusword());
  EXPECT_TRUE(d.wire.on_id(0x380 + kNode.value()).empty());  // TPDO3 switched off
}

TEST(EmulatedDrivePdo, MappingRules) {
  SingleDrive d(kNode);
  auto& w = d.wire;
  // Valid PDO: the mapping, the transmission type and the CAN-ID cannot change.
  EXPECT_EQ(w.write<std::uint8_t>(kNode, {0x1A00, 0}, 0).abort, AbortCode::data_not_stored_device_state);
  EXPECT_EQ(w.write<std::uint8_t>(kNode, {0x1800, 2}, 1).abort, AbortCode::data_not_stored_device_state);
  EXPECT_EQ(w.write<std::uint32_t>(kNode, {0x1800, 1}, 0x190).abort, AbortCode::value_range_exceeded);
  ASSERT_TRUE(w.write<std::uint32_t>(kNode, {0x1800, 1}, 0x80000185u).ok);  // bit 31: invalid
  EXPECT_EQ(w.write<std::uint8_t>(kNode, {0x1800, 2}, 245).abort, AbortCode::value_range_exceeded);  // reserved
  // Entries only with the count at 0.
  EXPECT_EQ(w.write<std::uint32_t>(kNode, {0x1A00, 1}, 0x60640020).abort, AbortCode::unsupported_access);
  ASSERT_TRUE(w.write<std::uint8_t>(kNode, {0x1A00, 0}, 0).ok);
  EXPECT_EQ(w.write<std::uint32_t>(kNode, {0x1A00, 1}, 0x60640010).abort, AbortCode::object_cannot_be_mapped);  // length
  EXPECT_EQ(w.write<std::uint32_t>(kNode, {0x1A00, 1}, 0x60400010).abort, AbortCode::object_cannot_be_mapped);  // rx only
  EXPECT_EQ(w.write<std::uint32_t>(kNode, {0x1A00, 1}, 0x10080008).abort, AbortCode::object_cannot_be_mapped);
  EXPECT_EQ(w.write<std::uint32_t>(kNode, {0x1A00, 1}, 0x2FFF0020).abort, AbortCode::object_cannot_be_mapped);
  for (std::uint8_t k = 1; k <= 3; ++k) ASSERT_TRUE(w.write<std::uint32_t>(kNode, {0x1A00, k}, 0x60640020).ok);
  EXPECT_EQ(w.write<std::uint8_t>(kNode, {0x1A00, 0}, 3).abort, AbortCode::mapping_exceeds_pdo_length);  // 96 bits
  EXPECT_EQ(w.write<std::uint8_t>(kNode, {0x1A00, 0}, 9).abort, AbortCode::mapping_exceeds_pdo_length);
  ASSERT_TRUE(w.write<std::uint8_t>(kNode, {0x1A00, 0}, 2).ok);
  ASSERT_TRUE(w.write<std::uint8_t>(kNode, {0x1800, 2}, 2).ok);
  ASSERT_TRUE(w.write<std::uint32_t>(kNode, {0x1800, 1}, 0x185).ok);
  // In use: every 2nd SYNC, two positions.
  d.drive.objects().set(object::kPositionActualValue.address, 42);
  w.nmt(NmtCommand::start_remote_node, kNode);
  w.take();
  w.sync();
  EXPECT_TRUE(w.on_id(0x185).empty());
  w.sync();
  ASSERT_EQ(w.on_id(0x185).size(), 1u);
  EXPECT_EQ(w.on_id(0x185)[0].length(), 8u);
  // RPDO: reserved types, and RTR types are refused for an RPDO.
  ASSERT_TRUE(w.write<std::uint32_t>(kNode, {0x1400, 1}, 0x80000205u).ok);
  EXPECT_EQ(w.write<std::uint8_t>(kNode, {0x1400, 2}, 252).abort, AbortCode::value_range_exceeded);
}

TEST(EmulatedDrivePdo, SynchronousRpdoTakesEffectAtTheNextSync) {
  SingleDrive d(kNode);
  d.wire.configure_default_pdos(kNode);
  d.wire.nmt(NmtCommand::start_remote_node, kNode);
  d.wire.rpdo1(kNode, 1000, 0, cw::kShutdown);
  EXPECT_EQ(d.drive.state(), State::switch_on_disabled);  // latched, not yet applied
  d.wire.rpdo1(kNode, 2000, 5, cw::kShutdown);            // the latest one counts
  d.wire.sync();
  EXPECT_EQ(d.drive.state(), State::ready_to_switch_on);
  EXPECT_EQ(d.drive.objects().get(object::kTargetPosition.address), 2000);
  EXPECT_EQ(d.drive.objects().get(object::kTorqueOffset.address), 5);
  // Too short an RPDO: EMCY 8210h, not processed.
  d.wire.take();
  d.wire.send(canopen::CanFrame::data(0x205, can::IdFormat::standard, {1, 2, 3}));
  ASSERT_EQ(d.wire.emcys(kNode).size(), 1u);
  EXPECT_EQ(d.wire.emcys(kNode)[0].error_code, 0x8210);
}

// Limits written by SDO reach the axis with the next SYNC's command: 6065h/6066h the following-error
// window and time-out, 6072h the max. torque (no limit until written), 3001h:02 the current limit.
TEST(EmulatedDriveLimits, WrittenLimitsReachTheAxisWithTheNextSync) {
  SingleDrive d(kNode);
  FrameList out;
  const AxisCommand before = d.drive.sync_begin(d.wire.now, out);
  ASSERT_TRUE(before.following_error.has_value());
  EXPECT_EQ(before.following_error->window_increments, FollowingErrorLimits{}.window_increments);
  EXPECT_EQ(before.max_torque_permille, kMaxTorqueUnlimited);
  ASSERT_TRUE(d.wire.write(kNode, object::kFollowingErrorWindow.address, std::uint32_t{500}).ok);
  ASSERT_TRUE(d.wire.write(kNode, object::kFollowingErrorTimeOut.address, std::uint16_t{4}).ok);
  ASSERT_TRUE(d.wire.write(kNode, object::kMaxTorque.address, std::uint16_t{800}).ok);
  ASSERT_TRUE(d.wire.write(kNode, epos4::kMotorOutputCurrentLimit.address, std::uint32_t{12000}).ok);
  const AxisCommand after = d.drive.sync_begin(d.wire.now, out);
  ASSERT_TRUE(after.following_error.has_value());
  EXPECT_EQ(after.following_error->window_increments, 500u);
  EXPECT_EQ(after.following_error->timeout_ms, 4u);
  EXPECT_EQ(after.max_torque_permille, 800);
  EXPECT_DOUBLE_EQ(after.output_current_limit_A, 12.0);
}

// Every CiA 402 transition, from the drive's side, by controlwords over SDO.
TEST(EmulatedDriveCia402, EveryTransition) {
  SingleDrive d(kNode);
  auto& w = d.wire;
  const auto command = [&](std::uint16_t controlword) {
    ASSERT_TRUE(w.write<std::uint16_t>(kNode, object::kControlword.address, controlword).ok);
  };
  const auto expect = [&](State state, std::uint16_t sw_pattern_mask, std::uint16_t sw_value) {
    EXPECT_EQ(d.drive.state(), state);
    const std::uint16_t sw = w.read<std::uint16_t>(kNode, object::kStatusword.address);
    EXPECT_EQ(sw & sw_pattern_mask, sw_value) << std::hex << sw;
    EXPECT_EQ(cia402::decode_state(sw), state);
  };
  namespace sw = cia402::statusword;
  const std::uint16_t m = sw::kStateMaskWithQuickStop;
  expect(State::switch_on_disabled, sw::kStateMask, 0x0040);                        // 0, 1
  command(cw::kShutdown);     expect(State::ready_to_switch_on, m, 0x0021);          // 2
  command(cw::kSwitchOn);     expect(State::switched_on, m, 0x0023);                 // 3
  command(cw::kEnableOperation); expect(State::operation_enabled, m, 0x0027);        // 4
  command(cw::kDisableOperation); expect(State::switched_on, m, 0x0023);             // 5
  command(cw::kShutdown);     expect(State::ready_to_switch_on, m, 0x0021);          // 6
  command(cw::kDisableVoltage); expect(State::switch_on_disabled, sw::kStateMask, 0x0040);  // 7
  command(cw::kShutdown);
  command(cw::kEnableOperation);  // 3 now, 4 at the next evaluation
  EXPECT_EQ(d.drive.state(), State::switched_on);
  w.advance(1ms);
  expect(State::operation_enabled, m, 0x0027);
  command(cw::kShutdown);     expect(State::ready_to_switch_on, m, 0x0021);          // 8
  command(cw::kSwitchOn); command(cw::kEnableOperation);
  command(cw::kDisableVoltage); expect(State::switch_on_disabled, sw::kStateMask, 0x0040);  // 9
  command(cw::kShutdown); command(cw::kSwitchOn);
  command(cw::kQuickStop);    expect(State::switch_on_disabled, sw::kStateMask, 0x0040);  // 10
  // 11, 12: quick stop with 605Ah = 2 (no motion here): standstill at once, then Switch on disabled.
  command(cw::kShutdown); command(cw::kSwitchOn); command(cw::kEnableOperation);
  command(cw::kQuickStop);
  EXPECT_TRUE(d.drive.state() == State::quick_stop_active || d.drive.state() == State::switch_on_disabled);
  w.advance(1ms);
  expect(State::switch_on_disabled, sw::kStateMask, 0x0040);
  // 16: with 605Ah = 6 it stays in Quick stop active, and enable operation returns.
  ASSERT_TRUE(w.write<std::int16_t>(kNode, object::kQuickStopOptionCode.address, 6).ok);
  command(cw::kShutdown); command(cw::kSwitchOn); command(cw::kEnableOperation);
  command(cw::kQuickStop);
  w.advance(1ms);
  expect(State::quick_stop_active, m, 0x0007);
  command(cw::kEnableOperation); expect(State::operation_enabled, m, 0x0027);        // 16
  command(cw::kQuickStop); w.advance(1ms);
  command(cw::kDisableVoltage); expect(State::switch_on_disabled, sw::kStateMask, 0x0040);  // 12 by command
  // 13, 14, 15: a fault (the master's heartbeat lost), reset.
  ASSERT_TRUE(w.write<std::uint32_t>(kNode, {od::kConsumerHeartbeatTime, 1}, od::consumer_heartbeat_entry(0x7F, 10)).ok);
  w.send(canopen::encode_heartbeat(0x7F, NmtState::operational));
  command(cw::kShutdown);
  d.drive.clear_events();
  w.advance(20ms);
  std::vector<State> states;
  for (const DriveEvent& e : d.drive.events()) {
    if (e.kind == DriveEvent::Kind::cia402_state) states.push_back(e.state);
  }
  EXPECT_EQ(states, (std::vector<State>{State::fault_reaction_active, State::fault}));  // 13, 14
  expect(State::fault, sw::kStateMask, 0x0008);
  ASSERT_TRUE(w.write<std::uint32_t>(kNode, {od::kConsumerHeartbeatTime, 1}, 0).ok);  // monitoring off: cause gone
  command(0);
  command(cw::kFaultReset);
  expect(State::switch_on_disabled, sw::kStateMask, 0x0040);  // 15
  const std::uint16_t status = w.read<std::uint16_t>(kNode, object::kStatusword.address);
  EXPECT_NE(status & sw::kVoltageEnabledBit, 0);
  EXPECT_NE(status & sw::kRemoteBit, 0);
}

TEST(EmulatedDriveCia402, HomingMethod37SetsThePosition) {
  SingleDrive d(kNode);
  auto& w = d.wire;
  ASSERT_TRUE(w.write<std::int8_t>(kNode, object::kModesOfOperation.address, 6).ok);
  ASSERT_TRUE(w.write<std::int32_t>(kNode, epos4::kHomePosition.address, 5000).ok);
  for (std::uint16_t c : {cw::kShutdown, cw::kSwitchOn, cw::kEnableOperation, cia402::kStartHoming}) {
    ASSERT_TRUE(w.write<std::uint16_t>(kNode, object::kControlword.address, c).ok);
  }
  EXPECT_EQ(w.read<std::int32_t>(kNode, object::kPositionActualValue.address), 5000);
  const std::uint16_t status = w.read<std::uint16_t>(kNode, object::kStatusword.address);
  EXPECT_EQ(cia402::decode_homing_status(status), cia402::HomingStatus::completed);
  EXPECT_EQ(d.drive.home_shift(), 5000);  // the encoder read 0
}

}  // namespace
}  // namespace legbench::emulator
