// Lagrange-Euler: the dual numbers it rests on, the mass matrix (symmetric, positive definite, the
// response to unit accelerations), each term of the decomposition against Newton-Euler, and energy
// conservation of the free leg integrated with the Lagrange-Euler equations.

#include <legbench/plant/lagrange_euler.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <legbench/plant/dual_number.h>
#include <legbench/plant/joint_friction.h>
#include <legbench/plant/kinematics.h>
#include <legbench/plant/newton_euler.h>
#include "tests/plant/random_states.h"

namespace legbench::plant {
namespace {

constexpr double kPi = std::numbers::pi;

LegParameters parameters_with_drives() {
  LegParameters p;
  p.viscous_friction_Nms_per_rad = {0.12, 0.08, 0.03};
  p.coulomb_friction_Nm = {0.35, 0.2, 0.05};
  p.reflected_inertia_kgm2 = {0.021, 0.017, 0.004};
  return p;
}

double max_abs(const JointVector& v) { return v.cwiseAbs().maxCoeff(); }

JointVector random_posture(std::mt19937_64& rng) {
  return {uniform(rng, -kPi, kPi), uniform(rng, -kPi, kPi), uniform(rng, -kPi, kPi)};
}

JointVector random_velocity(std::mt19937_64& rng) {
  return {uniform(rng, -7.0, 7.0), uniform(rng, -5.0, 5.0), uniform(rng, -2.0, 2.0)};
}

// ---- Dual numbers -----------------------------------------------------------------------------------

TEST(LagrangeEulerDualNumber, DerivativesOfElementaryFunctionsAreExact) {
  using D2 = Dual<2>;
  const double x = 0.7, y = -1.3;
  const D2 X = D2::variable(x, 0);
  const D2 Y = D2::variable(y, 1);
  // f = sin(x) y + x / (1 + y^2) + sqrt(x) exp(y) - cos(x y) + tanh(y) - 3
  const D2 f = sin(X) * Y + X / (1.0 + Y * Y) + sqrt(X) * exp(Y) - cos(X * Y) + tanh(Y) - 3.0;
  const double fx = std::cos(x) * y + 1.0 / (1.0 + y * y) + 0.5 / std::sqrt(x) * std::exp(y) + std::sin(x * y) * y;
  const double fy = std::sin(x) - 2.0 * x * y / ((1.0 + y * y) * (1.0 + y * y)) + std::sqrt(x) * std::exp(y) +
                    std::sin(x * y) * x + 1.0 - std::tanh(y) * std::tanh(y);
  EXPECT_NEAR(f.v, std::sin(x) * y + x / (1.0 + y * y) + std::sqrt(x) * std::exp(y) - std::cos(x * y) +
                       std::tanh(y) - 3.0,
              1e-15);
  EXPECT_NEAR(f.d[0], fx, 1e-14);
  EXPECT_NEAR(f.d[1], fy, 1e-14);
}

TEST(LagrangeEulerDualNumber, WorksAsAnEigenScalar) {
  // d/dt of R(t) v for R = rotation about z by t: R'(t) v = Z x (R v).
  using D1 = Dual<1>;
  const double t = 0.4;
  const D1 T = D1::variable(t, 0);
  Eigen::Matrix<D1, 3, 3> R;
  R << cos(T), -sin(T), D1(0.0),  //
      sin(T), cos(T), D1(0.0),    //
      D1(0.0), D1(0.0), D1(1.0);
  const Eigen::Vector3d v(0.3, -0.8, 0.5);
  const Eigen::Matrix<D1, 3, 1> Rv = R * v.cast<D1>();
  const Eigen::Vector3d expected = Eigen::Vector3d::UnitZ().cross(Eigen::AngleAxisd(t, Eigen::Vector3d::UnitZ()) * v);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(Rv[i].d[0], expected[i], 1e-15);
  EXPECT_NEAR((Rv.dot(Rv)).d[0], 0.0, 1e-15);  // |R v| is constant
}

// ---- Mass matrix ------------------------------------------------------------------------------------

TEST(LagrangeEuler, MassMatrixIsSymmetricAndPositiveDefinite) {
  for (const LegParameters& p : {LegParameters{}, parameters_with_drives()}) {
    const LegModel model = LegModel::build(p);
    std::mt19937_64 rng(2024);
    double smallest_eigenvalue = 1e300;
    for (int n = 0; n < 2000; ++n) {
      const Eigen::Matrix3d D = mass_matrix(model, random_posture(rng));
      ASSERT_LE((D - D.transpose()).cwiseAbs().maxCoeff(), 1e-15);
      ASSERT_EQ(Eigen::LLT<Eigen::Matrix3d>(D).info(), Eigen::Success);
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(D);
      smallest_eigenvalue = std::min(smallest_eigenvalue, eigen.eigenvalues().minCoeff());
    }
    // At least the foot's own inertia about its long axis, m3 r^2 / 2, is never coupled away entirely.
    EXPECT_GT(smallest_eigenvalue, 1e-5);
    RecordProperty("smallest_eigenvalue_kgm2", std::to_string(smallest_eigenvalue));
  }
}

TEST(LagrangeEuler, MassMatrixAtZeroByHand) {
  // Planar part at q = 0 (see NewtonEuler.KneeAccelerationFromRestAtZero for D11, D21):
  //   D22 = I2 + I3 + (m2 + m3) (d3/2)^2,  D33 = m3 r^2 / 2 (foot spinning about its own axis),
  //   D13 = D23 = 0.  Reflected inertia adds to the diagonal.
  const LegModel model = LegModel::build(parameters_with_drives());
  const double r = 0.02, l1 = 0.45, d3 = 0.25, m1 = 1.74, m2 = 1.34, m3 = 1.34;
  const double I1 = m1 * (3 * r * r + l1 * l1) / 12.0;
  const double I2 = m2 * (3 * r * r + d3 * d3) / 12.0;
  const double I3 = m3 * (3 * r * r + d3 * d3) / 12.0;
  Eigen::Matrix3d expected;
  const double D11 = I1 + I2 + I3 + m1 * l1 * l1 / 4.0 + (m2 + m3) * (l1 * l1 + d3 * d3 / 4.0);
  const double D21 = I2 + I3 + (m2 + m3) * d3 * d3 / 4.0;
  expected << D11 + 0.021, D21, 0.0,  //
      D21, D21 + 0.017, 0.0,          //
      0.0, 0.0, m3 * r * r / 2.0 + 0.004;
  EXPECT_LT((mass_matrix(model, JointVector::Zero()) - expected).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(LagrangeEuler, MassMatrixColumnsAreNewtonEulerUnitAccelerations) {
  LegParameters p = parameters_with_drives();
  p.gravity_mps2 = 0.0;
  p.viscous_friction_Nms_per_rad.setZero();
  p.coulomb_friction_Nm.setZero();
  const LegModel model = LegModel::build(p);
  std::mt19937_64 rng(31);
  for (int n = 0; n < 300; ++n) {
    const JointVector q = random_posture(rng);
    const Eigen::Matrix3d D = mass_matrix(model, q);
    for (int j = 0; j < kJointCount; ++j) {
      const JointVector column = newton_euler_torques(model, q, JointVector::Zero(), JointVector::Unit(j));
      ASSERT_LT(max_abs(D.col(j) - column), 1e-14);
    }
  }
}

TEST(LagrangeEuler, TermsDoNotDependOnWhereTheHipIs) {
  const LegModel model = LegModel::build(parameters_with_drives());
  std::mt19937_64 rng(8);
  for (int n = 0; n < 100; ++n) {
    const JointVector q = random_posture(rng);
    HipState hip = random_hip_state(rng);
    const LagrangeEulerTerms a = lagrange_euler_terms(model, q, JointVector::Zero(), hip);
    EXPECT_LT((a.D - mass_matrix(model, q)).cwiseAbs().maxCoeff(), 1e-15);  // D is thigh-independent
    hip.position_m += Eigen::Vector2d(3.0, -2.0);
    const LagrangeEulerTerms b = lagrange_euler_terms(model, q, JointVector::Zero(), hip);
    EXPECT_LT(max_abs(a.H - b.H), 1e-13);
    EXPECT_LT(max_abs(a.C - b.C), 1e-13);
  }
}

// ---- Each term against Newton-Euler ------------------------------------------------------------------

TEST(LagrangeEuler, GravityTermIsNewtonEulerStatics) {
  const LegModel model = LegModel::build(LegParameters{});
  std::mt19937_64 rng(41);
  for (int n = 0; n < 500; ++n) {
    const JointVector q = random_posture(rng);
    HipState hip;
    hip.position_m = {uniform(rng, -1.0, 1.0), uniform(rng, -1.0, 1.0)};
    hip.thigh_rad = uniform(rng, -kPi, kPi);
    const LagrangeEulerTerms t = lagrange_euler_terms(model, q, JointVector::Zero(), hip);
    const JointVector ne = newton_euler_torques(model, q, JointVector::Zero(), JointVector::Zero(), hip);
    ASSERT_LT(max_abs(t.H - ne), 1e-12);
    EXPECT_LT(max_abs(t.C), 1e-15);
    EXPECT_LT(max_abs(t.base), 1e-15);
  }
  // Knee at 90 deg, thigh vertical: g (m1 l1/2 + (m2 + m3) l1), derived in newton_euler_test.cpp.
  const LagrangeEulerTerms t = lagrange_euler_terms(model, JointVector(kPi / 2.0, 0.0, 0.0), JointVector::Zero());
  EXPECT_NEAR(t.H[0], 15.671475, 1e-9);
}

TEST(LagrangeEuler, VelocityTermIsNewtonEulerWithoutGravityOrAcceleration) {
  // NE with g = 0, qdd = 0 and a hip that moves at constant (translational) velocity while the thigh
  // turns at constant rate gives the velocity terms C alone, base-rotation terms included.
  LegParameters p;
  p.gravity_mps2 = 0.0;
  const LegModel model = LegModel::build(p);
  std::mt19937_64 rng(43);
  double largest = 0.0;
  for (int n = 0; n < 1000; ++n) {
    const JointVector q = random_posture(rng);
    const JointVector qd = random_velocity(rng);
    HipState hip = random_hip_state(rng);
    hip.acceleration_mps2.setZero();
    hip.thigh_radps2 = 0.0;
    const LagrangeEulerTerms t = lagrange_euler_terms(model, q, qd, hip);
    const JointVector ne = newton_euler_torques(model, q, qd, JointVector::Zero(), hip);
    ASSERT_LT(max_abs(t.C - ne), 1e-11);
    EXPECT_LT(max_abs(t.base), 1e-15);
    largest = std::max(largest, max_abs(t.C));
  }
  EXPECT_GT(largest, 1.0);  // the comparison is not between zeros
}

TEST(LagrangeEuler, BaseTermIsNewtonEulerForBaseAccelerationAlone) {
  LegParameters p;
  p.gravity_mps2 = 0.0;
  const LegModel model = LegModel::build(p);
  std::mt19937_64 rng(47);
  for (int n = 0; n < 500; ++n) {
    const JointVector q = random_posture(rng);
    HipState hip = random_hip_state(rng);
    hip.velocity_mps.setZero();
    hip.thigh_radps = 0.0;
    const LagrangeEulerTerms t = lagrange_euler_terms(model, q, JointVector::Zero(), hip);
    const JointVector ne = newton_euler_torques(model, q, JointVector::Zero(), JointVector::Zero(), hip);
    ASSERT_LT(max_abs(t.base - ne), 1e-12);
    EXPECT_LT(max_abs(t.C), 1e-15);
  }
}

TEST(LagrangeEuler, FrictionTermIsTheSharedFrictionModel) {
  const LegModel model = LegModel::build(parameters_with_drives());
  const JointVector qd(1.5, -0.003, 0.2);
  const LagrangeEulerTerms t = lagrange_euler_terms(model, JointVector(0.3, 0.1, 0.0), qd);
  EXPECT_NEAR(t.B[0], 0.12 * 1.5 + 0.35 * std::tanh(150.0), 1e-15);
  EXPECT_NEAR(t.B[1], 0.08 * -0.003 + 0.2 * std::tanh(-0.3), 1e-15);
  EXPECT_NEAR(t.B[2], 0.03 * 0.2 + 0.05 * std::tanh(20.0), 1e-15);
}

TEST(LagrangeEuler, TorquesAreTheSumOfTheTerms) {
  const LegModel model = LegModel::build(parameters_with_drives());
  std::mt19937_64 rng(53);
  for (int n = 0; n < 100; ++n) {
    const JointVector q = random_posture(rng), qd = random_velocity(rng);
    const JointVector qdd(uniform(rng, -50, 50), uniform(rng, -50, 50), uniform(rng, -50, 50));
    const HipState hip = random_hip_state(rng);
    const LagrangeEulerTerms t = lagrange_euler_terms(model, q, qd, hip);
    EXPECT_LT(max_abs(lagrange_euler_torques(model, q, qd, qdd, hip) - (t.D * qdd + t.C + t.H + t.B + t.base)),
              1e-12);
  }
}

// ---- Energy: the free leg on a fixed socket conserves kinetic + potential energy ------------------------
// Integrating qdd = D^-1 (-C - H) with RK4 must keep E = 1/2 qd^T D qd + sum m g y_C constant. The
// potential is computed from forward kinematics (not from LE), and the test fails if C misses or
// doubles any Christoffel term (power qd . C = 1/2 qd^T Ddot qd is what makes E constant).

struct FreeLegState {
  JointVector q, qd;
};

JointVector free_acceleration(const LegModel& model, const FreeLegState& s) {
  const LagrangeEulerTerms t = lagrange_euler_terms(model, s.q, s.qd);
  return t.D.llt().solve(-t.C - t.H);
}

double total_energy(const LegModel& model, const FreeLegState& s) {
  const LegFrames frames = forward_kinematics(model, s.q);
  double potential = 0.0;
  for (int i = 0; i < kJointCount; ++i) {
    const Eigen::Vector3d com = frames.world_from[i + 1] * model.links[i].com_m;
    potential += model.links[i].mass_kg * model.parameters.gravity_mps2 * com.y();
  }
  return 0.5 * s.qd.dot(mass_matrix(model, s.q) * s.qd) + potential;
}

TEST(LagrangeEuler, FreeLegConservesEnergy) {
  LegParameters p;
  p.reflected_inertia_kgm2 = {0.021, 0.017, 0.004};  // rotor kinetic energy is part of 1/2 qd^T D qd
  const LegModel model = LegModel::build(p);
  FreeLegState s{JointVector(1.2, -0.6, 0.7), JointVector(2.0, -3.0, 4.0)};
  const double e0 = total_energy(model, s);
  const double dt = 1e-4;
  double worst_drift = 0.0;
  for (int step = 0; step < 5000; ++step) {  // 0.5 s
    const FreeLegState s1 = s;
    const JointVector a1 = free_acceleration(model, s1);
    const FreeLegState s2{s.q + 0.5 * dt * s1.qd, s.qd + 0.5 * dt * a1};
    const JointVector a2 = free_acceleration(model, s2);
    const FreeLegState s3{s.q + 0.5 * dt * s2.qd, s.qd + 0.5 * dt * a2};
    const JointVector a3 = free_acceleration(model, s3);
    const FreeLegState s4{s.q + dt * s3.qd, s.qd + dt * a3};
    const JointVector a4 = free_acceleration(model, s4);
    s.q += dt / 6.0 * (s1.qd + 2.0 * s2.qd + 2.0 * s3.qd + s4.qd);
    s.qd += dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    worst_drift = std::max(worst_drift, std::abs(total_energy(model, s) - e0));
  }
  std::cout << "[ energy   ] E0 = " << e0 << " J, worst drift over 0.5 s = " << worst_drift << " J\n";
  RecordProperty("energy_drift_J", std::to_string(worst_drift));
  EXPECT_LT(worst_drift, 1e-9);
  // The motion is not trivial: the leg swung through a real range.
  EXPECT_GT((s.q - JointVector(1.2, -0.6, 0.7)).norm(), 0.3);
}

}  // namespace
}  // namespace legbench::plant
