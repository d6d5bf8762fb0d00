// A plant that diverges trips the emulated drives (DriveSetPhysics::divergence): its state stops being
// finite, so no encoder can be read; every drive reports a position sensor error (EMCY 7320h, Fault,
// 603Fh) and its actual values hold the last finite state. Made two ways, on the bus side in lockstep:
// a non-finite input the plant takes from outside it (the hip motion), and the plant-divergence fault
// kind (a non-finite joint torque), which the daemon's end-to-end test uses
// (tests/bench/plant_divergence_run_test.cpp).

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>

#include <legbench/drivers/canopen/emcy.h>
#include <legbench/drivers/cia402/objects.h>
#include <legbench/drivers/emulator/drive_emulator.h>
#include "tests/drivers/emulator/emulator_harness.h"

namespace legbench::emulator {
namespace {

using cia402::State;
using test::ThreeDrives;
namespace cw = cia402::controlword;
namespace object = cia402::object;
using namespace std::chrono_literals;

constexpr std::uint16_t kPositionSensorError = 0x7320;
constexpr std::uint8_t kGenericAndDeviceProfile = 0x21;
constexpr double kDivergesAt_s = 0.1;  // 50 SYNCs of 2 ms into the run
constexpr int kCycles = 100;

// A socket whose position stops being finite at a time: what the plant takes from outside it turns
// non-finite, as a diverging hip robot model or a bad clock would make it.
class HipThatTurnsNonFinite final : public plant::HipMotionSource {
 public:
  explicit HipThatTurnsNonFinite(double from_s) : from_s_(from_s) {}
  plant::HipState at(double t_s) const override {
    plant::HipState state;
    if (t_s >= from_s_) state.position_m.y() = std::numeric_limits<double>::quiet_NaN();
    return state;
  }

 private:
  double from_s_;
};

std::int32_t position_actual(const DriveEmulator& emulator, int axis) {
  return static_cast<std::int32_t>(emulator.drive(axis).objects().get(object::kPositionActualValue.address));
}

// Runs the enabled drives holding their positions, and checks that nothing failed before `at_s` and that
// from then on every drive is in Fault with 7320h, once, and reads the last finite encoder position.
void expect_every_drive_trips_on_the_divergence(ThreeDrives& t, double at_s) {
  t.bring_up();
  t.wire.take();
  std::array<std::int32_t, kAxisCount> before{};
  for (int k = 0; k < kCycles; ++k) {
    t.cycle(cw::kEnableOperation);
    if (std::chrono::duration<double>(t.emulator.virtual_time()).count() < at_s - 0.01) {
      ASSERT_TRUE(t.emulator.physics().divergence().empty()) << "cycle " << k << ": " << t.emulator.physics().divergence();
      for (int i = 0; i < kAxisCount; ++i) before[static_cast<std::size_t>(i)] = position_actual(t.emulator, i);
    }
  }
  EXPECT_FALSE(t.emulator.physics().divergence().empty());
  std::cout << "[ DIVERGED ] " << t.emulator.physics().divergence() << "\n";
  for (int i = 0; i < kAxisCount; ++i) {
    const canopen::NodeId node = t.emulator.options().nodes[static_cast<std::size_t>(i)];
    const auto emcys = t.wire.emcys(node);
    ASSERT_EQ(emcys.size(), 1u) << "axis " << i;
    EXPECT_EQ(emcys.front().error_code, kPositionSensorError) << "axis " << i;
    EXPECT_EQ(emcys.front().error_register, kGenericAndDeviceProfile) << "axis " << i;
    EXPECT_EQ(t.emulator.drive(i).state(), State::fault) << "axis " << i;
    EXPECT_EQ(t.wire.read<std::uint16_t>(node, object::kErrorCode.address), kPositionSensorError) << "axis " << i;
    // The encoder holds the last finite state: within a few increments of where it stood (the drives
    // held still), never a garbage value from a NaN.
    EXPECT_NEAR(position_actual(t.emulator, i), before[static_cast<std::size_t>(i)], 50) << "axis " << i;
  }
}

TEST(PlantDivergence, ANonFiniteHipMotionTripsEveryDriveWithAPositionSensorError) {
  const HipThatTurnsNonFinite hip(kDivergesAt_s);
  ThreeDrives t(test::lockstep_options(), plant::JointVector(0.3, 0.0, 0.0), &hip);
  expect_every_drive_trips_on_the_divergence(t, kDivergesAt_s);
}

TEST(PlantDivergence, TheFaultKindTripsEveryDriveWithAPositionSensorError) {
  ThreeDrives t;
  const FaultSpec spec = parse_fault_spec("ankle_pf:plant-divergence@0.1");
  EXPECT_EQ(spec.kind, FaultKind::plant_divergence);
  EXPECT_EQ(to_string(spec.kind), "plant-divergence");
  t.emulator.inject(spec);
  expect_every_drive_trips_on_the_divergence(t, *spec.at_s);
}

}  // namespace
}  // namespace legbench::emulator
