// The feed-forward: Newton-Euler on the leg with the drives' armature, and the torque to send such that
// the drive units' kinematic conversion asks the motor for what the drive train needs.
#include <legbench/bench/run/feedforward_model.h>

#include <gtest/gtest.h>

#include <legbench/bench/config/drive_data.h>
#include <legbench/bench/config/drive_data_units.h>
#include <legbench/drivers/cia402/drive_units.h>
#include <legbench/plant/newton_euler.h>

namespace {

using namespace legbench;
using plant::JointVector;

TEST(FeedforwardModel, TheSentTorqueAsksTheMotorForWhatTheTrainNeeds) {
  const plant::DriveSet& drives = config::default_drive_data();
  bench::FeedforwardModel model(plant::LegParameters{}, drives);
  plant::JointTrajectorySample reference;
  reference.q = JointVector(0.5, -0.1, 0.05);
  reference.qd = JointVector(2.0, -1.0, 0.3);
  reference.qdd = JointVector(-10.0, 4.0, 1.0);
  plant::HipState hip;
  hip.thigh_rad = 0.2;
  hip.thigh_radps = 1.0;
  const bench::Feedforward& ff = model.compute(reference, hip);
  const plant::LegModel armature = plant::LegModel::build(bench::with_drive_armature({}, drives));
  EXPECT_TRUE(ff.joint_torque_Nm.isApprox(plant::newton_euler_torques(armature, reference.q, reference.qd, reference.qdd, hip)));
  for (int j = 0; j < plant::kJointCount; ++j) {
    const cia402::DriveUnits units = config::drive_units(drives[j]);
    const double motor = plant::motor_torque_Nm(drives[j], ff.joint_torque_Nm[j], reference.qd[j]);
    EXPECT_EQ(cia402::torque_to_drive(units, ff.drive_torque_Nm[j]).value, cia402::motor_torque_to_drive(units, motor).value);
  }
  // Driving (torque and speed of one sign) costs more than the joint torque, back-driving less.
  EXPECT_GT(std::abs(ff.drive_torque_Nm[0]) , 0.0);
  const double eta = plant::total_efficiency(drives[0]);
  const double ratio = ff.drive_torque_Nm[0] / ff.joint_torque_Nm[0];
  EXPECT_TRUE(std::abs(ratio - 1.0 / eta) < 1e-9 || std::abs(ratio - eta) < 1e-9) << ratio;
}

TEST(FeedforwardModel, TheArmatureComesFromTheDrives) {
  const plant::DriveSet& drives = config::default_drive_data();
  const plant::LegParameters leg = bench::with_drive_armature({}, drives);
  EXPECT_TRUE(leg.reflected_inertia_kgm2.isApprox(plant::reflected_inertias_kgm2(drives)));
  EXPECT_GT(leg.reflected_inertia_kgm2[0], 0.0);
}

}  // namespace
