// Simbody inverse dynamics against Newton-Euler (torques), Lagrange-Euler (mass matrix) and the D-H
// forward kinematics (frames), over random states with a fixed and a moving, rotating socket; and the
// SimbodyLeg helpers the forward simulation relies on (its own mass matrix and residual) against
// Simbody's calcM and calcResidualForceIgnoringConstraints.

#include <legbench/plant/simbody_inverse_dynamics.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include <legbench/plant/kinematics.h>
#include <legbench/plant/lagrange_euler.h>
#include <legbench/plant/newton_euler.h>
#include <legbench/plant/simbody_leg.h>
#include "tests/plant/random_states.h"
#include "tests/support/allocation_counter.h"

namespace legbench::plant {
namespace {

LegModel default_model() { return LegModel::build(LegParameters{}); }

LegModel model_with_drives() {
  LegParameters p;
  p.viscous_friction_Nms_per_rad = {0.12, 0.08, 0.03};
  p.coulomb_friction_Nm = {0.35, 0.2, 0.05};
  p.reflected_inertia_kgm2 = {0.167, 0.167, 0.041};  // the drives of plant/params/drives.yaml, roughly
  return LegModel::build(p);
}

// Off-default geometry and mass distribution (non-zero d, offset COMs, full inertia tensors), so that
// no term is hidden by a symmetry of the default model.
LegModel model_skewed() {
  LegParameters p;
  p.l1_m = 0.43;
  p.d3_m = 0.27;
  p.thigh_length_m = 0.4;
  p.masses_kg = {1.9, 1.1, 1.5};
  // Physically valid full tensors: cylinders (radius 0.03 m) tilted a little off the link axes.
  auto tilted = [](const Eigen::Matrix3d& i, double a, double b, double c) {
    const Eigen::Matrix3d r = (Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(b, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(c, Eigen::Vector3d::UnitZ()))
                                  .toRotationMatrix();
    return Eigen::Matrix3d(r * i * r.transpose());
  };
  const Eigen::Matrix3d i1 = tilted(cylinder_inertia(1.9, 0.03, 0.43, 0), 0.1, -0.2, 0.15);
  const Eigen::Matrix3d i2 = tilted(cylinder_inertia(1.1, 0.03, 0.27, 1), -0.3, 0.1, 0.2);
  const Eigen::Matrix3d i3 = tilted(cylinder_inertia(1.5, 0.03, 0.27, 2), 0.2, 0.25, -0.1);
  p.coms_m = std::array<Eigen::Vector3d, kJointCount>{Eigen::Vector3d(0.21, 0.012, -0.008),
                                                      Eigen::Vector3d(0.01, -0.12, 0.015),
                                                      Eigen::Vector3d(0.04, -0.01, 0.13)};
  p.inertias_kgm2 = std::array<Eigen::Matrix3d, kJointCount>{i1, i2, i3};
  p.gravity_mps2 = 9.80665;
  return LegModel::build(p);
}

// Largest |Simbody - NE| over n random states.
double max_disagreement_with_newton_euler(const LegModel& model, bool moving_base, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const SimbodyInverseDynamics id(model);
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    const JointState s = random_joint_state(rng);
    const HipState hip = moving_base ? random_hip_state(rng) : HipState{};
    const JointVector ne = newton_euler_torques(model, s.q, s.qd, s.qdd, hip);
    const JointVector sb = id.torques(s.q, s.qd, s.qdd, hip);
    worst = std::max(worst, (ne - sb).cwiseAbs().maxCoeff());
  }
  return worst;
}

TEST(SimbodyInverseDynamics, MatchesNewtonEulerWithAFixedSocket) {
  double worst = 0.0;
  for (const LegModel& m : {default_model(), model_with_drives(), model_skewed()}) {
    worst = std::max(worst, max_disagreement_with_newton_euler(m, false, 2000, 11));
  }
  std::cout << "[ simbody-ne ] fixed socket: max |tau_simbody - tau_ne| = " << worst << " N m\n";
  EXPECT_LE(worst, 1e-9);
}

TEST(SimbodyInverseDynamics, MatchesNewtonEulerWithAMovingSocket) {
  double worst = 0.0;
  for (const LegModel& m : {default_model(), model_with_drives(), model_skewed()}) {
    worst = std::max(worst, max_disagreement_with_newton_euler(m, true, 2000, 12));
  }
  std::cout << "[ simbody-ne ] moving socket: max |tau_simbody - tau_ne| = " << worst << " N m\n";
  EXPECT_LE(worst, 1e-9);
}

TEST(SimbodyInverseDynamics, AllocationsPerCallAreSimbodysTemporaries) {
  // Simbody's calcResidualForceIgnoringConstraints allocates on every call: the sized temporaries A_GB
  // and allFTmp (helper object + data each) and six default-constructed, unused Vector handles
  // (contig_* in the public wrapper, zeroPerMobility/zeroPerBody in calcTreeResidualForces); a SimTK
  // Vector allocates its helper object even when empty. 10 in all; nothing on our side.
  const LegModel model = model_with_drives();
  const SimbodyInverseDynamics id(model);
  const JointVector q(0.5, -0.2, 0.1), qd(1.0, 2.0, -0.5), qdd(10.0, -5.0, 2.0);
  id.torques(q, qd, qdd);
  const test::AllocationWindow window;
  for (int i = 0; i < 100; ++i) id.torques(q, qd, qdd, HipState{});
  std::cout << "[ alloc ] SimbodyInverseDynamics::torques: " << window.count() / 100.0 << " allocations per call\n";
  EXPECT_LE(window.count(), 100u * 10u);
}

TEST(SimbodyInverseDynamics, BaseMassesChangeOnlyTheBaseForces) {
  const LegModel model = model_with_drives();
  const SimbodyInverseDynamics light(model);
  BaseBodies heavy_base;
  heavy_base.load_mass_kg = 60.0;
  heavy_base.thigh_mass_kg = 7.5;
  heavy_base.thigh_com_m = {0.01, -0.18, 0.02};
  heavy_base.thigh_inertia_kgm2 = 0.12;
  const SimbodyInverseDynamics heavy(model, heavy_base);
  std::mt19937_64 rng(13);
  double worst = 0.0;
  for (int i = 0; i < 500; ++i) {
    const JointState s = random_joint_state(rng);
    const HipState hip = random_hip_state(rng);
    const auto f_light = light.generalized_forces(s.q, s.qd, s.qdd, hip);
    const auto f_heavy = heavy.generalized_forces(s.q, s.qd, s.qdd, hip);
    worst = std::max(worst, (f_light.tail<3>() - f_heavy.tail<3>()).cwiseAbs().maxCoeff());
    // The hip's vertical force grows by exactly (M + m_thigh)(g + y_dd) (the point masses' weight and
    // inertia; the thigh COM's rotation adds only to x and phi ... and to y through phi_dd, phi_d).
    const double m = heavy_base.load_mass_kg + heavy_base.thigh_mass_kg;
    const double c = std::cos(hip.thigh_rad), sn = std::sin(hip.thigh_rad);
    const Eigen::Vector2d r(c * heavy_base.thigh_com_m.x() - sn * heavy_base.thigh_com_m.y(),
                            sn * heavy_base.thigh_com_m.x() + c * heavy_base.thigh_com_m.y());
    // acceleration of the thigh COM: a_hip + phi_dd (z x r) - phi_d^2 r
    const double a_thigh_y = hip.acceleration_mps2.y() + hip.thigh_radps2 * r.x() - hip.thigh_radps * hip.thigh_radps * r.y();
    const double expected = heavy_base.load_mass_kg * (model.parameters.gravity_mps2 + hip.acceleration_mps2.y()) +
                            heavy_base.thigh_mass_kg * (model.parameters.gravity_mps2 + a_thigh_y);
    EXPECT_NEAR(f_heavy[SimbodyLeg::kHipY] - f_light[SimbodyLeg::kHipY], expected, 1e-9 * m * 50.0);
  }
  EXPECT_LE(worst, 1e-12);
}

TEST(SimbodyInverseDynamics, HangingLegNeedsItsWeightAtTheHip) {
  const LegModel model = default_model();
  const SimbodyInverseDynamics id(model);
  const auto f = id.generalized_forces(JointVector::Zero(), JointVector::Zero(), JointVector::Zero());
  EXPECT_NEAR(f[SimbodyLeg::kHipY], model.leg_mass_kg() * model.parameters.gravity_mps2, 1e-12);
  EXPECT_NEAR(f[SimbodyLeg::kHipX], 0.0, 1e-12);
  // The yoke's and the foot's COMs lie d3/2 anterior of the ankle (y2 = -X, z3 = +X at zero angles):
  // their weight loads the knee and the ankle (pf) alike.
  const double foot_moment = (model.links[1].mass_kg + model.links[2].mass_kg) * model.parameters.gravity_mps2 *
                             model.parameters.d3_m / 2.0;
  EXPECT_NEAR(std::abs(f[SimbodyLeg::kFirstJoint]), foot_moment, 1e-12);
  EXPECT_NEAR(std::abs(f[SimbodyLeg::kFirstJoint + 1]), foot_moment, 1e-12);
  EXPECT_NEAR(f[SimbodyLeg::kFirstJoint + 2], 0.0, 1e-12);
}

TEST(SimbodyInverseDynamics, MassMatrixMatchesLagrangeEuler) {
  std::mt19937_64 rng(14);
  double worst = 0.0, worst_asymmetry = 0.0;
  for (const LegModel& model : {default_model(), model_with_drives(), model_skewed()}) {
    const SimbodyInverseDynamics id(model);
    for (int i = 0; i < 300; ++i) {
      const JointVector q = random_joint_state(rng).q;
      const Eigen::Matrix3d d_sb = id.mass_matrix(q);
      const Eigen::Matrix3d d_le = mass_matrix(model, q);
      worst = std::max(worst, (d_sb - d_le).cwiseAbs().maxCoeff());
      worst_asymmetry = std::max(worst_asymmetry, (d_sb - d_sb.transpose()).cwiseAbs().maxCoeff());
      EXPECT_EQ(d_sb.llt().info(), Eigen::Success);
    }
  }
  std::cout << "[ simbody-le ] max |D_simbody - D_le| = " << worst << ", asymmetry " << worst_asymmetry << "\n";
  EXPECT_LE(worst, 1e-12);
  EXPECT_LE(worst_asymmetry, 1e-15);
}

TEST(SimbodyInverseDynamics, FramesMatchDenavitHartenbergKinematics) {
  std::mt19937_64 rng(15);
  for (const LegModel& model : {default_model(), model_skewed()}) {
    const SimbodyInverseDynamics id(model);
    double worst_origin = 0.0, worst_axes = 0.0, worst_sphere = 0.0;
    for (int i = 0; i < 300; ++i) {
      const JointVector q = random_joint_state(rng).q;
      const HipPose hip = random_hip_state(rng).pose();
      const LegFrames dh = forward_kinematics(model, q, hip);
      const auto sb = id.frames(q, hip);
      for (int f = 0; f < 5; ++f) {
        worst_origin = std::max(worst_origin, (dh.world_from[f].translation() - sb[f].translation()).norm());
        worst_axes = std::max(worst_axes, (dh.world_from[f].linear() - sb[f].linear()).cwiseAbs().maxCoeff());
      }
      const auto spheres = id.contact_sphere_centers(q, hip);
      const ContactParameters& c = model.parameters.contact;
      worst_sphere = std::max({worst_sphere, (dh.world_from[3] * c.heel_center_frame3_m - spheres[0]).norm(),
                               (dh.world_from[3] * c.toe_center_frame3_m - spheres[1]).norm()});
    }
    EXPECT_LE(worst_origin, 1e-14);
    EXPECT_LE(worst_axes, 1e-14);
    EXPECT_LE(worst_sphere, 1e-14);
  }
}

TEST(SimbodyInverseDynamics, ToeAtZeroAnglesIsWhereThePaperPutsIt) {
  const LegModel model = default_model();
  const SimbodyInverseDynamics id(model);
  const auto f = id.frames(JointVector::Zero());
  // Hip at the origin, thigh vertical: knee 0.42 m below, ankle 0.87 m below, toe 0.25 m anterior.
  EXPECT_NEAR((f[0].translation() - Eigen::Vector3d(0, -0.42, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((f[2].translation() - Eigen::Vector3d(0, -0.87, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((f[4].translation() - Eigen::Vector3d(0.25, -0.87, 0)).norm(), 0.0, 1e-15);
  const auto spheres = id.contact_sphere_centers(JointVector::Zero());
  EXPECT_NEAR((spheres[0] - Eigen::Vector3d(-0.05, -0.94, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((spheres[1] - Eigen::Vector3d(0.20, -0.94, 0)).norm(), 0.0, 1e-15);
}

// ---------------------------------------------------------------------------------------------------
// SimbodyLeg's own operators, used by LegSimulation.

void set_random_state(const SimbodyLeg& leg, SimTK::State& s, std::mt19937_64& rng) {
  const JointState j = random_joint_state(rng);
  const HipState h = random_hip_state(rng);
  leg.set_base(s, h.position_m.x(), h.position_m.y(), h.thigh_rad, h.velocity_mps.x(), h.velocity_mps.y(),
               h.thigh_radps);
  leg.set_joints(s, j.q, j.qd);
}

TEST(SimbodyLeg, OwnMassMatrixMatchesCalcM) {
  BaseBodies base;
  base.load_mass_kg = 60.0;
  for (const LegModel& model : {default_model(), model_skewed()}) {
    SimbodyLeg leg(model, BaseMotion::free, base, nullptr, false);
    SimTK::State& s = leg.state();
    std::mt19937_64 rng(16);
    SimTK::Matrix m_sb;
    double worst = 0.0;
    for (int i = 0; i < 300; ++i) {
      set_random_state(leg, s, rng);
      leg.system().realize(s, SimTK::Stage::Position);
      leg.matter().calcM(s, m_sb);
      const Eigen::Matrix4d m_own = leg.slider_and_joint_mass_matrix(s);
      const std::array<int, 4> idx{SimbodyLeg::kHipY, SimbodyLeg::kFirstJoint, SimbodyLeg::kFirstJoint + 1,
                                   SimbodyLeg::kFirstJoint + 2};
      for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(m_own(r, c) - m_sb(idx[r], idx[c])));
      }
    }
    EXPECT_LE(worst, 1e-12);
  }
}

TEST(SimbodyLeg, FreeResidualMatchesSimbodysResidual) {
  BaseBodies base;
  base.load_mass_kg = 60.0;
  const LegModel model = model_skewed();
  SimbodyLeg leg(model, BaseMotion::free, base, nullptr, true);
  LegForceInputs& in = leg.force_inputs();
  in.joint_friction = true;
  in.contact = true;  // the spheres touch the ground in some of the random poses
  in.ground = GroundPlane{0.45, 0.3};
  SimTK::State& s = leg.state();
  std::mt19937_64 rng(17);
  SimTK::Vector known_udot(SimbodyLeg::kMobilities, 0.0), residual;
  double worst = 0.0;
  int touching = 0;
  for (int i = 0; i < 500; ++i) {
    set_random_state(leg, s, rng);
    in.joint_torque_Nm = {uniform(rng, -50, 50), uniform(rng, -30, 30), uniform(rng, -5, 5)};
    const Eigen::Vector3d base_udot(uniform(rng, -30, 30), uniform(rng, -10, 10), uniform(rng, -10, 10));
    leg.system().realize(s, SimTK::Stage::Dynamics);
    touching += leg.force_outputs().heel.in_contact || leg.force_outputs().toe.in_contact;
    known_udot = 0.0;
    known_udot[SimbodyLeg::kThigh] = base_udot[0];
    known_udot[SimbodyLeg::kHipX] = base_udot[1];
    known_udot[SimbodyLeg::kHipY] = base_udot[2];
    leg.matter().calcResidualForceIgnoringConstraints(s, leg.system().getMobilityForces(s, SimTK::Stage::Dynamics),
                                                      leg.system().getRigidBodyForces(s, SimTK::Stage::Dynamics),
                                                      known_udot, residual);
    const Eigen::Vector4d own = leg.free_residual(s, base_udot);
    const Eigen::Vector4d simbody(residual[SimbodyLeg::kHipY], residual[SimbodyLeg::kFirstJoint],
                                  residual[SimbodyLeg::kFirstJoint + 1], residual[SimbodyLeg::kFirstJoint + 2]);
    // Relative to the size of the forces (deep random penetrations make contact forces of ~1e5 N).
    worst = std::max(worst, (own - simbody).cwiseAbs().maxCoeff() / std::max(1.0, simbody.cwiseAbs().maxCoeff()));
  }
  EXPECT_GT(touching, 20);
  EXPECT_LE(worst, 1e-14);
}

}  // namespace
}  // namespace legbench::plant
