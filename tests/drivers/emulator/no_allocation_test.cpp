// The emulator's cyclic path allocates nothing: DriveSetPhysics::step (three axes: motor, drive train,
// cascaded loops, encoder; the Simbody leg) over 500 periods in csp, csv and cst, and a disabled
// period; and a whole SYNC cycle of the CANopen side. Counts every operator new of the process while
// the cycle runs (tests/support).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include <legbench/drivers/cia402/drive_units.h>
#include <legbench/drivers/emulator/drive_set_physics.h>
#include <legbench/plant/hip_motion.h>
#include <legbench/bench/config/drive_data.h>
#include "tests/drivers/emulator/emulator_harness.h"
#include "tests/support/allocation_counter.h"

namespace legbench::emulator {
namespace {

using legbench::test::AllocationWindow;

TEST(NoAllocation, FiveHundredPeriodsOfTheDriveSet) {
  {
    const AllocationWindow counter;  // the counter is live in this executable
    void* memory = ::operator new(16);
    ::operator delete(memory);
    ASSERT_EQ(counter.count(), 1u);
  }
  const plant::DriveSet drives = config::default_drive_data();
  const AxisConfigs configs = make_axis_configs(drives, plant::LegParameters{});
  const plant::FixedHip hip;
  DriveSetPhysics set(plant::LegParameters{}, configs, hip);
  set.reset(plant::JointVector(0.5, 0.0, 0.0), plant::JointVector::Zero());

  AxisCommands commands;
  for (int i = 0; i < kAxisCount; ++i) commands[i].enabled = true;
  commands[0].set_points.mode = cia402::Mode::cyclic_sync_position;
  commands[1].set_points.mode = cia402::Mode::cyclic_sync_velocity;
  commands[2].set_points.mode = cia402::Mode::cyclic_sync_torque;
  set.step(commands);  // first use of every path, outside the count

  std::uint64_t allocations = 0;
  std::int64_t checksum = 0;
  for (int k = 0; k < 500; ++k) {
    const double t = k * 2e-3;
    commands[0].set_points.target_position =
        cia402::position_to_drive(configs[0].units, 0.5 + 0.2 * std::sin(6.28 * t)).value;
    commands[1].set_points.target_velocity = static_cast<std::int32_t>(300.0 * std::sin(6.28 * t));
    commands[2].set_points.target_torque = static_cast<std::int16_t>(50.0 * std::sin(6.28 * t));
    for (AxisCommand& c : commands) c.enabled = k != 250;  // one disabled period
    const AllocationWindow counter;
    const AxisFeedbacks& feedback = set.step(commands);
    allocations += counter.count();
    checksum += feedback[0].position_actual + feedback[1].velocity_actual + feedback[2].torque_actual;
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_NE(checksum, 0);
}

}  // namespace
}  // namespace legbench::emulator

namespace legbench::emulator {
namespace {

// The same for the CANopen side: one SYNC cycle of the three emulated drives (RPDO1 x 3 latched, TPDOs
// packed and sent, the physics' period, the actual values and the state machines), 300 cycles in csp.
TEST(NoAllocation, SyncCyclesOfTheEmulator) {
  test::ThreeDrives t;
  t.bring_up();
  FrameList out;
  std::array<canopen::CanFrame, kAxisCount> rpdos;
  const canopen::CanFrame sync = canopen::encode_sync();
  std::uint64_t allocations = 0;
  std::size_t frames = 0;
  for (int k = 0; k < 300; ++k) {
    for (int i = 0; i < kAxisCount; ++i) {
      const auto target = static_cast<std::int32_t>(
          t.emulator.drive(i).objects().get(cia402::object::kPositionActualValue.address) + 20);
      const auto payload = cia402::default_pdos::kRpdo1Mapping.pack({target, 0, cia402::controlword::kEnableOperation});
      rpdos[static_cast<std::size_t>(i)] =
          canopen::CanFrame::data(0x201 + static_cast<std::uint32_t>(i), can::IdFormat::standard, payload->span());
    }
    out.clear();
    const AllocationWindow counter;
    for (const canopen::CanFrame& f : rpdos) t.emulator.on_frame(f, std::chrono::nanoseconds::zero(), out);
    t.emulator.on_frame(sync, std::chrono::nanoseconds::zero(), out);
    t.emulator.on_time(std::chrono::nanoseconds::zero(), out);
    allocations += counter.count();
    frames += out.size();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(frames, 300u * 3u + 60u * 3u);  // TPDO1 every SYNC, TPDO2 every 5th, per drive
  for (int i = 0; i < kAxisCount; ++i) EXPECT_EQ(t.emulator.drive(i).state(), cia402::State::operation_enabled);
}

}  // namespace
}  // namespace legbench::emulator
