// Cia402Drive over the master and test slaves: the enabling walk (target = actual first), CSP
// tracking, disabling, quick stop, faults and their reset, configuration writes and the mode check,
// CSV and CST set-points, both homing methods, determinism of lockstep runs.

#include <gtest/gtest.h>

#include <cmath>

#include <legbench/drivers/cia402/objects.h>
#include "master_test_support.h"

namespace legbench::master {
namespace {

using namespace std::chrono_literals;
using cia402::State;
using test::MasterBench;
using test::test_config;
namespace cw = cia402::controlword;

constexpr canopen::NodeId kNode1{1};

DriveConfig drive_config(cia402::Mode mode = cia402::Mode::cyclic_sync_position) {
  return {.units = test::test_units(), .mode = mode, .following_error_window_rad = 0.02, .max_torque_Nm = 30.0,
          .max_speed_radps = 6.0, .output_current_limit_A = 19.0};
}

MasterConfig config_for(cia402::Mode mode) {
  MasterConfig config = test_config({1});
  config.nodes[0].pdos = cyclic_pdos_for(mode);
  return config;
}

class DriveFixture {
 public:
  explicit DriveFixture(cia402::Mode mode = cia402::Mode::cyclic_sync_position)
      : bench(config_for(mode), {.nodes = {1}}) {
    bench.bring_up();
    drive = std::make_unique<Cia402Drive>(bench.master(), kNode1, drive_config(mode));
    drive->configure();
    EXPECT_TRUE(until([&] { return drive->configured(); }, 20)) << bench.log().dump();
  }
  bool until(const std::function<bool()>& condition, int cycles, const std::function<void()>& each = {}) {
    return bench.cycle_until(condition, cycles, [&] {
      drive->update();
      if (each) each();
    });
  }
  // One cycle: update, set-points, SYNC; returns the controlword sent.
  std::uint16_t step(const std::function<void()>& set_points = {}) {
    drive->update();
    if (set_points) set_points();
    bench.master().lockstep_cycle();
    bench.log();
    return drive->controlword();
  }
  test::TestSlaves::Node& slave() { return bench.slaves().node(1); }

  MasterBench bench;
  std::unique_ptr<Cia402Drive> drive;
};

TEST(Cia402Drive, ConfigurationWritesReachTheDrive) {
  DriveFixture f;
  auto& od = f.slave().dictionary;
  namespace o = cia402::object;
  EXPECT_EQ(od.value<std::int8_t>(o::kModesOfOperation.address), 8);
  EXPECT_EQ(od.value<std::uint8_t>(o::kInterpolationTimePeriodValue.address), 2u);
  EXPECT_EQ(od.value<std::int8_t>(o::kInterpolationTimeIndex.address), -3);
  const auto units = test::test_units();
  EXPECT_EQ(od.value<std::uint32_t>(o::kFollowingErrorWindow.address), cia402::position_span_to_drive(units, 0.02).value);
  EXPECT_EQ(od.value<std::uint16_t>(o::kMaxTorque.address), cia402::torque_limit_to_drive(units, 30.0).value);
  EXPECT_EQ(od.value<std::uint32_t>(o::kMaxMotorSpeed.address), cia402::velocity_limit_to_drive(units, 6.0).value);
  EXPECT_EQ(od.value<std::int16_t>(o::kQuickStopOptionCode.address), 2);
  EXPECT_EQ(od.value<std::uint32_t>(cia402::epos4::kMotorOutputCurrentLimit.address), 19000u);  // mA
  EXPECT_TRUE(f.bench.log().has(EventKind::drive_configured, 1));
}

TEST(Cia402Drive, ModeThatTheDriveDoesNotTakeIsReported) {
  MasterBench bench(config_for(cia402::Mode::cyclic_sync_velocity), {.nodes = {1}});
  bench.bring_up();
  bench.slaves().node(1).refuse_mode = true;
  Cia402Drive drive(bench.master(), kNode1, drive_config(cia402::Mode::cyclic_sync_velocity));
  drive.configure();
  ASSERT_TRUE(bench.cycle_until([&] { return drive.configuration_failed(); }, 20)) << bench.log().dump();
  const auto mismatch = bench.log().of(EventKind::mode_mismatch, 1);
  ASSERT_EQ(mismatch.size(), 1u);
  EXPECT_EQ(mismatch[0].code, 0u);
  EXPECT_NE(mismatch[0].text().find("not cyclic synchronous velocity (csv) (9)"), std::string::npos) << mismatch[0].text();
  EXPECT_FALSE(drive.configured());
}

TEST(Cia402Drive, RejectsAModeWhoseTargetIsNotMapped) {
  MasterBench bench(test_config({1}), {}, false);
  EXPECT_THROW(Cia402Drive(bench.master(), kNode1, drive_config(cia402::Mode::cyclic_sync_torque)),
               std::invalid_argument);
  EXPECT_THROW(Cia402Drive(bench.master(), canopen::NodeId{9}, drive_config()), std::invalid_argument);
}

TEST(Cia402Drive, EnablesOneStateperCycleWithTheTargetAtTheActualPosition) {
  DriveFixture f;
  ASSERT_TRUE(f.until([&] { return f.drive->state() == State::switch_on_disabled; }, 5));
  f.drive->enable();
  std::vector<std::uint16_t> sent;
  for (int i = 0; i < 6 && !f.drive->enabled(); ++i) {
    sent.push_back(f.step());
    f.drive->update();  // again before the next SYNC: update() may run more than once per cycle
  }
  ASSERT_TRUE(f.drive->enabled()) << f.bench.log().dump();
  EXPECT_EQ(sent, (std::vector<std::uint16_t>{cw::kShutdown, cw::kSwitchOn, cw::kEnableOperation}));
  EXPECT_FALSE(f.slave().target_ever_differed) << "the set-point was the actual position until enabled";
  EXPECT_EQ(f.drive->target_position_raw(), 12345);
  EXPECT_EQ(f.slave().position_seen, 12345) << "nothing moved";
  const auto states = f.bench.log().of(EventKind::drive_state, 1);
  ASSERT_GE(states.size(), 3u);
  EXPECT_NE(states.back().text().find("Operation enabled"), std::string::npos) << states.back().text();
}

TEST(Cia402Drive, TracksACspSineWithTorqueFeedForwardAndDisablesCleanly) {
  DriveFixture f;
  f.drive->enable();
  ASSERT_TRUE(f.until([&] { return f.drive->enabled(); }, 10));
  const double start = f.drive->position_rad();
  double worst = 0.0;
  for (int k = 0; k < 500; ++k) {  // one second at 2 ms
    const double t = k * 0.002;
    const double q = start + 0.3 * std::sin(2.0 * std::numbers::pi * t);
    const double tau = 5.0 * std::cos(2.0 * std::numbers::pi * t);
    f.step([&] { EXPECT_TRUE(f.drive->set_position(q, tau)); });
    f.drive->update();
    worst = std::max(worst, std::abs(f.drive->position_rad() - q));
    EXPECT_EQ(f.slave().last_torque_offset, cia402::torque_to_drive(test::test_units(), tau).value);
  }
  // The ideal slave follows exactly: the error is the rounding to one increment.
  EXPECT_LE(worst, 0.5 / test::test_units().increments_per_joint_rad() + 1e-12);
  EXPECT_NEAR(f.drive->torque_Nm(), 5.0, 1.0 / test::test_units().permille_per_joint_Nm());
  f.drive->disable();
  std::vector<std::uint16_t> sent;
  for (int i = 0; i < 6 && f.drive->state() != State::switch_on_disabled; ++i) {
    sent.push_back(f.step());
    f.drive->update();
  }
  EXPECT_EQ(sent, (std::vector<std::uint16_t>{cw::kDisableOperation, cw::kShutdown, cw::kDisableVoltage}));
  EXPECT_EQ(f.drive->state(), State::switch_on_disabled);
}

TEST(Cia402Drive, QuickStopFromOperationEnabled) {
  DriveFixture f;
  f.drive->enable();
  ASSERT_TRUE(f.until([&] { return f.drive->enabled(); }, 10));
  f.drive->quick_stop();
  ASSERT_TRUE(f.until([&] {
    return f.drive->state() == State::quick_stop_active || f.drive->state() == State::switch_on_disabled;
  }, 5));
  EXPECT_EQ(f.slave().last_controlword, cw::kQuickStop);
}

TEST(Cia402Drive, FaultIsReportedWithTheEmcyCodeAndResetOnlyWhenAsked) {
  DriveFixture f;
  f.drive->enable();
  ASSERT_TRUE(f.until([&] { return f.drive->enabled(); }, 10));
  f.slave().inject_emcy = canopen::emcy_code::kFollowingError;
  ASSERT_TRUE(f.until([&] { return f.drive->state() == State::fault; }, 10)) << f.bench.log().dump();
  const auto faults = f.bench.log().of(EventKind::drive_fault, 1);
  ASSERT_EQ(faults.size(), 1u) << f.bench.log().dump();
  EXPECT_EQ(faults[0].code, 0x8611u);
  EXPECT_NE(faults[0].text().find("following error"), std::string::npos) << faults[0].text();
  // Stays in Fault: no reset edge is sent on its own.
  for (int i = 0; i < 10; ++i) EXPECT_EQ(f.step() & cw::kFaultResetBit, 0);
  EXPECT_EQ(f.drive->state(), State::fault);
  f.drive->reset_fault();
  ASSERT_TRUE(f.until([&] { return f.drive->enabled(); }, 20)) << "reset, then the walk to the target";
}

TEST(Cia402Drive, PersistentFaultKeepsTheDriveInFaultDespiteResets) {
  DriveFixture f;
  f.drive->enable();
  ASSERT_TRUE(f.until([&] { return f.drive->enabled(); }, 10));
  f.slave().inject_persistent = true;
  f.slave().inject_emcy = canopen::emcy_code::kContinuousOverCurrent;
  ASSERT_TRUE(f.until([&] { return f.drive->state() == State::fault; }, 10));
  f.drive->reset_fault();
  std::vector<std::uint16_t> sent;
  for (int i = 0; i < 6; ++i) sent.push_back(f.step() & cw::kFaultResetBit);
  EXPECT_EQ(sent, (std::vector<std::uint16_t>{cw::kFaultResetBit, 0, cw::kFaultResetBit, 0, cw::kFaultResetBit, 0}))
      << "rising edges";
  EXPECT_EQ(f.drive->state(), State::fault);
  EXPECT_EQ(f.bench.log().of(EventKind::drive_fault, 1)[0].code, 0x2310u);
}

TEST(Cia402Drive, CsvSendsTheTargetVelocityAndCstTheTargetTorque) {
  {
    DriveFixture f(cia402::Mode::cyclic_sync_velocity);
    f.drive->enable();
    ASSERT_TRUE(f.until([&] { return f.drive->enabled(); }, 10));
    EXPECT_EQ(f.slave().last_target_velocity, 0) << "zero until enabled";
    f.step([&] { f.drive->set_velocity(1.0, 2.0); });
    EXPECT_EQ(f.slave().last_target_velocity, cia402::velocity_to_drive(test::test_units(), 1.0).value);
    EXPECT_EQ(f.slave().last_torque_offset, cia402::torque_to_drive(test::test_units(), 2.0).value);
  }
  {
    DriveFixture f(cia402::Mode::cyclic_sync_torque);
    f.drive->enable();
    ASSERT_TRUE(f.until([&] { return f.drive->enabled(); }, 10));
    f.step([&] { f.drive->set_torque(-4.0); });
    EXPECT_EQ(f.slave().last_target_torque, cia402::torque_to_drive(test::test_units(), -4.0).value);
    f.drive->update();
    EXPECT_NEAR(f.drive->torque_Nm(), -4.0, 1.0 / test::test_units().permille_per_joint_Nm());
    EXPECT_FALSE(f.drive->set_torque(1e6)) << "saturated";
    EXPECT_EQ(f.drive->saturated_set_points(), 1u);
  }
}

TEST(Cia402Drive, HomingByOffsetInTheMaster) {
  DriveFixture f;
  ASSERT_TRUE(f.until([&] { return f.drive->has_actual_values(); }, 5));
  f.drive->update();
  ASSERT_TRUE(f.drive->home_here(0.25));
  EXPECT_NEAR(f.drive->position_rad(), 0.25, 1.0 / test::test_units().increments_per_joint_rad());
  EXPECT_EQ(f.drive->position_raw(), 12345) << "the drive's count is untouched";
}

TEST(Cia402Drive, HomingByMethod37InTheDrive) {
  DriveFixture f;
  f.drive->home_by_method_37(-0.1);
  ASSERT_TRUE(f.until([&] { return f.drive->homing_phase() == HomingPhase::done; }, 40)) << f.bench.log().dump();
  EXPECT_TRUE(f.bench.log().has(EventKind::homing_done, 1));
  EXPECT_NEAR(f.drive->position_rad(), -0.1, 1.0 / test::test_units().increments_per_joint_rad());
  auto& od = f.slave().dictionary;
  EXPECT_EQ(od.value<std::int8_t>(cia402::object::kHomingMethod.address), 37);
  EXPECT_EQ(od.value<std::int8_t>(cia402::object::kModesOfOperation.address), 8) << "back to csp";
  EXPECT_TRUE(f.drive->enabled());
}

// Actual values per cycle: TPDO1 (position, torque, statusword) from the first cycle on; TPDO2
// (velocity) once its phase is known (canopen_master.h: the first TPDO2 may show a cycle late).
std::vector<std::int32_t> lockstep_run() {
  DriveFixture f;
  f.drive->enable();
  std::vector<std::int32_t> values;
  for (int k = 0; k < 200; ++k) {
    f.step([&] { f.drive->set_position(0.2 * std::sin(k * 0.05), 1.0); });
    f.drive->update();
    values.push_back(f.drive->position_raw());
    values.push_back(f.drive->torque_raw());
    values.push_back(f.drive->statusword());
    if (k >= 10) values.push_back(f.drive->velocity_raw());
  }
  EXPECT_EQ(f.bench.master().stats().lockstep_waits_timed_out, 0u);
  return values;
}

TEST(Cia402Drive, TwoLockstepRunsGiveIdenticalActualValues) {
  const auto a = lockstep_run();
  const auto b = lockstep_run();
  EXPECT_EQ(a, b);
  EXPECT_NE(a.front(), a[a.size() - 4]) << "it moved";
}

}  // namespace
}  // namespace legbench::master
