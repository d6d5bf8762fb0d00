// Per-call cost of the analytic inverse dynamics, moving base: Newton-Euler and Lagrange-Euler (the
// latter with its dual-number pass for the Christoffel terms). One fixed, gait-like state.

#include <benchmark/benchmark.h>

#include <legbench/plant/lagrange_euler.h>
#include <legbench/plant/newton_euler.h>

namespace {

using legbench::plant::HipState;
using legbench::plant::JointVector;
using legbench::plant::LegModel;
using legbench::plant::LegParameters;

struct Fixture {
  LegModel model;
  JointVector q{0.62, -0.21, 0.08};
  JointVector qd{3.1, -2.4, 0.7};
  JointVector qdd{-22.0, 15.0, 4.0};
  HipState hip;

  Fixture() : model(make_model()) {
    hip.position_m = {0.05, 0.93};
    hip.velocity_mps = {1.1, -0.2};
    hip.acceleration_mps2 = {-1.5, 3.2};
    hip.thigh_rad = 0.35;
    hip.thigh_radps = -1.8;
    hip.thigh_radps2 = 9.0;
  }

  static LegModel make_model() {
    LegParameters p;
    p.viscous_friction_Nms_per_rad = {0.12, 0.08, 0.03};
    p.coulomb_friction_Nm = {0.35, 0.2, 0.05};
    p.reflected_inertia_kgm2 = {0.021, 0.017, 0.004};
    return LegModel::build(p);
  }
};

void BM_NewtonEulerMovingBase(benchmark::State& state) {
  Fixture f;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.q);
    JointVector tau = legbench::plant::newton_euler_torques(f.model, f.q, f.qd, f.qdd, f.hip);
    benchmark::DoNotOptimize(tau);
  }
}
BENCHMARK(BM_NewtonEulerMovingBase);

void BM_LagrangeEulerMovingBase(benchmark::State& state) {
  Fixture f;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.q);
    JointVector tau = legbench::plant::lagrange_euler_torques(f.model, f.q, f.qd, f.qdd, f.hip);
    benchmark::DoNotOptimize(tau);
  }
}
BENCHMARK(BM_LagrangeEulerMovingBase);

void BM_MassMatrix(benchmark::State& state) {
  Fixture f;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.q);
    Eigen::Matrix3d D = legbench::plant::mass_matrix(f.model, f.q);
    benchmark::DoNotOptimize(D);
  }
}
BENCHMARK(BM_MassMatrix);

}  // namespace
