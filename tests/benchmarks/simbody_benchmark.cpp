// Cost of the Simbody plant: inverse dynamics per call (with Newton-Euler beside it for scale), and one
// 1 ms forward step (RK4, four Simbody evaluations) in swing without contact and in stance on heel and
// toe, for both forward solvers. Goal: <= 35 us per 1 ms step with heel and toe in contact.

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include <legbench/plant/leg_simulation.h>
#include <legbench/plant/newton_euler.h>
#include <legbench/plant/simbody_inverse_dynamics.h>

namespace legbench::plant {
namespace {

// A hip-motion robot waving the socket (exact derivatives), as in gait.
class WavingHip final : public HipMotionSource {
 public:
  HipState at(double t) const override {
    const double w = 2.0 * std::numbers::pi / 1.1;
    HipState h;
    h.position_m = {0.05 * std::sin(w * t), 0.02 * std::cos(w * t)};
    h.velocity_mps = {0.05 * w * std::cos(w * t), -0.02 * w * std::sin(w * t)};
    h.acceleration_mps2 = {-0.05 * w * w * std::sin(w * t), -0.02 * w * w * std::cos(w * t)};
    h.thigh_rad = 0.4 * std::sin(w * t);
    h.thigh_radps = 0.4 * w * std::cos(w * t);
    h.thigh_radps2 = -0.4 * w * w * std::sin(w * t);
    return h;
  }
};

LegModel drives_model() {
  LegParameters p;
  p.viscous_friction_Nms_per_rad = {0.12, 0.08, 0.03};
  p.coulomb_friction_Nm = {0.35, 0.2, 0.05};
  return LegModel::build(p);
}

// Inverse dynamics along the waving hip, every iteration 1 ms later: the same workload for each
// method, so that their costs compare.
template <typename InverseDynamics>
void inverse_dynamics_on_a_waving_hip(benchmark::State& state, const InverseDynamics& torques) {
  const WavingHip hip;
  JointVector q(0.6, -0.2, 0.1), qd(2.0, -1.0, 0.5), qdd(20.0, -10.0, 5.0);
  double t = 0.0;
  for (auto _ : state) {
    t += 1e-3;
    q[0] = 0.6 + 0.1 * std::sin(t);
    benchmark::DoNotOptimize(torques(q, qd, qdd, hip.at(t)));
  }
}

void BM_SimbodyInverseDynamics(benchmark::State& state) {
  const LegModel model = drives_model();
  const SimbodyInverseDynamics id(model);
  inverse_dynamics_on_a_waving_hip(state, [&id](const auto&... args) { return id.torques(args...); });
}
BENCHMARK(BM_SimbodyInverseDynamics)->Unit(benchmark::kMicrosecond);

void BM_NewtonEulerForScale(benchmark::State& state) {
  const LegModel model = drives_model();
  inverse_dynamics_on_a_waving_hip(state,
                                   [&model](const auto&... args) { return newton_euler_torques(model, args...); });
}
BENCHMARK(BM_NewtonEulerForScale)->Unit(benchmark::kMicrosecond);

// Swing: prescribed waving hip, no ground; a PD-like torque each step.
void BM_StepSwingNoContact(benchmark::State& state) {
  const LegModel model = drives_model();
  const WavingHip hip;
  SimulationOptions o;
  o.solver = state.range(0) == 0 ? ForwardSolver::composite : ForwardSolver::articulated;
  LegSimulation sim(model, o, hip);
  sim.reset(JointVector(0.5, -0.1, 0.0), JointVector::Zero());
  for (auto _ : state) {
    const PlantState& s = sim.state();
    const JointVector tau = -(JointVector(50.0, 20.0, 2.0).cwiseProduct(s.q - JointVector(0.5, -0.1, 0.0)) +
                              JointVector(2.0, 1.0, 0.05).cwiseProduct(s.qd));
    benchmark::DoNotOptimize(sim.step(tau));
  }
  state.SetLabel(o.solver == ForwardSolver::composite ? "composite" : "articulated");
}
BENCHMARK(BM_StepSwingNoContact)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Stance: loaded hip (60 kg, w = 1) standing on heel and toe; joints held by PD.
void BM_StepStanceHeelAndToe(benchmark::State& state) {
  const LegModel model = drives_model();
  const FixedHip hip;
  SimulationOptions o;
  o.solver = state.range(0) == 0 ? ForwardSolver::composite : ForwardSolver::articulated;
  o.hip_mode = HipMode::loaded;
  o.load_mass_kg = 60.0;
  o.ground = true;
  LegSimulation sim(model, o, hip);
  sim.reset(JointVector::Zero(), JointVector::Zero(), 0.0, -1.8e-3);
  const JointVector kp(2000.0, 2000.0, 20.0), kd(20.0, 20.0, 0.05);
  auto pd = [&](const PlantState& s) { return JointVector(-(kp.cwiseProduct(s.q) + kd.cwiseProduct(s.qd))); };
  for (int i = 0; i < 500; ++i) sim.step(pd(sim.state()));  // settle onto both spheres
  for (auto _ : state) benchmark::DoNotOptimize(sim.step(pd(sim.state())));
  if (!(sim.state().contact.heel_in_contact && sim.state().contact.toe_in_contact)) {
    state.SkipWithError("not standing on heel and toe");
  }
  state.SetLabel(o.solver == ForwardSolver::composite ? "composite" : "articulated");
}
BENCHMARK(BM_StepStanceHeelAndToe)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace legbench::plant
