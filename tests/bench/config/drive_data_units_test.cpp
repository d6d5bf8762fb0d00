// The drive units of the shipped drive data (plant/params/drives.yaml): they agree with the plant's own
// drive-train arithmetic, and a bad number names the joint and the field.

#include <legbench/bench/config/drive_data_units.h>

#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>
#include <string>

#include <legbench/bench/config/drive_data.h>

namespace legbench::config {
namespace {

const plant::DriveParameters& knee() { return default_drive_data()[0]; }

TEST(DriveDataUnits, AreThePlantsDriveTrain) {
  const cia402::DriveUnits units = drive_units(knee());
  EXPECT_EQ(units.total_ratio, plant::total_ratio(knee()));
  EXPECT_DOUBLE_EQ(units.increments_per_joint_rad(), plant::joint_counts_per_rad(knee()));
  EXPECT_EQ(units.rated_torque_Nm, knee().motor.nominal_torque_Nm);
  // rpm = motor rad/s x 60 / (2 pi).
  EXPECT_NEAR(cia402::velocity_to_drive(units, 3.3).value,
              plant::motor_speed_radps(knee(), 3.3) * 60 / (2 * std::numbers::pi), 0.5);
  EXPECT_EQ(drive_units(knee(), 1234).home_offset_increments, 1234);
}

// The conversion is kinematic; the drive train's efficiency belongs to the physics. 10 N m at the
// knee, driving: the lossless motor torque is 10 / N = 82.9 mNm (691 per mille), the motor really
// supplies 10 / (N x 0.81 x 0.9) = 113.7 mNm (948 per mille).
TEST(DriveDataUnits, LeaveTheEfficiencyToThePhysics) {
  const cia402::DriveUnits units = drive_units(knee());
  EXPECT_EQ(cia402::torque_to_drive(units, 10.0).value, 691);
  EXPECT_EQ(cia402::motor_torque_to_drive(units, plant::motor_torque_Nm(knee(), 10.0, 1.0)).value, 948);
}

TEST(DriveDataUnits, NameTheJointAndTheField) {
  plant::DriveParameters drive = knee();
  drive.encoder.quadrature_counts_per_turn = 0;
  try {
    drive_units(drive);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("drive 'knee'"), std::string::npos) << message;
    EXPECT_NE(message.find("encoder.quadrature_counts_per_turn"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace legbench::config
