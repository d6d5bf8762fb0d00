// The forward-dynamics plant: its accelerations invert Newton-Euler (prescribed and loaded hip, with
// friction and armature, both solvers), free fall, energy conservation, exact hip prescription,
// substeps, the first-same-as-last torque correction, and zero heap allocation per step.

#include <legbench/plant/leg_simulation.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include <legbench/plant/newton_euler.h>
#include <legbench/plant/simbody_inverse_dynamics.h>
#include <legbench/plant/simbody_leg.h>
#include "tests/plant/random_states.h"
#include "tests/support/allocation_counter.h"

namespace legbench::plant {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

LegModel default_model() { return LegModel::build(LegParameters{}); }

LegModel model_with_drives() {
  LegParameters p;
  p.viscous_friction_Nms_per_rad = {0.12, 0.08, 0.03};
  p.coulomb_friction_Nm = {0.35, 0.2, 0.05};
  p.reflected_inertia_kgm2 = {0.167, 0.167, 0.041};
  return LegModel::build(p);
}

// The same hip state (and weight fraction) at every time; change it between reset()s.
class ConstantHip final : public HipMotionSource {
 public:
  HipState at(double) const override { return state; }
  double weight_fraction(double) const override { return w; }
  HipState state;
  double w = 1.0;
};

// A hip-motion robot waving the socket: x, y, phi sinusoids with exact derivatives.
class SwingingHip final : public HipMotionSource {
 public:
  HipState at(double t) const override {
    HipState h;
    const double w1 = 2 * std::numbers::pi / 1.1, w2 = 2 * std::numbers::pi / 0.7, w3 = 2 * std::numbers::pi / 0.9;
    h.position_m = {0.1 + 0.05 * std::sin(w1 * t), 0.02 * std::sin(w2 * t)};
    h.velocity_mps = {0.05 * w1 * std::cos(w1 * t), 0.02 * w2 * std::cos(w2 * t)};
    h.acceleration_mps2 = {-0.05 * w1 * w1 * std::sin(w1 * t), -0.02 * w2 * w2 * std::sin(w2 * t)};
    h.thigh_rad = 0.4 * std::sin(w3 * t);
    h.thigh_radps = 0.4 * w3 * std::cos(w3 * t);
    h.thigh_radps2 = -0.4 * w3 * w3 * std::sin(w3 * t);
    return h;
  }
};

const ForwardSolver kSolvers[] = {ForwardSolver::composite, ForwardSolver::articulated};
const char* name(ForwardSolver s) { return s == ForwardSolver::composite ? "composite" : "articulated"; }

TEST(LegSimulation, AccelerationsInvertNewtonEulerWithAPrescribedHip) {
  double worst = 0.0;
  for (const LegModel& model : {default_model(), model_with_drives()}) {
    for (ForwardSolver solver : kSolvers) {
      for (bool moving : {false, true}) {
        ConstantHip hip;
        SimulationOptions o;
        o.solver = solver;
        LegSimulation sim(model, o, hip);
        std::mt19937_64 rng(21);
        double w = 0.0;
        for (int i = 0; i < 300; ++i) {
          const JointState s = random_joint_state(rng);
          hip.state = moving ? random_hip_state(rng) : HipState{};
          sim.reset(s.q, s.qd, 0.25);
          const JointVector tau = newton_euler_torques(model, s.q, s.qd, s.qdd, hip.state);
          double ydd = 0.0;
          const JointVector qdd = sim.accelerations(tau, &ydd);
          w = std::max(w, (qdd - s.qdd).cwiseAbs().maxCoeff());
          EXPECT_EQ(ydd, hip.state.acceleration_mps2.y());
        }
        std::cout << "[ fd-id ] prescribed hip, " << name(solver) << (moving ? ", moving" : ", fixed")
                  << " socket: max |qdd - qdd_cmd| = " << w << " rad/s^2\n";
        worst = std::max(worst, w);
      }
    }
  }
  EXPECT_LE(worst, 1e-9);
}

TEST(LegSimulation, AccelerationsInvertNewtonEulerWithALoadedHip) {
  // y is free: its acceleration is the one at which the hip's vertical residual (Simbody ID with the
  // load mass on the base) equals the axis force F = (1 - w)(M g + k (y_m - y) + c (yd_m - yd)).
  const double load = 45.0;
  double worst_q = 0.0, worst_y = 0.0;
  for (const LegModel& model : {default_model(), model_with_drives()}) {
    BaseBodies base;
    base.load_mass_kg = load;
    const SimbodyInverseDynamics id(model, base);
    for (ForwardSolver solver : kSolvers) {
      ConstantHip hip;
      SimulationOptions o;
      o.solver = solver;
      o.hip_mode = HipMode::loaded;
      o.load_mass_kg = load;
      LegSimulation sim(model, o, hip);
      std::mt19937_64 rng(22);
      for (int i = 0; i < 300; ++i) {
        const JointState s = random_joint_state(rng);
        hip.state = random_hip_state(rng);
        hip.w = i % 3 == 0 ? 1.0 : uniform(rng, 0.0, 1.0);
        const double y0 = hip.state.position_m.y() + uniform(rng, -0.02, 0.02);
        sim.reset(s.q, s.qd, 0.5, y0);
        const double axis = (1.0 - hip.w) * (load * model.parameters.gravity_mps2 +
                                             o.axis_stiffness_N_per_m * (hip.state.position_m.y() - y0));
        HipState h = hip.state;
        h.position_m.y() = y0;
        h.acceleration_mps2.y() = 0.0;
        const double r0 = id.generalized_forces(s.q, s.qd, s.qdd, h)[SimbodyLeg::kHipY];
        h.acceleration_mps2.y() = 1.0;
        const double r1 = id.generalized_forces(s.q, s.qd, s.qdd, h)[SimbodyLeg::kHipY];
        h.acceleration_mps2.y() = (axis - r0) / (r1 - r0);
        const JointVector tau = newton_euler_torques(model, s.q, s.qd, s.qdd, h);
        double ydd = 0.0;
        const JointVector qdd = sim.accelerations(tau, &ydd);
        worst_q = std::max(worst_q, (qdd - s.qdd).cwiseAbs().maxCoeff());
        worst_y = std::max(worst_y, std::abs(ydd - h.acceleration_mps2.y()));
      }
    }
  }
  std::cout << "[ fd-id ] loaded hip: max |qdd - qdd_cmd| = " << worst_q << " rad/s^2, max |ydd - ydd_id| = "
            << worst_y << " m/s^2\n";
  EXPECT_LE(worst_q, 1e-9);
  EXPECT_LE(worst_y, 1e-9);
}

TEST(LegSimulation, LoadedLegAtRestFallsFreely) {
  for (ForwardSolver solver : kSolvers) {
    const LegModel model = model_with_drives();
    ConstantHip hip;
    hip.state.position_m = {0.2, 0.9};
    hip.state.thigh_rad = 0.3;
    SimulationOptions o;
    o.solver = solver;
    o.hip_mode = HipMode::loaded;
    o.load_mass_kg = 60.0;
    LegSimulation sim(model, o, hip);
    sim.reset(JointVector(0.5, -0.2, 0.1), JointVector::Zero(), 0.0);
    double ydd = 0.0;
    const JointVector qdd = sim.accelerations(JointVector::Zero(), &ydd);
    EXPECT_NEAR(ydd, -model.parameters.gravity_mps2, 1e-12) << name(solver);
    EXPECT_LE(qdd.cwiseAbs().maxCoeff(), 1e-12) << name(solver);
    for (int i = 0; i < 100; ++i) sim.step(JointVector::Zero());
    EXPECT_NEAR(sim.state().hip.position_m.y(), 0.9 - 0.5 * model.parameters.gravity_mps2 * 0.01, 1e-12);
    EXPECT_LE((sim.state().q - JointVector(0.5, -0.2, 0.1)).norm(), 1e-12);
  }
}

TEST(LegSimulation, EnergyIsConservedInFreeSwing) {
  const LegModel model = default_model();  // no friction, no armature
  const FixedHip hip;
  for (ForwardSolver solver : kSolvers) {
    SimulationOptions o;
    o.dt_s = 1e-4;
    o.solver = solver;
    LegSimulation sim(model, o, hip);
    const double rest = sim.state().potential_J;  // q = 0: hanging straight, the minimum
    sim.reset(JointVector(70 * kDeg, -25 * kDeg, 15 * kDeg), JointVector(-2.0, 3.0, 1.5));
    const double e0 = sim.state().energy_J;
    double drift = 0.0;
    for (int i = 0; i < 20000; ++i) drift = std::max(drift, std::abs(sim.step(JointVector::Zero()).energy_J - e0));
    const double relative = drift / (e0 - rest);
    std::cout << "[ energy ] " << name(solver) << ": swing energy " << e0 - rest << " J, max drift " << drift
              << " J over 2 s at dt = 0.1 ms (relative " << relative << ")\n";
    EXPECT_LE(relative, 1e-6);
    EXPECT_NEAR(sim.state().t_s, 2.0, 1e-12);
  }
  // At the plant's 1 ms step RK4 still holds the swing energy to a few parts per million.
  SimulationOptions o;
  LegSimulation sim(model, o, hip);
  const double rest = sim.state().potential_J;
  sim.reset(JointVector(70 * kDeg, -25 * kDeg, 15 * kDeg), JointVector(-2.0, 3.0, 1.5));
  const double e0 = sim.state().energy_J;
  double drift = 0.0;
  for (int i = 0; i < 2000; ++i) drift = std::max(drift, std::abs(sim.step(JointVector::Zero()).energy_J - e0));
  std::cout << "[ energy ] 1 ms: relative drift " << drift / (e0 - rest) << "\n";
  EXPECT_LE(drift / (e0 - rest), 1e-4);
}

TEST(LegSimulation, EnergyOfTheFallingLoadedLegIsConserved) {
  const LegModel model = default_model();
  ConstantHip hip;  // w = 1: the axis lets go; x and phi still
  SimulationOptions o;
  o.dt_s = 1e-4;
  o.hip_mode = HipMode::loaded;
  o.load_mass_kg = 20.0;
  LegSimulation sim(model, o, hip);
  sim.reset(JointVector(0.6, -0.3, 0.2), JointVector(1.0, -2.0, 0.5), 0.0, 0.0);
  const double e0 = sim.state().energy_J;
  double drift = 0.0;
  for (int i = 0; i < 5000; ++i) drift = std::max(drift, std::abs(sim.step(JointVector::Zero()).energy_J - e0));
  // 0.5 s of fall: 1.2 m, 120 J exchanged between potential and kinetic energy.
  EXPECT_LE(drift, 1e-6 * std::abs(sim.state().kinetic_J));
}

TEST(LegSimulation, PrescribedHipFollowsTheSourceExactly) {
  const LegModel model = default_model();
  const SwingingHip hip;
  LegSimulation sim(model, SimulationOptions{}, hip);
  sim.reset(JointVector(0.3, 0.1, 0.0), JointVector::Zero());
  for (int i = 0; i < 500; ++i) {
    const PlantState& s = sim.step(JointVector(1.0, -0.5, 0.05));
    const HipState h = hip.at(s.t_s);
    EXPECT_EQ(s.hip.position_m, h.position_m);
    EXPECT_EQ(s.hip.velocity_mps, h.velocity_mps);
    EXPECT_EQ(s.hip.acceleration_mps2, h.acceleration_mps2);
    EXPECT_EQ(s.hip.thigh_rad, h.thigh_rad);
    EXPECT_EQ(s.hip.thigh_radps, h.thigh_radps);
  }
  EXPECT_NEAR(sim.state().t_s, 0.5, 1e-12);
}

TEST(LegSimulation, SolversAgreeAlongATrajectory) {
  const LegModel model = model_with_drives();
  const SwingingHip hip;
  SimulationOptions a, b;
  a.solver = ForwardSolver::composite;
  b.solver = ForwardSolver::articulated;
  LegSimulation sa(model, a, hip), sb(model, b, hip);
  const JointVector q0(0.4, -0.2, 0.1), qd0(1.0, 0.0, -0.5);
  sa.reset(q0, qd0);
  sb.reset(q0, qd0);
  double worst = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const JointVector tau(5.0 * std::sin(i * 0.01), 2.0 * std::cos(i * 0.013), 0.1);
    worst = std::max(worst, (sa.step(tau).q - sb.step(tau).q).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst, 1e-10);
}

TEST(LegSimulation, ReportedAccelerationAndTheTorqueCorrection) {
  // PlantState::qdd is the acceleration of the reported state under the applied torque, and a change
  // of torque changes it by D^-1 dtau (what the first RK4 stage of the next step relies on).
  const LegModel model = model_with_drives();
  const SwingingHip hip;
  LegSimulation sim(model, SimulationOptions{}, hip);
  const SimbodyInverseDynamics id(model);
  sim.reset(JointVector(0.5, 0.2, -0.1), JointVector(1.0, -1.0, 0.3));
  const JointVector tau(3.0, -1.0, 0.2), tau2(-4.0, 2.5, -0.3);
  for (int i = 0; i < 20; ++i) sim.step(tau);
  const PlantState s = sim.state();
  EXPECT_LE((sim.accelerations(tau) - s.qdd).cwiseAbs().maxCoeff(), 1e-12);
  const JointVector predicted = s.qdd + id.mass_matrix(s.q).ldlt().solve(tau2 - tau);
  EXPECT_LE((sim.accelerations(tau2) - predicted).cwiseAbs().maxCoeff(), 1e-10);
  // And the step after a torque change equals one from a simulation that never saw the old torque.
  LegSimulation fresh(model, SimulationOptions{}, hip);
  fresh.reset(s.q, s.qd, s.t_s);
  fresh.accelerations(tau2);  // evaluated under tau2 itself: no correction in its first stage
  EXPECT_LE((sim.step(tau2).q - fresh.step(tau2).q).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(LegSimulation, SubstepsEqualTheSmallerStep) {
  const LegModel model = default_model();
  const SwingingHip hip;
  SimulationOptions four, fine;
  four.substeps = 4;
  fine.dt_s = 0.25e-3;
  LegSimulation a(model, four, hip), b(model, fine, hip);
  a.reset(JointVector(0.4, 0.1, 0.0), JointVector::Zero());
  b.reset(JointVector(0.4, 0.1, 0.0), JointVector::Zero());
  for (int i = 0; i < 250; ++i) {
    a.step(JointVector(1.0, 0.0, 0.0));
    for (int k = 0; k < 4; ++k) b.step(JointVector(1.0, 0.0, 0.0));
  }
  EXPECT_LE((a.state().q - b.state().q).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_NEAR(a.state().t_s, b.state().t_s, 1e-15);
}

TEST(LegSimulation, StepDoesNotAllocate) {
  const LegModel model = model_with_drives();
  const SwingingHip swing;
  const FixedHip still;
  for (ForwardSolver solver : kSolvers) {
    for (bool treadmill : {false, true}) {
      SimulationOptions o;
      o.solver = solver;
      o.hip_mode = HipMode::loaded;
      o.load_mass_kg = 60.0;
      o.ground = true;
      o.treadmill_speed_mps = treadmill ? 1.0 : 0.0;
      LegSimulation sim(model, o, treadmill ? static_cast<const HipMotionSource&>(swing) : still);
      sim.reset(JointVector::Zero(), JointVector::Zero(), 0.0, 0.0);
      auto pd = [](const PlantState& s) {
        return JointVector(-2000.0 * s.q[0] - 20.0 * s.qd[0], -2000.0 * s.q[1] - 20.0 * s.qd[1],
                           -20.0 * s.q[2] - 0.05 * s.qd[2]);
      };
      for (int i = 0; i < 100; ++i) sim.step(pd(sim.state()));
      const test::AllocationWindow window;
      bool contact = false;
      for (int i = 0; i < 2000; ++i) {
        const PlantState& s = sim.step(pd(sim.state()));
        contact = contact || (s.contact.heel_in_contact && s.contact.toe_in_contact);
      }
      const JointVector qdd = sim.accelerations(JointVector(1.0, 2.0, 3.0));
      if (solver == ForwardSolver::composite) {
        EXPECT_EQ(window.count(), 0u) << (treadmill ? "treadmill" : "");
      } else {
        // Simbody 3.7's realize(Acceleration) itself allocates: calcTreeForwardDynamicsOperator
        // default-constructs two SimTK::Vector temporaries (totalMobilityForces, totalBodyForces), and
        // a SimTK Vector allocates its helper object even when empty: 2 per evaluation, 4 per RK4 step.
        std::cout << "[ alloc ] articulated solver: " << window.count() << " allocations in 2000 steps + 1\n";
        EXPECT_LE(window.count(), 2u * (4u * 2000u + 1u));
      }
      EXPECT_TRUE(contact);
      EXPECT_TRUE(qdd.allFinite());
    }
  }
}

TEST(LegSimulation, RejectsBadOptions) {
  const LegModel model = default_model();
  const FixedHip hip;
  auto make = [&](auto change) {
    SimulationOptions o;
    change(o);
    return LegSimulation(model, o, hip);
  };
  EXPECT_THROW(make([](SimulationOptions& o) { o.dt_s = 0.0; }), std::invalid_argument);
  EXPECT_THROW(make([](SimulationOptions& o) { o.substeps = 0; }), std::invalid_argument);
  EXPECT_THROW(make([](SimulationOptions& o) { o.load_mass_kg = -1.0; }), std::invalid_argument);
  EXPECT_THROW(make([](SimulationOptions& o) { o.axis_damping_Ns_per_m = -5.0; }), std::invalid_argument);
  EXPECT_THROW(make([](SimulationOptions& o) { o.ground_y_m = NAN; }), std::invalid_argument);
  SimulationOptions loaded;
  loaded.hip_mode = HipMode::loaded;
  loaded.load_mass_kg = 60.0;
  const LegSimulation sim(model, loaded, hip);
  EXPECT_NEAR(sim.axis_damping_Ns_per_m(), 2.0 * std::sqrt(2e4 * 60.0), 1e-9);
}

}  // namespace
}  // namespace legbench::plant
