// The three drives on the leg, from the bus side, in lockstep: a csp move moves the leg and the encoder
// follows; every fault kind gives its EMCY, Fault, 603Fh and 1001h through its real path; fault reset;
// faults at a time; a lockstep run is deterministic; the SYNC period follows 60C2h.

#include <legbench/drivers/emulator/drive_emulator.h>

#include <gtest/gtest.h>

#include <cmath>

#include <legbench/drivers/canopen/emcy.h>
#include <legbench/drivers/cia402/default_pdos.h>
#include <legbench/drivers/cia402/drive_units.h>
#include "tests/drivers/emulator/emulator_harness.h"

namespace legbench::emulator {
namespace {

using cia402::State;
using test::ThreeDrives;
namespace cw = cia402::controlword;
namespace dp = cia402::default_pdos;
namespace object = cia402::object;
namespace od = canopen::od;
using namespace std::chrono_literals;

std::array<std::int32_t, kAxisCount> actual_positions(const DriveEmulator& e) {
  std::array<std::int32_t, kAxisCount> p{};
  for (int i = 0; i < kAxisCount; ++i) {
    p[static_cast<std::size_t>(i)] =
        static_cast<std::int32_t>(e.drive(i).objects().get(object::kPositionActualValue.address));
  }
  return p;
}

TEST(DriveEmulator, BootsThreeNodes) {
  ThreeDrives t;
  ASSERT_EQ(t.wire.sent.size(), 3u);
  EXPECT_EQ(t.wire.sent[0], canopen::encode_boot_up(1));
  EXPECT_EQ(t.wire.sent[2], canopen::encode_boot_up(3));
  EXPECT_EQ(t.emulator.virtual_time(), 0ns);
}

TEST(DriveEmulator, CspMoveMovesTheLegAndTheEncoderFollows) {
  ThreeDrives t;
  t.bring_up();
  const cia402::DriveUnits units = t.emulator.physics().axis(0).config().units;
  const double q0 = t.emulator.physics().plant_state().q[0];
  auto targets = actual_positions(t.emulator);
  const std::int32_t start = targets[0];
  constexpr int kCycles = 500;  // 1 s at 2 ms: +0.2 rad on the knee, cosine ramp
  for (int k = 1; k <= kCycles; ++k) {
    const double s = 0.5 - 0.5 * std::cos(std::numbers::pi * k / kCycles);
    targets[0] = start + static_cast<std::int32_t>(std::lround(0.2 * s * units.increments_per_joint_rad()));
    t.cycle(cw::kEnableOperation, targets);
  }
  for (int k = 0; k < 50; ++k) t.cycle(cw::kEnableOperation, targets);
  const double q1 = t.emulator.physics().plant_state().q[0];
  EXPECT_NEAR(q1 - q0, 0.2, 0.002);
  // The TPDO1 of the knee reports the encoder, which is where the leg is.
  const auto tpdo1 = t.wire.on_id(0x181);
  ASSERT_FALSE(tpdo1.empty());
  const auto values = dp::kTpdo1Mapping.unpack(tpdo1.back());
  ASSERT_TRUE(values.has_value());
  EXPECT_NEAR(cia402::position_from_drive(units, static_cast<std::int32_t>((*values)[dp::tpdo1::kPositionActualValue])),
              q1, 1e-3);
  EXPECT_NEAR((*values)[dp::tpdo1::kPositionActualValue], targets[0], 50);
  EXPECT_EQ(t.emulator.drive(0).state(), State::operation_enabled);
  EXPECT_EQ(t.emulator.virtual_time(), 2ms * static_cast<std::int64_t>(t.emulator.sync_count()));
  // TPDO2 every 5th SYNC.
  EXPECT_NEAR(static_cast<double>(t.wire.on_id(0x281).size()), t.wire.on_id(0x181).size() / 5.0, 1.0);
}

struct FaultCase {
  const char* spec;
  int axis;
  std::uint16_t code;
  std::uint8_t error_register;
};

class EmulatorFault : public ::testing::TestWithParam<FaultCase> {};

TEST_P(EmulatorFault, GivesItsEmcyFaultStateErrorCodeAndRegister) {
  const FaultCase& c = GetParam();
  ThreeDrives t;
  const canopen::NodeId node = t.emulator.options().nodes[static_cast<std::size_t>(c.axis)];
  // What the heartbeat and RPDO paths need: the master's heartbeat consumed, RPDO1's deadline on.
  for (int i = 0; i < kAxisCount; ++i) {
    const canopen::NodeId n = t.emulator.options().nodes[static_cast<std::size_t>(i)];
    ASSERT_TRUE(t.wire.write<std::uint32_t>(n, {od::kConsumerHeartbeatTime, 1}, od::consumer_heartbeat_entry(0x7F, 20)).ok);
    ASSERT_TRUE(t.wire.write<std::uint16_t>(n, {od::kRpdoCommunicationBase, canopen::kPdoEventTimerSub}, 10).ok);
  }
  t.bring_up();
  t.wire.send(canopen::encode_heartbeat(0x7F, canopen::NmtState::operational));
  t.wire.take();
  t.emulator.inject(parse_fault_spec(c.spec));
  auto targets = actual_positions(t.emulator);
  for (int k = 0; k < 200; ++k) {
    // Every joint moving (the following error needs a move against the brake), the master's heartbeat.
    for (std::size_t i = 0; i < kAxisCount; ++i) targets[i] += 40;
    t.cycle(cw::kEnableOperation, targets);
    t.wire.send(canopen::encode_heartbeat(0x7F, canopen::NmtState::operational));
  }
  const auto emcys = t.wire.emcys(node);
  ASSERT_FALSE(emcys.empty()) << c.spec;
  EXPECT_EQ(emcys.front().error_code, c.code) << c.spec;
  EXPECT_EQ(emcys.front().error_register, c.error_register) << c.spec;
  EXPECT_EQ(t.emulator.drive(c.axis).state(), State::fault);
  EXPECT_EQ(t.wire.read<std::uint16_t>(node, object::kErrorCode.address), c.code);
  EXPECT_EQ(t.wire.read<std::uint8_t>(node, {od::kErrorRegister, 0}), c.error_register);
  const auto status = t.wire.read<std::uint16_t>(node, object::kStatusword.address);
  EXPECT_NE(status & cia402::statusword::kFaultBit, 0);
  // The other drives go on.
  for (int i = 0; i < kAxisCount; ++i) {
    if (i != c.axis) {
      EXPECT_EQ(t.emulator.drive(i).state(), State::operation_enabled) << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    EveryKind, EmulatorFault,
    ::testing::Values(FaultCase{"knee:following-error", 0, 0x8611, 0x21}, FaultCase{"2:over-current", 1, 0x2310, 0x03},
                      FaultCase{"ankle_ie:over-temperature", 2, 0x4210, 0x09},
                      FaultCase{"knee:heartbeat-loss", 0, 0x8130, 0x11}, FaultCase{"3:rpdo-timeout", 2, 0x8250, 0x11},
                      FaultCase{"ankle_pf:bus-off=20", 1, 0x81FD, 0x11}));

TEST(DriveEmulatorFaults, SilentNodeSendsNothing) {
  ThreeDrives t;
  t.bring_up();
  t.emulator.inject(parse_fault_spec("2:silent"));
  t.wire.take();
  for (int k = 0; k < 20; ++k) t.cycle(cw::kEnableOperation);
  for (const canopen::CanFrame& f : t.wire.sent) EXPECT_NE(f.id() & canopen::kNodeIdMask, 2u) << f.id();
  EXPECT_FALSE(t.wire.on_id(0x181).empty());
  EXPECT_EQ(t.wire.upload(2, {od::kDeviceType, 0}).abort, AbortCode::protocol_timed_out);
}

TEST(DriveEmulatorFaults, OverTemperatureResetsOnceTheWindingHasCooled) {
  ThreeDrives t;
  t.bring_up();
  t.emulator.inject(parse_fault_spec("knee:over-temperature"));
  t.cycle(cw::kEnableOperation);
  t.cycle(0);
  ASSERT_EQ(t.emulator.drive(0).state(), State::fault);
  t.wire.take();
  t.cycle(cw::kFaultReset);  // still hot
  EXPECT_EQ(t.emulator.drive(0).state(), State::fault);
  int cycles = 0;
  while (t.emulator.physics().axis(0).motor().winding_C() >= t.emulator.physics().axis(0).motor().config().thermal.max_winding_C &&
         cycles < 5000) {
    t.cycle(0);
    ++cycles;
  }
  EXPECT_GT(cycles, 10);
  EXPECT_LT(cycles, 5000);
  t.cycle(cw::kFaultReset);
  EXPECT_EQ(t.emulator.drive(0).state(), State::switch_on_disabled);
  const auto emcys = t.wire.emcys(1);
  ASSERT_FALSE(emcys.empty());
  EXPECT_EQ(emcys.back().error_code, 0x0000);
  EXPECT_EQ(t.emulator.drive(0).error_register(), 0u);
  EXPECT_EQ(t.emulator.drive(0).error_code(), 0u);
}

// 3201h by SDO, as the daemon reads it: the winding of the axis' thermal model in 0.1 degC, taken at
// every SYNC; the power stage (not modelled) at the ambient.
TEST(DriveEmulator, TemperatureObjectFollowsTheThermalModel) {
  namespace epos4 = cia402::epos4;
  ThreeDrives t;
  t.bring_up();
  const auto winding_C = [&t] { return t.emulator.physics().axis(0).motor().winding_C(); };
  const auto read_tenths = [&t] { return t.wire.read<std::int16_t>(1, epos4::kMotorTemperature.address); };
  EXPECT_EQ(t.wire.read<std::uint8_t>(1, {epos4::kTemperatureIndex, od::kHighestSubIndex}), 2u);
  EXPECT_EQ(t.wire.upload(1, epos4::kMotorTemperature.address).data.size(), 2u) << "INTEGER16";
  EXPECT_EQ(t.wire.read<std::int16_t>(1, epos4::kPowerStageTemperature.address), 250);
  EXPECT_NEAR(winding_C(), 25.0, 0.5);
  EXPECT_EQ(read_tenths(), std::lround(winding_C() * 10.0));

  // 40 K of heat into the knee's winding: the object has it after the next SYNC, and follows it down.
  const auto& motor = t.emulator.physics().axis(0).motor();
  t.emulator.physics().axis(0).inject_winding_heat(40.0 * motor.thermal().winding_heat_capacity_J_per_K());
  EXPECT_NEAR(read_tenths(), std::lround(winding_C() * 10.0) - 400, 1) << "not before the drive's next period";
  t.cycle(cw::kEnableOperation);
  const double hot_C = winding_C();
  EXPECT_GT(hot_C, 64.0);
  EXPECT_EQ(read_tenths(), std::lround(hot_C * 10.0));
  for (int k = 0; k < 2500; ++k) t.cycle(cw::kEnableOperation);  // 5 s: the winding cools (tau_w 45 s)
  EXPECT_LT(winding_C(), hot_C - 2.0);
  EXPECT_EQ(read_tenths(), std::lround(winding_C() * 10.0));
  EXPECT_EQ(t.wire.read<std::int16_t>(2, epos4::kMotorTemperature.address),
            std::lround(t.emulator.physics().axis(1).motor().winding_C() * 10.0))
      << "the other drives keep their own";
  EXPECT_LT(t.wire.read<std::int16_t>(2, epos4::kMotorTemperature.address), 260);
}

TEST(DriveEmulatorFaults, FaultAtATimeSinceTheFirstSync) {
  EmulatorOptions options = test::lockstep_options();
  options.faults.push_back(parse_fault_spec("ankle_pf:over-temperature@0.1"));
  ThreeDrives t(options);
  for (int k = 0; k < 50; ++k) t.cycle(0);  // SYNC 1 at 2 ms: emulator time 0; SYNC 50 at 98 ms
  EXPECT_TRUE(t.wire.emcys(2).empty());
  t.cycle(0);  // 100 ms
  t.cycle(0);
  ASSERT_EQ(t.wire.emcys(2).size(), 1u);
  EXPECT_EQ(t.wire.emcys(2)[0].error_code, 0x4210);
}

TEST(DriveEmulator, FaultNamingAnUnknownNodeIsRefused) {
  EmulatorOptions options = test::lockstep_options();
  options.faults.push_back(parse_fault_spec("9:silent"));
  const plant::FixedHip hip;
  try {
    DriveEmulator e(plant::LegParameters{}, config::default_drive_data(), hip, options);
    FAIL() << "no error";
  } catch (const FaultSpecError& error) {
    EXPECT_STREQ(error.what(), "fault spec '9:silent': node 9 is not emulated (nodes 1, 2, 3)");
  }
}

TEST(DriveEmulator, LockstepIsDeterministic) {
  const auto run = [] {
    ThreeDrives t;
    t.bring_up();
    auto targets = actual_positions(t.emulator);
    for (int k = 0; k < 100; ++k) {
      targets[0] += 30;
      targets[2] -= 10;
      t.cycle(cw::kEnableOperation, targets);
    }
    return t.wire.sent;
  };
  const auto a = run();
  const auto b = run();
  ASSERT_GT(a.size(), 300u);
  EXPECT_EQ(a, b);
}

TEST(DriveEmulator, SyncPeriodFollows60C2) {
  ThreeDrives t;
  ASSERT_TRUE(t.wire.write<std::uint8_t>(1, object::kInterpolationTimePeriodValue.address, 1).ok);
  for (int k = 0; k < 10; ++k) t.cycle(0);
  EXPECT_EQ(t.emulator.sync_period(), 1ms);
  EXPECT_EQ(t.emulator.virtual_time(), 10ms);
  EXPECT_NEAR(t.emulator.physics().plant_state().t_s, 0.010, 1e-9);
}

}  // namespace
}  // namespace legbench::emulator
