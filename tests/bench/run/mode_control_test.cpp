// ModeControl: the set-point of each mode from the reference, the feed-forward and the measured error;
// the error's rate from measurements of different SYNCs only; cst's torque through the drive train and
// within the drive's max torque.

#include <legbench/bench/run/mode_control.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include <gtest/gtest.h>

#include <legbench/bench/config/drive_data.h>
#include <legbench/bench/run/feedforward_model.h>

namespace legbench::bench {
namespace {

using config::ControlMode;

constexpr double kPeriod = 0.002;

struct Fixture {
  explicit Fixture(ControlMode mode, plant::JointVector max_torque = plant::JointVector::Zero()) {
    control.modes.fill(mode);
    control.csv_kp_per_s = {20.0, 30.0, 40.0};
    control.cst_kp_Nm_per_rad = {2000.0, 1500.0, 300.0};
    control.cst_kd_Nms_per_rad = {50.0, 30.0, 5.0};
    modes = std::make_unique<ModeControl>(control, drives, max_torque, kPeriod);
    acting.q = plant::JointVector(0.5, -0.1, 0.02);
    acting.qd = plant::JointVector(2.0, -1.0, 0.3);
    acting.qdd = plant::JointVector::Zero();
    model.joint_torque_Nm = plant::JointVector(5.0, -3.0, 0.1);
    for (int j = 0; j < plant::kJointCount; ++j) {
      model.drive_torque_Nm[j] = drive_torque_Nm(drives[j], model.joint_torque_Nm[j], acting.qd[j]);
    }
  }
  const plant::DriveSet drives = config::default_drive_data();
  config::ControlScenario control;
  std::unique_ptr<ModeControl> modes;
  plant::JointTrajectorySample acting;
  Feedforward model;
};

TEST(ModeControl, CspSendsTheTargetAndTheModelTorque) {
  Fixture f(ControlMode::csp);
  f.modes->measure(plant::JointVector(0.01, 0.01, 0.01), {1, 1, 1});
  for (int j = 0; j < plant::kJointCount; ++j) {
    const JointSetPoint s = f.modes->set_point(j, 0.3 + j, f.acting, f.model);
    EXPECT_EQ(s.position_rad, 0.3 + j);
    EXPECT_EQ(s.torque_Nm, f.model.drive_torque_Nm[j]);
  }
}

TEST(ModeControl, CsvSendsTheReferenceVelocityPlusThePositionCorrection) {
  Fixture f(ControlMode::csv);
  const plant::JointVector error(0.01, -0.02, 0.003);
  f.modes->measure(error, {4, 4, 4});
  for (int j = 0; j < plant::kJointCount; ++j) {
    const JointSetPoint s = f.modes->set_point(j, 0.0, f.acting, f.model);
    EXPECT_DOUBLE_EQ(s.velocity_radps, f.acting.qd[j] + f.control.csv_kp_per_s[j] * error[j]);
    EXPECT_EQ(s.torque_Nm, f.model.drive_torque_Nm[j]) << "the torque feed-forward as in csp";
  }
}

TEST(ModeControl, CstIsThePdOnTheModelTorqueThroughTheDriveTrain) {
  Fixture f(ControlMode::cst);
  f.modes->measure(plant::JointVector(0.001, 0.002, 0.0), {10, 10, 10});
  f.modes->measure(plant::JointVector(0.003, 0.001, 0.0005), {11, 11, 11});
  const plant::JointVector rate = (plant::JointVector(0.003, 0.001, 0.0005) - plant::JointVector(0.001, 0.002, 0.0)) / kPeriod;
  for (int j = 0; j < plant::kJointCount; ++j) {
    EXPECT_NEAR(f.modes->error_rate_radps()[j], rate[j], 1e-12);
    const double joint = f.model.joint_torque_Nm[j] + f.control.cst_kp_Nm_per_rad[j] * f.modes->error_rad()[j] +
                         f.control.cst_kd_Nms_per_rad[j] * rate[j];
    const JointSetPoint s = f.modes->set_point(j, 0.0, f.acting, f.model);
    EXPECT_NEAR(s.torque_Nm, drive_torque_Nm(f.drives[j], joint, f.acting.qd[j]), 1e-12);
    EXPECT_FALSE(s.clamped);
  }
  // The drive train: driving the joint the motor must give more than a lossless train would need.
  const JointSetPoint knee = f.modes->set_point(0, 0.0, f.acting, f.model);
  const double joint = f.model.joint_torque_Nm[0] + 2000.0 * 0.003 + 50.0 * rate[0];
  EXPECT_GT(knee.torque_Nm, joint);
}

TEST(ModeControl, ALateMeasurementKeepsTheLastRateInsteadOfAZeroSpeed) {
  Fixture f(ControlMode::cst);
  f.modes->measure(plant::JointVector(0.0, 0.0, 0.0), {20, 20, 20});
  f.modes->measure(plant::JointVector(0.002, 0.0, 0.0), {21, 21, 21});
  const double rate = f.modes->error_rate_radps()[0];
  EXPECT_NEAR(rate, 1.0, 1e-12);
  // The knee's TPDO1 of SYNC 22 came late: its measurement is still of SYNC 21 (another error, as its
  // reference is matched to SYNC 21 too, but the same sample): the rate stays.
  f.modes->measure(plant::JointVector(0.002, 0.0, 0.0), {21, 22, 22});
  EXPECT_NEAR(f.modes->error_rate_radps()[0], rate, 1e-12);
  // Two SYNCs later: the difference over both periods.
  f.modes->measure(plant::JointVector(0.006, 0.0, 0.0), {23, 23, 23});
  EXPECT_NEAR(f.modes->error_rate_radps()[0], 0.004 / (2 * kPeriod), 1e-12);
}

TEST(ModeControl, CstStaysWithinTheDrivesMaxTorqueAndCountsTheClamps) {
  Fixture f(ControlMode::cst, plant::JointVector(20.0, 20.0, 0.0));
  f.modes->measure(plant::JointVector(0.5, -0.5, 0.5), {1, 1, 1});  // 1000 N m asked of the knee
  const JointSetPoint knee = f.modes->set_point(0, 0.0, f.acting, f.model);
  const JointSetPoint ankle = f.modes->set_point(1, 0.0, f.acting, f.model);
  const JointSetPoint ie = f.modes->set_point(2, 0.0, f.acting, f.model);  // no limit of ours
  EXPECT_EQ(knee.torque_Nm, 20.0);
  EXPECT_EQ(ankle.torque_Nm, -20.0);
  EXPECT_TRUE(knee.clamped);
  EXPECT_TRUE(ankle.clamped);
  EXPECT_FALSE(ie.clamped);
  EXPECT_GT(ie.torque_Nm, 100.0);
  EXPECT_EQ(f.modes->clamped_set_points(), 2u);
}

TEST(ModeControl, GainsMustBePositive) {
  config::ControlScenario control;
  control.cst_kd_Nms_per_rad[1] = 0.0;
  EXPECT_THROW(ModeControl(control, config::default_drive_data(), plant::JointVector::Zero(), kPeriod),
               std::invalid_argument);
  EXPECT_THROW(ModeControl(config::ControlScenario{}, config::default_drive_data(), plant::JointVector::Zero(), 0.0),
               std::invalid_argument);
}

TEST(ModeControl, ModesMapToTheCiA402Values) {
  EXPECT_EQ(static_cast<int>(cia402_mode(ControlMode::csp)), 8);
  EXPECT_EQ(static_cast<int>(cia402_mode(ControlMode::csv)), 9);
  EXPECT_EQ(static_cast<int>(cia402_mode(ControlMode::cst)), 10);
}

}  // namespace
}  // namespace legbench::bench
