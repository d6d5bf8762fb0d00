#include <legbench/plant/leg_simulation.h>

#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

#include <legbench/plant/simbody_leg.h>

namespace legbench::plant {

// Integration runs over the free coordinates only: the vertical slider y (loaded mode; slot 0, unused
// when prescribed) and the three joints (slots 1..3). The prescribed base coordinates (x, phi, and y
// with a prescribed hip) are written from hip.at(t) at every stage, so they are exact at position
// level; their accelerations enter the dynamics exactly.
//
// Equations of the free coordinates f, with M_ff the free block of the mass matrix (from
// SimbodyLeg::slider_and_joint_mass_matrix: world-frame composite of the realized bodies, no allocation;
// Simbody's calcM allocates; tested against calcM), J the armature (joint diagonal):
//   (M_ff + J) udot_f = -r_f,   r_f = residual with udot_f = 0 (applied, gravity, inertial and base-
//                               acceleration forces).
// composite solver: r_f from SimbodyLeg::free_residual after realize(Dynamics).
// articulated solver: Simbody's realize(Acceleration) with the base Motion gives udot0 without armature
//   (and with y_dd held at 0 for the loaded hip by the Motion multiplier tau_y, M udot = f - tau):
//   -r_f = M_ff udot0_f (+ [tau_y, 0, 0, 0]), the armature then only changes the left-hand side.
// Contact friction adds gamma h D to the left-hand side (SimulationOptions::friction_implicitness).
//
// First-same-as-last: the evaluation at the end of a step (needed for the reported qdd and contact
// forces) is the RK4 stage 1 of the next step. The joint torque enters the equations linearly, so a
// change of torque dtau changes udot_f by (M_ff + J + gamma h D)^-1 [0; dtau], which the stored
// factorization gives exactly; each step therefore costs four evaluations.
struct LegSimulation::Impl {
  using Vec4 = Eigen::Vector4d;

  Impl(const LegModel& model, const SimulationOptions& options, const HipMotionSource& hip_source)
      : opt(options),
        hip(&hip_source),
        loaded(options.hip_mode == HipMode::loaded),
        leg(model, options.solver == ForwardSolver::articulated ? BaseMotion::prescribed : BaseMotion::free,
            BaseBodies{loaded ? options.load_mass_kg : 0.0, 0.0, Eigen::Vector3d::Zero(), 0.0}, &hip_source,
            true, /*prescribe_vertical=*/!loaded),
        armature(model.parameters.reflected_inertia_kgm2) {
    LegForceInputs& in = leg.force_inputs();
    in.joint_friction = true;
    in.vertical_axis = loaded;
    in.axis_load_mass_kg = opt.load_mass_kg;
    in.axis_stiffness_N_per_m = opt.axis_stiffness_N_per_m;
    in.axis_damping_Ns_per_m = damping;
    in.contact = opt.ground;
    in.ground = GroundPlane{opt.ground_y_m, opt.treadmill_speed_mps};
    has_armature = !armature.isZero(0.0);
  }

  static double resolve_damping(const SimulationOptions& o) {
    return o.axis_damping_Ns_per_m ? *o.axis_damping_Ns_per_m
                                   : 2.0 * std::sqrt(o.axis_stiffness_N_per_m * o.load_mass_kg);
  }

  // Accelerations of the free coordinates at (t, qf, uf) under tau; leaves the factorized M_ff + J
  // in `llt`.
  void evaluate(double t, const Vec4& qf, const Vec4& uf, const JointVector& tau, Vec4& af) {
    const HipState& h = leg.hip_sampler().at(t);
    SimTK::State& s = leg.state();
    s.setTime(t);
    leg.set_base(s, h.position_m.x(), loaded ? qf[0] : h.position_m.y(), h.thigh_rad, h.velocity_mps.x(),
                 loaded ? uf[0] : h.velocity_mps.y(), h.thigh_radps);
    leg.set_joints(s, qf.tail<3>(), uf.tail<3>());
    leg.force_inputs().joint_torque_Nm = tau;
    Eigen::Matrix4d m;
    Vec4 rhs, a0 = Vec4::Zero();
    bool modified = has_armature;
    if (opt.solver == ForwardSolver::composite) {
      leg.system().realize(s, SimTK::Stage::Dynamics);
      m = leg.slider_and_joint_mass_matrix(s);
      rhs = -leg.free_residual(s, Eigen::Vector3d(h.thigh_radps2, h.acceleration_mps2.x(),
                                                  loaded ? 0.0 : h.acceleration_mps2.y()));
      modified = true;
    } else {
      leg.system().realize(s, SimTK::Stage::Acceleration);
      const SimTK::Vector& udot = s.getUDot();
      a0 = Vec4(udot[SimbodyLeg::kHipY], udot[SimbodyLeg::kFirstJoint], udot[SimbodyLeg::kFirstJoint + 1],
                udot[SimbodyLeg::kFirstJoint + 2]);
      m = leg.slider_and_joint_mass_matrix(s);
      if (loaded) {
        // Simbody held y_dd = 0 with the Motion multiplier tau_y (M udot = f - tau, sign checked by the
        // free-fall test); without it (y free): M_ff a = M_ff a0 + [tau_y, 0, 0, 0].
        rhs = m * a0;
        rhs[0] += leg.vertical_motion_force(s);
        modified = true;
      }
    }
    if (!loaded) {  // y is prescribed: decouple it (identity row/column); joints: M_jj a = M_jj a0_j
      m.row(0).setZero();
      m.col(0).setZero();
      m(0, 0) = 1.0;
      if (opt.solver == ForwardSolver::articulated) rhs = m * a0;
      rhs[0] = h.acceleration_mps2.y();
    }
    Eigen::Matrix4d a = m;
    a.diagonal().tail<3>() += armature;
    if (opt.ground && opt.friction_implicitness > 0.0) {
      const LegForceOutputs& out = leg.force_outputs();
      if (out.heel.in_contact || out.toe.in_contact) {
        Eigen::Matrix4d d = leg.contact_friction_damping(s);
        if (!loaded) {
          d.row(0).setZero();
          d.col(0).setZero();
        }
        a.noalias() += (opt.friction_implicitness * opt.dt_s / opt.substeps) * d;
        modified = true;
      }
    }
    llt.compute(a);
    af = modified ? Vec4(llt.solve(rhs)) : a0;  // unmodified: Simbody's own udot
    fsal_tau = tau;
  }

  // Stage 1 from the stored end-of-step evaluation, corrected for the new torque.
  void first_stage(const JointVector& tau, Vec4& af) {
    af = fsal_a;
    if (tau != fsal_tau) {
      Vec4 dtau(0.0, tau[0] - fsal_tau[0], tau[1] - fsal_tau[1], tau[2] - fsal_tau[2]);
      af += llt.solve(dtau);
    }
  }

  double time_at(long long substep) const { return t0 + double(substep) * (opt.dt_s / opt.substeps); }

  void rk4(const JointVector& tau) {
    const double h = opt.dt_s / opt.substeps;
    const double t = time_at(substep_count);
    const double t_end = time_at(substep_count + 1);
    Vec4 a1, a2, a3, a4;
    first_stage(tau, a1);
    const Vec4 u1 = uf;
    const Vec4 q2 = qf + 0.5 * h * u1, u2 = uf + 0.5 * h * a1;
    evaluate(t + 0.5 * h, q2, u2, tau, a2);
    const Vec4 q3 = qf + 0.5 * h * u2, u3 = uf + 0.5 * h * a2;
    evaluate(t + 0.5 * h, q3, u3, tau, a3);
    const Vec4 q4 = qf + h * u3, u4 = uf + h * a3;
    evaluate(t_end, q4, u4, tau, a4);
    qf += (h / 6.0) * (u1 + 2.0 * u2 + 2.0 * u3 + u4);
    uf += (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    ++substep_count;
    evaluate(t_end, qf, uf, tau, fsal_a);  // also realizes the reported state
  }

  void report(const JointVector& tau) {
    const SimTK::State& s = leg.state();
    PlantState& p = plant;
    p.t_s = s.getTime();
    p.q = qf.tail<3>();
    p.qd = uf.tail<3>();
    p.qdd = fsal_a.tail<3>();
    p.hip = leg.hip_sampler().at(p.t_s);
    if (loaded) {
      p.hip.position_m.y() = qf[0];
      p.hip.velocity_mps.y() = uf[0];
      p.hip.acceleration_mps2.y() = fsal_a[0];
    }
    const LegForceOutputs& out = leg.force_outputs();
    p.contact.heel_N = out.heel.force_N;
    p.contact.toe_N = out.toe.force_N;
    p.contact.heel_in_contact = out.heel.in_contact;
    p.contact.toe_in_contact = out.toe.in_contact;
    p.contact.heel_penetration_m = out.heel.penetration_m;
    p.contact.toe_penetration_m = out.toe.penetration_m;
    p.contact.heel_slip_mps = out.heel.slip_velocity_mps;
    p.contact.toe_slip_mps = out.toe.slip_velocity_mps;
    p.kinetic_J = leg.matter().calcKineticEnergy(s);
    p.potential_J = leg.gravity().getPotentialEnergy(s);
    p.energy_J = p.kinetic_J + p.potential_J;
    p.applied_torque_Nm = tau;
    p.friction_torque_Nm = out.friction_Nm;
    p.axis_force_N = out.axis_force_N;
  }

  SimulationOptions opt;
  double damping = resolve_damping(opt);
  const HipMotionSource* hip;
  bool loaded;
  SimbodyLeg leg;
  JointVector armature;
  bool has_armature = false;

  Vec4 qf = Vec4::Zero(), uf = Vec4::Zero();
  double t0 = 0.0;
  long long substep_count = 0;

  Vec4 fsal_a = Vec4::Zero();
  JointVector fsal_tau = JointVector::Zero();
  Eigen::LLT<Eigen::Matrix4d> llt;

  PlantState plant;
};

namespace {

void validate(const SimulationOptions& o) {
  auto finite = [](double v) { return std::isfinite(v); };
  if (!(o.friction_implicitness >= 0.0) || !finite(o.friction_implicitness)) {
    throw std::invalid_argument("LegSimulation: friction_implicitness must be >= 0");
  }
  if (!(o.dt_s > 0.0) || !finite(o.dt_s)) throw std::invalid_argument("LegSimulation: dt_s must be > 0");
  if (o.substeps < 1) throw std::invalid_argument("LegSimulation: substeps must be >= 1");
  if (!(o.load_mass_kg >= 0.0) || !finite(o.load_mass_kg)) {
    throw std::invalid_argument("LegSimulation: load_mass_kg must be >= 0");
  }
  if (!(o.axis_stiffness_N_per_m >= 0.0) || !finite(o.axis_stiffness_N_per_m)) {
    throw std::invalid_argument("LegSimulation: axis_stiffness_N_per_m must be >= 0");
  }
  if (o.axis_damping_Ns_per_m && (!(*o.axis_damping_Ns_per_m >= 0.0) || !finite(*o.axis_damping_Ns_per_m))) {
    throw std::invalid_argument("LegSimulation: axis_damping_Ns_per_m must be >= 0");
  }
  if (!finite(o.ground_y_m) || !finite(o.treadmill_speed_mps)) {
    throw std::invalid_argument("LegSimulation: ground_y_m and treadmill_speed_mps must be finite");
  }
}

}  // namespace

LegSimulation::LegSimulation(const LegModel& model, const SimulationOptions& options,
                             const HipMotionSource& hip) {
  validate(options);
  impl_ = std::make_unique<Impl>(model, options, hip);
  reset(JointVector::Zero(), JointVector::Zero(), 0.0);
}

LegSimulation::~LegSimulation() = default;
LegSimulation::LegSimulation(LegSimulation&&) noexcept = default;
LegSimulation& LegSimulation::operator=(LegSimulation&&) noexcept = default;

void LegSimulation::reset(const JointVector& q, const JointVector& qd, double t0_s,
                          std::optional<double> hip_y0_m) {
  if (!q.allFinite() || !qd.allFinite() || !std::isfinite(t0_s) || (hip_y0_m && !std::isfinite(*hip_y0_m))) {
    throw std::invalid_argument("LegSimulation::reset: non-finite state");
  }
  Impl& m = *impl_;
  m.leg.hip_sampler().invalidate();
  const HipState h = m.hip->at(t0_s);
  m.t0 = t0_s;
  m.substep_count = 0;
  m.qf << (hip_y0_m ? *hip_y0_m : h.position_m.y()), q;
  m.uf << h.velocity_mps.y(), qd;
  const JointVector zero = JointVector::Zero();
  m.evaluate(t0_s, m.qf, m.uf, zero, m.fsal_a);
  m.report(zero);
}

const PlantState& LegSimulation::step(const JointVector& joint_torques_Nm) {
  Impl& m = *impl_;
  for (int i = 0; i < m.opt.substeps; ++i) m.rk4(joint_torques_Nm);
  m.report(joint_torques_Nm);
  return m.plant;
}

const PlantState& LegSimulation::state() const { return impl_->plant; }

JointVector LegSimulation::accelerations(const JointVector& joint_torques_Nm, double* hip_y_mps2) {
  Impl& m = *impl_;
  Impl::Vec4 a;
  const double t = m.time_at(m.substep_count);
  m.evaluate(t, m.qf, m.uf, joint_torques_Nm, a);
  m.fsal_a = a;  // still the evaluation at the current state, now under these torques
  if (hip_y_mps2) *hip_y_mps2 = a[0];
  return a.tail<3>();
}

void LegSimulation::set_treadmill_speed(double speed_mps) {
  if (!std::isfinite(speed_mps)) throw std::invalid_argument("LegSimulation: the treadmill speed must be finite");
  impl_->leg.force_inputs().ground.treadmill_speed_mps = speed_mps;
}

double LegSimulation::treadmill_speed_mps() const { return impl_->leg.force_inputs().ground.treadmill_speed_mps; }

const SimulationOptions& LegSimulation::options() const { return impl_->opt; }
double LegSimulation::axis_damping_Ns_per_m() const { return impl_->damping; }
const LegModel& LegSimulation::model() const { return impl_->leg.model(); }

}  // namespace legbench::plant
