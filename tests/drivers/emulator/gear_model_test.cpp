// The drive train: ratio and efficiency by the direction of power flow, consistent with
// plant::motor_torque_Nm; the blend near standstill; the backlash dead band.
//
// knee of drives.yaml: N = 16 x 2 pi x 12 / 10 = 120.637, eta = 0.81 x 0.9 = 0.729,
// J_r = (99.5 + 15) gcm^2 x N^2 = 0.1666 kg m^2 at the joint.

#include <legbench/drivers/emulator/gear_model.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <legbench/bench/config/drive_data.h>
#include <legbench/plant/drive_parameters.h>

namespace legbench::emulator {
namespace {

const GearTrainConfig kKnee = make_gear_train_config(config::default_drive_data()[0]);

TEST(GearTrain, FromTheDriveData) {
  EXPECT_NEAR(kKnee.ratio, 16 * 2 * std::numbers::pi * 1.2, 1e-12);
  EXPECT_DOUBLE_EQ(kKnee.efficiency, 0.81 * 0.9);
  EXPECT_NEAR(kKnee.rotor_inertia_kgm2, 114.5e-7 * kKnee.ratio * kKnee.ratio, 1e-12);
  EXPECT_NEAR(kKnee.rotor_inertia_kgm2, 0.1666, 1e-4);
  EXPECT_DOUBLE_EQ(kKnee.backlash_rad, 0.0);
}

// Given 0.1 N m at the motor, when the motor drives the joint (torque and speed of one sign) the joint
// gets eta N x 0.1 = 8.794 N m; when the joint back-drives the motor it takes N x 0.1 / eta = 16.55 N m
// to hold it (the train's friction adds to the motor's torque).
TEST(GearTrain, EfficiencyByPowerFlow) {
  const double n = kKnee.ratio, eta = kKnee.efficiency;
  EXPECT_NEAR(joint_torque_Nm(kKnee, 0.1, 2.0), eta * n * 0.1, 1e-12);
  EXPECT_NEAR(joint_torque_Nm(kKnee, 0.1, 2.0), 8.794, 1e-3);
  EXPECT_NEAR(joint_torque_Nm(kKnee, 0.1, -2.0), n * 0.1 / eta, 1e-12);
  EXPECT_NEAR(joint_torque_Nm(kKnee, 0.1, -2.0), 16.548, 1e-3);
  EXPECT_NEAR(joint_torque_Nm(kKnee, -0.1, -2.0), -eta * n * 0.1, 1e-12);
  EXPECT_NEAR(joint_torque_Nm(kKnee, -0.1, 2.0), -n * 0.1 / eta, 1e-12);
  // Power: driving, the joint receives eta of the motor's power; back-driven, the motor receives eta of
  // the joint's.
  const double qd = 2.0, motor_power = 0.1 * n * qd;
  EXPECT_NEAR(joint_torque_Nm(kKnee, 0.1, qd) * qd, eta * motor_power, 1e-9);
  EXPECT_NEAR(-motor_power, eta * joint_torque_Nm(kKnee, 0.1, -qd) * -qd, 1e-9);
}

// Given joint torques and speeds of both signs away from standstill, the motor torque of the train is
// plant::motor_torque_Nm's, and the train transmits it back to the same joint torque.
TEST(GearTrain, ConsistentWithThePlantConvention) {
  const plant::DriveParameters knee = config::default_drive_data()[0];
  const plant::DriveParameters ie = config::default_drive_data()[2];
  const GearTrainConfig ie_gear = make_gear_train_config(ie);
  for (const double tau : {-40.0, -3.0, 0.5, 12.0, 77.0}) {
    for (const double qd : {-6.0, -2.0, -1.0, 1.0, 2.0, 6.0}) {  // >= 20 v_s: tanh is 1 to the last bit
      const double plant_motor = plant::motor_torque_Nm(knee, tau, qd);
      EXPECT_NEAR(motor_torque_for_joint_Nm(kKnee, tau, qd), plant_motor, 1e-9 * std::abs(plant_motor))
          << tau << " N m at " << qd << " rad/s";
      EXPECT_NEAR(joint_torque_Nm(kKnee, plant_motor, qd), tau, 1e-9 * std::abs(tau));
      const double plant_ie = plant::motor_torque_Nm(ie, tau, qd);
      EXPECT_NEAR(motor_torque_for_joint_Nm(ie_gear, tau, qd), plant_ie, 1e-9 * std::abs(plant_ie));
    }
  }
  // The hard switch (v_s = 0) is the plant's everywhere, standstill included (qd = 0: the motor drives).
  GearTrainConfig hard = kKnee;
  hard.efficiency_speed_scale_radps = 0.0;
  for (const double tau : {-3.0, 3.0}) {
    for (const double qd : {-1e-6, 0.0, 1e-6}) {
      EXPECT_DOUBLE_EQ(motor_torque_for_joint_Nm(hard, tau, qd), plant::motor_torque_Nm(knee, tau, qd))
          << tau << " " << qd;
    }
  }
}

// The blend: lossless at standstill, the plant's factor at 5 v_s to 1e-4, monotonic and continuous.
TEST(GearTrain, EfficiencyBlendNearStandstill) {
  const double n = kKnee.ratio, eta = kKnee.efficiency, vs = kKnee.efficiency_speed_scale_radps;
  EXPECT_DOUBLE_EQ(vs, 0.05);
  EXPECT_NEAR(joint_torque_Nm(kKnee, 0.1, 0.0), n * 0.1, 1e-12);
  EXPECT_NEAR(joint_torque_Nm(kKnee, 0.1, 5 * vs) / (eta * n * 0.1), 1.0, 1e-4);
  EXPECT_NEAR(joint_torque_Nm(kKnee, 0.1, -5 * vs) / (n * 0.1 / eta), 1.0, 1e-4);
  double previous = joint_torque_Nm(kKnee, 0.1, -1.0);
  for (int k = -1000; k <= 1000; ++k) {
    const double tau = joint_torque_Nm(kKnee, 0.1, k * 1e-3);
    EXPECT_LE(tau, previous + 1e-12);             // falls as the speed goes from back-driven to driving
    EXPECT_LT(std::abs(tau - previous), 0.1);  // no jumps: the steepest slope is 76 N m per rad/s at 0
    previous = tau;
  }
}

// Given a knee train with 1 deg of play, the joint held still (qd = qdd = 0) and the rotor resting on
// the negative side, when the motor applies +0.05 N m (6.03 N m at the joint), then nothing reaches the
// joint while the rotor crosses the gap: J_r b = 1/2 N tau t^2 gives t = sqrt(2 b J_r / (N tau)) = 31 ms.
// At arrival the rotor's momentum N tau t reaches the joint as an impulse, so the joint has received all
// of the motor's impulse; from then on the train transmits the torque.
TEST(Backlash, DeadBandDelaysTheTorqueAndConservesMomentum) {
  GearTrainConfig gear = kKnee;
  gear.backlash_rad = 1.0 * std::numbers::pi / 180.0;
  Backlash play;
  play.reset_in_contact(gear, -1);
  EXPECT_DOUBLE_EQ(play.gap_rad(), -0.5 * gear.backlash_rad);
  const double motor_torque = 0.05, drive = gear.ratio * motor_torque;
  const double crossing = std::sqrt(2.0 * gear.backlash_rad * gear.rotor_inertia_kgm2 / drive);
  EXPECT_NEAR(crossing, 0.0310, 2e-4);
  const double dt = 1e-4;
  double impulse = 0.0, t = 0.0;
  double contact_time = -1.0;
  while (t < 0.05) {
    const double tau = play.transmit(gear, motor_torque, 0.0, 0.0, dt);
    t += dt;
    impulse += tau * dt;
    if (contact_time < 0.0) {
      if (play.in_contact()) {
        contact_time = t;
        EXPECT_NEAR(impulse, drive * t, drive * 2 * dt);  // all of it, at once
      } else {
        EXPECT_DOUBLE_EQ(tau, 0.0);
        EXPECT_GT(play.gap_rate_radps(), 0.0);
      }
    } else {
      EXPECT_DOUBLE_EQ(tau, joint_torque_Nm(gear, motor_torque, 0.0));
    }
  }
  EXPECT_NEAR(contact_time, crossing, 2 * dt);
  EXPECT_EQ(play.contact_side(), 1);
  EXPECT_DOUBLE_EQ(play.gap_rad(), 0.5 * gear.backlash_rad);
  EXPECT_NEAR(impulse, drive * t, drive * 2 * dt);

  // Reversing the torque lifts the rotor off at once.
  EXPECT_DOUBLE_EQ(play.transmit(gear, -motor_torque, 0.0, 0.0, dt), 0.0);
  EXPECT_FALSE(play.in_contact());
  EXPECT_LT(play.gap_rad(), 0.5 * gear.backlash_rad);
}

// Given contact on the positive side while the joint accelerates at 10 rad/s^2, the contact holds as long
// as the motor gives more than J_r qdd (1.67 N m at the joint) and lifts off below that.
TEST(Backlash, ContactHoldsWhileTheMotorLeadsTheJoint) {
  GearTrainConfig gear = kKnee;
  gear.backlash_rad = 0.01;
  Backlash play;
  play.reset_in_contact(gear, 1);
  const double needed = gear.rotor_inertia_kgm2 * 10.0 / gear.ratio;  // motor torque, 13.8 mNm
  EXPECT_NE(play.transmit(gear, 1.1 * needed, 0.0, 10.0, 1e-4), 0.0);
  EXPECT_TRUE(play.in_contact());
  EXPECT_DOUBLE_EQ(play.transmit(gear, 0.9 * needed, 0.0, 10.0, 1e-4), 0.0);
  EXPECT_FALSE(play.in_contact());
}

TEST(Backlash, NoPlayForwardsTheTrainTorque) {
  Backlash play;
  EXPECT_DOUBLE_EQ(play.transmit(kKnee, 0.1, 1.0, 5.0, 1e-4), joint_torque_Nm(kKnee, 0.1, 1.0));
  EXPECT_DOUBLE_EQ(play.gap_rad(), 0.0);
}

}  // namespace
}  // namespace legbench::emulator
