// The controller's set-points: the position in increments through the (homed) units, the torque offset
// from Newton-Euler through the drive train, and saturation reported.
#include "bench/run/feedforward_controller.h"

#include <gtest/gtest.h>

#include "bench/config/drive_data.h"
#include "plant/newton_euler.h"

namespace {

using namespace legbench;
using bench::FeedforwardController;
using plant::JointVector;

TEST(FeedforwardController, SetPointsAreTheReferenceAndTheInverseDynamicsInDriveUnits) {
  const plant::DriveSet& drives = config::default_drive_data();
  const plant::LegModel model = plant::LegModel::build(plant::LegParameters{});
  FeedforwardController controller(model, drives, bench::make_drive_unit_set(drives));
  bench::JointReference reference;
  reference.q = JointVector(0.5, -0.1, 0.05);
  reference.qd = JointVector(2.0, -1.0, 0.3);
  reference.qdd = JointVector(-10.0, 4.0, 1.0);
  plant::HipState hip;
  hip.thigh_rad = 0.2;
  hip.thigh_radps = 1.0;
  const bench::DriveSetPoints& sp = controller.compute(reference, hip, true);
  const JointVector tau = plant::newton_euler_torques(model, reference.q, reference.qd, reference.qdd, hip);
  for (int j = 0; j < plant::kJointCount; ++j) {
    EXPECT_EQ(sp[j].target_position, cia402::position_to_drive(controller.units(j), reference.q[j]).value);
    const double motor = plant::motor_torque_Nm(drives[j], tau[j], reference.qd[j]);
    EXPECT_EQ(sp[j].torque_offset, cia402::motor_torque_to_drive(controller.units(j), motor).value);
    EXPECT_FALSE(sp[j].saturated);
  }
  EXPECT_NE(sp[0].torque_offset, 0);
  EXPECT_TRUE(controller.joint_torque_Nm().isApprox(tau));
}

TEST(FeedforwardController, HomedUnitsShiftTheTargetsAndHoldSendsNoTorque) {
  const plant::DriveSet& drives = config::default_drive_data();
  FeedforwardController controller(plant::LegModel::build({}), drives, bench::make_drive_unit_set(drives));
  cia402::DriveUnits homed = controller.units(1);
  homed.home_offset_increments = 1000;
  controller.set_units(1, homed);
  const bench::DriveSetPoints& sp = controller.hold(JointVector::Zero());
  EXPECT_EQ(sp[1].target_position, 1000);
  EXPECT_EQ(sp[0].target_position, 0);
  EXPECT_EQ(sp[0].torque_offset, 0);
}

TEST(FeedforwardController, ATargetBeyondTheIntegerRangeIsReportedSaturated) {
  const plant::DriveSet& drives = config::default_drive_data();
  FeedforwardController controller(plant::LegModel::build({}), drives, bench::make_drive_unit_set(drives));
  const bench::DriveSetPoints& sp = controller.hold(JointVector(1e6, 0.0, 0.0));
  EXPECT_TRUE(sp[0].saturated);
  EXPECT_FALSE(sp[1].saturated);
}

}  // namespace
