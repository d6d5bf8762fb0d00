// Homing on the current position: the count read now is made to mean the configured joint angle.

#include <legbench/drivers/cia402/homing.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>

namespace legbench::cia402 {
namespace {

// The knee of drives.yaml: 4096 counts, N = 16 x 2 pi x 1.2, 78643.2 increments per joint radian.
constexpr DriveUnits kKnee{.increments_per_motor_turn = 4096,
                           .total_ratio = 16 * 2 * std::numbers::pi * 1.2,
                           .rated_torque_Nm = 0.12};

// Given the knee held at 0.3 rad in a fixture while the drive counts 123456, when the master homes by
// offset, then the offset is 123456 - 0.3 x 78643.2 = 99863.04 -> 99863, and the reading maps to 0.3 rad
// within half an increment.
TEST(Homing, MasterOffsetMakesTheCurrentReadingTheConfiguredAngle) {
  EXPECT_EQ(home_offset_for(kKnee, 123456, 0.3),
            (Converted<std::int32_t>{99863, ConversionStatus::in_range}));
  const Converted<DriveUnits> homed_knee = homed(kKnee, 123456, 0.3);
  ASSERT_TRUE(homed_knee.ok());
  EXPECT_EQ(homed_knee.value.home_offset_increments, 99863);
  EXPECT_LE(std::abs(position_from_drive(homed_knee.value, 123456) - 0.3),
            0.5 / kKnee.increments_per_joint_rad());
  // And set-points go out relative to it: the same angle is the same count.
  EXPECT_EQ(position_to_drive(homed_knee.value, 0.3).value, 123456);
}

TEST(Homing, MasterOffsetWorksFromAnyCount) {
  for (const std::int32_t count : {0, -5000000, 5000000, 2147000000, -2147000000}) {
    for (const double angle : {-1.2, 0.0, 0.7}) {
      const Converted<DriveUnits> units = homed(kKnee, count, angle);
      ASSERT_TRUE(units.ok()) << count << " " << angle;
      EXPECT_LE(std::abs(position_from_drive(units.value, count) - angle),
                0.5 / kKnee.increments_per_joint_rad())
          << count << " " << angle;
    }
  }
}

TEST(Homing, AnOffsetThatDoesNotFitLeavesTheUnitsAsTheyWere) {
  DriveUnits units = kKnee;
  units.home_offset_increments = 42;
  // At the top of the count range, calling this the joint's -1 rad needs an offset above 2^31.
  const Converted<DriveUnits> result = homed(units, 2147483000, -1.0);
  EXPECT_EQ(result.status, ConversionStatus::clamped_high);
  EXPECT_EQ(result.value.home_offset_increments, 42);
}

// Given the same fixture, when the drive homes itself (method 37, EPOS4 home position 30B0h), then
// the home position to write is the count of 0.3 rad with the units' offset, and after homing the
// drive's reading maps back to 0.3 rad.
TEST(Homing, DriveHomePositionForMethod37) {
  EXPECT_EQ(kHomingOnCurrentPosition, 37);
  const Converted<std::int32_t> home = home_position_for(kKnee, 0.3);
  EXPECT_EQ(home, (Converted<std::int32_t>{23593, ConversionStatus::in_range}));  // 23592.96
  const std::int32_t position_actual_after_homing = home.value;
  EXPECT_LE(std::abs(position_from_drive(kKnee, position_actual_after_homing) - 0.3),
            0.5 / kKnee.increments_per_joint_rad());
}

TEST(Homing, StartCommandIsEnableOperationWithBit4) { EXPECT_EQ(kStartHoming, 0x001F); }

// CiA 402-2 homing mode: bits 13 (homing error), 12 (homing attained), 10 (target reached).
TEST(Homing, StatusFromTheStatusword) {
  EXPECT_EQ(decode_homing_status(0x0000), HomingStatus::in_progress);
  EXPECT_EQ(decode_homing_status(0x0400), HomingStatus::interrupted_or_not_started);
  EXPECT_EQ(decode_homing_status(0x1000), HomingStatus::attained_target_not_reached);
  EXPECT_EQ(decode_homing_status(0x1400), HomingStatus::completed);
  EXPECT_EQ(decode_homing_status(0x2000), HomingStatus::error_velocity_not_zero);
  EXPECT_EQ(decode_homing_status(0x2400), HomingStatus::error_velocity_zero);
  EXPECT_EQ(decode_homing_status(0x3000), HomingStatus::reserved);
  EXPECT_EQ(decode_homing_status(0x3400), HomingStatus::reserved);
  // The state bits and the others do not matter: Operation enabled, voltage, remote.
  EXPECT_EQ(decode_homing_status(0x1637), HomingStatus::completed);
  EXPECT_EQ(decode_homing_status(0x0237), HomingStatus::in_progress);
}

}  // namespace
}  // namespace legbench::cia402
