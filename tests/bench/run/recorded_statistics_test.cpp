// The drive temperatures from a recording: the highest reading per joint, the rows before the first
// reading (nan) skipped, none when a joint was never read, and nothing at all from a recording made
// before the temperature columns.
#include <legbench/bench/report/recorded_statistics.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <legbench/bench/config/drive_data.h>
#include <legbench/plant/drive_parameters.h>

namespace {

using legbench::bench::add_drive_temperatures;
using legbench::bench::RunStatistics;
using legbench::bench::SamplesTable;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

SamplesTable table(const std::vector<double>& knee, const std::vector<double>& ankle_pf, const std::vector<double>& ankle_ie) {
  SamplesTable t;
  t.add_column("knee_temperature_C") = knee;
  t.add_column("ankle_pf_temperature_C") = ankle_pf;
  t.add_column("ankle_ie_temperature_C") = ankle_ie;
  t.phases().assign(knee.size(), "gait");
  return t;
}

TEST(RecordedDriveTemperature, TheHighestReadingPerJointSkippingTheRowsBeforeTheFirst) {
  RunStatistics s;
  add_drive_temperatures(s, table({kNaN, 25.0, 31.2, 30.9}, {kNaN, kNaN, 24.5, 24.6}, {kNaN, kNaN, kNaN, kNaN}));
  EXPECT_TRUE(s.drive_temperature_recorded);
  ASSERT_TRUE(s.max_drive_temperature_C[0].has_value());
  EXPECT_EQ(*s.max_drive_temperature_C[0], 31.2);
  ASSERT_TRUE(s.max_drive_temperature_C[1].has_value());
  EXPECT_EQ(*s.max_drive_temperature_C[1], 24.6);
  EXPECT_FALSE(s.max_drive_temperature_C[2].has_value()) << "never read";
}

TEST(RecordedDriveTemperature, ARecordingWithoutTheColumnsHasNone) {
  SamplesTable t;
  t.add_column("knee_current_A") = {1.0, 2.0};
  t.phases().assign(2, "gait");
  RunStatistics s;
  add_drive_temperatures(s, t);
  EXPECT_FALSE(s.drive_temperature_recorded);
}

TEST(RecordedDriveTemperature, BelowZeroIsAReadingToo) {
  RunStatistics s;
  add_drive_temperatures(s, table({std::nan(""), -5.5}, {40.0, 41.0}, {kNaN, 25.0}));
  EXPECT_EQ(s.max_drive_temperature_C[0].value_or(99.0), -5.5) << "a cold drive is a reading too";
}

}  // namespace

namespace {

// The motor duty is the RMS of the motor torque the drives report (the <joint>_torque_Nm column is that
// torque times N) over the motor's nominal torque, whatever the sampled current says: a knee whose
// drive torque alternates +-N x 0.24 N m (twice the nominal 0.12 N m) has duty 2, its current column
// (an instant of the current loop's ripple) notwithstanding; a still joint has 0.
TEST(RecordedMotorDuty, IsTheRmsReportedMotorTorqueOverTheNominalTorque) {
  const auto& drives = legbench::config::default_drive_data();
  const double n_knee = legbench::plant::total_ratio(drives[0]);
  const double n_ankle = legbench::plant::total_ratio(drives[1]);
  SamplesTable t;
  t.add_column("knee_torque_Nm") = {0.24 * n_knee, -0.24 * n_knee, 0.24 * n_knee, -0.24 * n_knee};
  t.add_column("ankle_pf_torque_Nm") = {0.06 * n_ankle, 0.06 * n_ankle, 0.0, 0.0};
  t.add_column("ankle_ie_torque_Nm") = {0.0, 0.0, 0.0, 0.0};
  t.add_column("knee_current_A") = {0.0, 0.0, 0.0, 0.0};
  t.add_column("ankle_pf_current_A") = {30.0, 30.0, 30.0, 30.0};
  t.add_column("ankle_ie_current_A") = {0.0, 0.0, 0.0, 0.0};
  t.phases().assign(4, "gait");
  RunStatistics s;
  legbench::bench::add_recorded_statistics(s, t, drives, false);
  EXPECT_NEAR(s.motor_duty[0], 2.0, 1e-12);
  EXPECT_NEAR(s.motor_duty[1], std::sqrt(0.5) * 0.5, 1e-12);
  EXPECT_EQ(s.motor_duty[2], 0.0);
}

}  // namespace
