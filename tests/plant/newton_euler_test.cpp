// Newton-Euler inverse dynamics: hand-derived static and dynamic cases, base motion, friction and
// armature, and agreement with Lagrange-Euler over random gait-like states (the paper's own proof).

#include <legbench/plant/newton_euler.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include <legbench/plant/lagrange_euler.h>
#include "tests/plant/random_states.h"

namespace legbench::plant {
namespace {

constexpr double kPi = std::numbers::pi;

LegModel default_model() { return LegModel::build(LegParameters{}); }

LegModel model_with_drives() {
  LegParameters p;
  p.viscous_friction_Nms_per_rad = {0.12, 0.08, 0.03};
  p.coulomb_friction_Nm = {0.35, 0.2, 0.05};
  p.reflected_inertia_kgm2 = {0.021, 0.017, 0.004};
  return LegModel::build(p);
}

LegModel model_without_gravity() {
  LegParameters p;
  p.gravity_mps2 = 0.0;
  return LegModel::build(p);
}

double max_abs(const JointVector& v) { return v.cwiseAbs().maxCoeff(); }

// ---- Statics: gravity torques derived by hand from the geometry -----------------------------------
// Gravity points along +x0 while the thigh is vertical. With the joint axes of knee and ankle_pf both
// along z0, the torque a joint must supply to hold the links beyond it is
//   tau_j = -z0 . sum_i (h_i - o_j) x (m_i g x0) = g sum_i m_i (h_i - o_j).y0
// (the y0 coordinate, i.e. the posterior lever arm). In frame 0: shank COM (l1/2 cos t1, l1/2 sin t1),
// ankle (l1 cos t1, l1 sin t1), and the yoke and foot COMs both at ankle + d3/2 (sin t12, -cos t12),
// t12 = t1 + t2 (half way to the toe of the closed form). The foot's COM lies on the inversion axis, so
// gravity never loads ankle_ie.

TEST(NewtonEuler, HangingLegAtZeroHoldsTheAnteriorFoot) {
  // q = 0: the shank COM is right under the knee, but the yoke and foot COMs sit d3/2 anterior (-y0) of
  // the ankle, so both knee and ankle_pf must hold -(m2 + m3) g d3/2 (a dorsiflexing, extending moment).
  const LegModel model = default_model();
  const JointVector tau = newton_euler_torques(model, JointVector::Zero(), JointVector::Zero(), JointVector::Zero());
  const double expected = -(1.34 + 1.34) * 9.81 * 0.25 / 2.0;  // -3.28635 N m
  EXPECT_NEAR(tau[0], expected, 1e-12);
  EXPECT_NEAR(tau[1], expected, 1e-12);
  EXPECT_NEAR(tau[2], 0.0, 1e-12);
}

TEST(NewtonEuler, KneeAtNinetyDegreesHoldsTheHorizontalShank) {
  // t1 = 90 deg, t2 = 0: the shank is horizontal (posterior, along y0); the yoke and foot hang straight
  // below the ankle. Knee: g (m1 l1/2 + (m2 + m3) l1); ankle_pf: lever arm zero.
  const LegModel model = default_model();
  const JointVector tau =
      newton_euler_torques(model, JointVector(kPi / 2.0, 0.0, 0.0), JointVector::Zero(), JointVector::Zero());
  const double expected_knee = 9.81 * (1.74 * 0.45 / 2.0 + (1.34 + 1.34) * 0.45);  // 15.671475 N m
  EXPECT_NEAR(tau[0], expected_knee, 1e-12);
  EXPECT_NEAR(tau[0], 15.671475, 1e-9);
  EXPECT_NEAR(tau[1], 0.0, 1e-12);
  EXPECT_NEAR(tau[2], 0.0, 1e-12);
}

TEST(NewtonEuler, GravityTorquesMatchHandFormulaOverPostures) {
  const LegModel model = default_model();
  const double g = 9.81, m1 = 1.74, m23 = 2.68, l1 = 0.45, d3 = 0.25;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int n = 0; n < 200; ++n) {
    const JointVector q(angle(rng), angle(rng), angle(rng));
    const double t12 = q[0] + q[1];
    const double knee = g * (m1 * l1 / 2.0 * std::sin(q[0]) + m23 * (l1 * std::sin(q[0]) - d3 / 2.0 * std::cos(t12)));
    const double ankle = -g * m23 * d3 / 2.0 * std::cos(t12);
    const JointVector tau = newton_euler_torques(model, q, JointVector::Zero(), JointVector::Zero());
    EXPECT_NEAR(tau[0], knee, 1e-12);
    EXPECT_NEAR(tau[1], ankle, 1e-12);
    EXPECT_NEAR(tau[2], 0.0, 1e-12);
  }
}

TEST(NewtonEuler, GravityTurnsWithTheThigh) {
  // Thigh horizontal forward (phi = 90 deg): x0 = +X, y0 = -Y, so gravity is +g y0 in frame 0 and
  // tau_j = -g sum_i m_i (h_i - o_j).x0. At q = 0 the knee holds the whole horizontal leg; the ankle's
  // links lie straight out along x0 from the ankle, with no lever arm about it.
  const LegModel model = default_model();
  HipState hip;
  hip.thigh_rad = kPi / 2.0;
  const JointVector tau =
      newton_euler_torques(model, JointVector::Zero(), JointVector::Zero(), JointVector::Zero(), hip);
  EXPECT_NEAR(tau[0], -9.81 * (1.74 * 0.45 / 2.0 + 2.68 * 0.45), 1e-12);
  EXPECT_NEAR(tau[1], 0.0, 1e-12);
  EXPECT_NEAR(tau[2], 0.0, 1e-12);
}

TEST(NewtonEuler, UpwardHipAccelerationActsAsStrongerGravity) {
  const LegModel model = default_model();
  const JointVector q(0.4, -0.2, 0.1);
  const JointVector at_rest = newton_euler_torques(model, q, JointVector::Zero(), JointVector::Zero());
  HipState hip;
  hip.acceleration_mps2 = {0.0, 4.0};
  const JointVector lifted = newton_euler_torques(model, q, JointVector::Zero(), JointVector::Zero(), hip);
  EXPECT_LT(max_abs(lifted - at_rest * (9.81 + 4.0) / 9.81), 1e-12);
  EXPECT_GT(max_abs(lifted - at_rest), 1.0);  // the check above is not vacuous
}

TEST(NewtonEuler, ConstantHipVelocityChangesNothing) {
  const LegModel model = default_model();
  std::mt19937_64 rng(5);
  for (int n = 0; n < 100; ++n) {
    const JointState s = random_joint_state(rng);
    HipState moving;
    moving.position_m = {0.3, 1.0};
    moving.velocity_mps = {1.2, -0.7};
    HipState still;
    still.position_m = {-0.2, 0.8};
    EXPECT_LT(max_abs(newton_euler_torques(model, s.q, s.qd, s.qdd, moving) -
                      newton_euler_torques(model, s.q, s.qd, s.qdd, still)),
              1e-12);
  }
}

// ---- Dynamics by hand (g = 0, fixed socket) ---------------------------------------------------------
// Cylinder inertias about an axis across the long axis: m (3 r^2 + L^2) / 12.

TEST(NewtonEuler, KneeAccelerationFromRestAtZero) {
  // q = 0, qd = 0, qdd = (1, 0, 0): everything rotates about the knee axis z0.
  //   tau1 = D11 = sum_i I_i,zz + m1 (l1/2)^2 + (m2 + m3) (l1^2 + (d3/2)^2)
  //   tau2 = D21 = I_2,zz + I_3,zz + (m2 + m3) (d3/2)^2  ((h - ankle).(h - knee) = (d3/2)^2)
  //   tau3 = 0 (the foot's COM is on z3 and z3 is a principal axis of the other links' motion)
  const LegModel model = model_without_gravity();
  const double r = 0.02, l1 = 0.45, d3 = 0.25, m1 = 1.74, m2 = 1.34, m3 = 1.34;
  const double I1 = m1 * (3 * r * r + l1 * l1) / 12.0;
  const double I2 = m2 * (3 * r * r + d3 * d3) / 12.0;
  const double I3 = m3 * (3 * r * r + d3 * d3) / 12.0;
  const double D11 = I1 + I2 + I3 + m1 * l1 * l1 / 4.0 + (m2 + m3) * (l1 * l1 + d3 * d3 / 4.0);
  const double D21 = I2 + I3 + (m2 + m3) * d3 * d3 / 4.0;
  const JointVector tau =
      newton_euler_torques(model, JointVector::Zero(), JointVector::Zero(), JointVector(1.0, 0.0, 0.0));
  EXPECT_NEAR(tau[0], D11, 1e-14);
  EXPECT_NEAR(tau[1], D21, 1e-14);
  EXPECT_NEAR(tau[2], 0.0, 1e-14);
}

TEST(NewtonEuler, KneeSpinningAtConstantSpeedLoadsTheAnkle) {
  // q = 0, qd = (w, 0, 0), qdd = 0: the yoke and foot COMs (at h - knee = (l1, -d3/2) in frame 0) have
  // the centripetal acceleration -w^2 (h - knee). Their inertial forces have no moment about the knee,
  // but about the ankle (lever h - ankle = (0, -d3/2)):
  //   tau2 = (m2 + m3) [(0, -d3/2) x (-w^2 (l1, -d3/2))]_z = -(m2 + m3) w^2 l1 d3/2.
  const LegModel model = model_without_gravity();
  const double w = 3.0;
  const JointVector tau =
      newton_euler_torques(model, JointVector::Zero(), JointVector(w, 0.0, 0.0), JointVector::Zero());
  EXPECT_NEAR(tau[0], 0.0, 1e-13);
  EXPECT_NEAR(tau[1], -(1.34 + 1.34) * w * w * 0.45 * 0.25 / 2.0, 1e-13);
  EXPECT_NEAR(tau[2], 0.0, 1e-13);
}

TEST(NewtonEuler, FrictionAndArmatureAreAddedPerJoint) {
  const LegModel plain = default_model();
  const LegModel drives = model_with_drives();
  const JointVector q(0.5, 0.1, -0.2), qd(2.0, -0.004, 0.5), qdd(10.0, -5.0, 3.0);
  const JointVector extra = newton_euler_torques(drives, q, qd, qdd) - newton_euler_torques(plain, q, qd, qdd);
  EXPECT_NEAR(extra[0], 0.12 * 2.0 + 0.35 * std::tanh(200.0) + 0.021 * 10.0, 1e-12);
  EXPECT_NEAR(extra[1], 0.08 * -0.004 + 0.2 * std::tanh(-0.4) + 0.017 * -5.0, 1e-12);
  EXPECT_NEAR(extra[2], 0.03 * 0.5 + 0.05 * std::tanh(50.0) + 0.004 * 3.0, 1e-12);
}

// ---- Newton-Euler against Lagrange-Euler -----------------------------------------------------------

double worst_ne_le_disagreement(const LegModel& model, bool moving_base, unsigned seed, int samples) {
  std::mt19937_64 rng(seed);
  double worst = 0.0;
  for (int n = 0; n < samples; ++n) {
    const JointState s = random_joint_state(rng);
    const HipState hip = moving_base ? random_hip_state(rng) : HipState{};
    const JointVector ne = newton_euler_torques(model, s.q, s.qd, s.qdd, hip);
    const JointVector le = lagrange_euler_torques(model, s.q, s.qd, s.qdd, hip);
    worst = std::max(worst, max_abs(ne - le));
  }
  return worst;
}

TEST(NewtonEuler, MatchesLagrangeEulerFixedBase) {
  const double worst = worst_ne_le_disagreement(model_with_drives(), false, 1234, 2000);
  std::cout << "[ NE-LE    ] fixed base, 2000 states: max |tau_NE - tau_LE| = " << worst << " N m\n";
  RecordProperty("max_ne_le_fixed_base_Nm", std::to_string(worst));
  EXPECT_LE(worst, 1e-9);
}

TEST(NewtonEuler, MatchesLagrangeEulerMovingBase) {
  const double worst = worst_ne_le_disagreement(model_with_drives(), true, 4321, 2000);
  std::cout << "[ NE-LE    ] moving base, 2000 states: max |tau_NE - tau_LE| = " << worst << " N m\n";
  RecordProperty("max_ne_le_moving_base_Nm", std::to_string(worst));
  EXPECT_LE(worst, 1e-9);
}

TEST(NewtonEuler, MatchesLagrangeEulerWithOffAxisMassProperties) {
  // Not the default cylinders: COMs off the link axes and full inertia tensors with products, so that
  // terms which vanish by symmetry for the defaults are exercised too.
  LegParameters p;
  p.coms_m = std::array<Eigen::Vector3d, kJointCount>{Eigen::Vector3d(0.2, 0.015, -0.01),
                                                      Eigen::Vector3d(0.01, -0.11, 0.02),
                                                      Eigen::Vector3d(0.03, -0.01, 0.13)};
  Eigen::Matrix3d I;
  I << 0.030, 0.002, -0.001,  //
      0.002, 0.028, 0.0015,   //
      -0.001, 0.0015, 0.004;
  p.inertias_kgm2 = std::array<Eigen::Matrix3d, kJointCount>{I, 0.4 * I, 0.3 * I.transpose()};
  p.viscous_friction_Nms_per_rad = {0.1, 0.1, 0.1};
  p.reflected_inertia_kgm2 = {0.02, 0.02, 0.005};
  const LegModel model = LegModel::build(p);
  const double worst = worst_ne_le_disagreement(model, true, 777, 1000);
  std::cout << "[ NE-LE    ] off-axis COMs, moving base, 1000 states: max |tau_NE - tau_LE| = " << worst
            << " N m\n";
  RecordProperty("max_ne_le_off_axis_Nm", std::to_string(worst));
  EXPECT_LE(worst, 1e-9);
}

}  // namespace
}  // namespace legbench::plant
