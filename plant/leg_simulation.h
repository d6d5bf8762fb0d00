#pragma once
// Forward dynamics of the leg on the Simbody system of simbody_leg.h: the plant the drives act on.
//
// Fixed-step classical RK4 (own implementation over the free coordinates; the Simbody Integrator
// classes allocate), dt = 1 ms by default, optionally split into `substeps` RK4 steps. The joint torques
// passed to step() are held constant over the step. Joint friction (joint_friction.h) opposes the joint
// motion; the drives' reflected inertia (LegParameters::reflected_inertia_kgm2) is included exactly as
// an armature on the joint diagonal of the mass matrix.
//
// Hip modes (plant-model.md): `prescribed` = x_h, y_h, phi follow hip.at(t) exactly (position level);
// `loaded` = x_h and phi prescribed, y_h free on a vertical slider carrying load_mass_kg, driven by
// F = (1 - w(t)) (M g + k (y_m - y_h) + c (yd_m - yd_h)); gravity acts on M.
// Optional ground: heel and toe spheres (ContactParameters) against the plane y = ground_y_m, whose
// surface moves toward world -X at treadmill_speed_mps. Contact friction is integrated linearly
// implicitly (SimulationOptions::friction_implicitness).
//
// After construction (and reset()), step() and accelerations() perform no heap allocation (composite
// solver, the default).
// Not thread-safe; movable, not copyable.

#include <memory>
#include <optional>

#include <Eigen/Core>

#include <legbench/plant/hip_motion.h>
#include <legbench/plant/leg_model.h>

namespace legbench::plant {

enum class HipMode { prescribed, loaded };

// How each RK4 stage gets the accelerations from the Simbody system (both exact, both tested against
// Newton-Euler):
//   composite:   realize(Dynamics) (kinematics, velocity-dependent inertial forces, all force
//                elements), then the free coordinates' residual J^T (M A + b - F) - tau and the
//                joint-space solve (M_ff + J) udot_f = -r (SimbodyLeg::free_residual). The default:
//                allocation-free, and about half the cost of the other on this VM.
//   articulated: realize(Acceleration), Simbody's O(n) articulated-body forward dynamics with an
//                acceleration-level Motion prescribing the base, then the exact armature (and free-y)
//                correction. Kept as the cross-check of the composite path (they agree to 1e-10 along
//                trajectories). Note: Simbody 3.7's realize(Acceleration) allocates two empty Vector
//                temporaries per call (calcTreeForwardDynamicsOperator), so with this solver step() makes
//                8 heap allocations.
enum class ForwardSolver { composite, articulated };

struct SimulationOptions {
  double dt_s = 1e-3;
  int substeps = 1;  // RK4 steps per dt (1 is stable with the default contact parameters)
  HipMode hip_mode = HipMode::prescribed;
  double load_mass_kg = 0.0;  // M on the vertical slider (loaded mode only)
  double axis_stiffness_N_per_m = 2e4;
  std::optional<double> axis_damping_Ns_per_m;  // default: critical for M, 2 sqrt(k M)
  bool ground = false;
  double ground_y_m = -0.95;
  double treadmill_speed_mps = 0.0;  // belt surface moves toward world -X
  // Linearly implicit contact friction, gamma (0 = fully explicit). Regularised friction is a stiff
  // damper near zero slip (slope f_n mu'(0) ~ 22 f_n N s/m with the default parameters) acting on light
  // coordinates (the foot's inversion inertia about z3 is 2.7e-4 kg m^2), far beyond what explicit RK4
  // at 1 ms can carry. Each stage therefore solves (M + J + gamma h D) a = f instead of (M + J) a = f,
  // D = the friction's damping in joint space (SimbodyLeg::contact_friction_damping), h = dt/substeps.
  // Stable for any friction stiffness (h times the damping rate stays below 1/gamma); exact whenever
  // the accelerations vanish (standing, steady sliding on the belt); an O(h) change of transients
  // only while a sphere sticks.
  double friction_implicitness = 0.5;
  ForwardSolver solver = ForwardSolver::composite;
};

struct ContactForces {
  // On the foot, world frame (y = normal, x and z tangential), each applied at its sphere's lowest point.
  Eigen::Vector3d heel_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d toe_N = Eigen::Vector3d::Zero();
  bool heel_in_contact = false;
  bool toe_in_contact = false;
  double heel_penetration_m = 0.0;  // depth below the ground plane (<= 0 when clear)
  double toe_penetration_m = 0.0;
  Eigen::Vector3d heel_slip_mps = Eigen::Vector3d::Zero();  // contact point relative to the belt (y = 0)
  Eigen::Vector3d toe_slip_mps = Eigen::Vector3d::Zero();

  Eigen::Vector3d total_N() const { return heel_N + toe_N; }
};

struct PlantState {
  double t_s = 0.0;
  JointVector q = JointVector::Zero();
  JointVector qd = JointVector::Zero();
  JointVector qdd = JointVector::Zero();  // at this state, under applied_torque_Nm (in contact: of the
                                          // linearly implicit friction equations)
  HipState hip;                            // y from the slider in loaded mode, else hip.at(t)
  ContactForces contact;
  double kinetic_J = 0.0;
  double potential_J = 0.0;  // gravity only (datum y = 0), incl. the load mass in loaded mode
  double energy_J = 0.0;     // kinetic + potential
  JointVector applied_torque_Nm = JointVector::Zero();  // the drive torques of the latest step
  JointVector friction_torque_Nm = JointVector::Zero();  // B(qd), opposing the motion
  double axis_force_N = 0.0;                              // vertical axis force (loaded mode)
};

class LegSimulation {
 public:
  // hip is referenced, not copied: it must outlive the simulation. Throws std::invalid_argument on bad
  // options. Starts at rest at q = 0, t = 0 (see reset()).
  LegSimulation(const LegModel& model, const SimulationOptions& options, const HipMotionSource& hip);
  ~LegSimulation();
  LegSimulation(LegSimulation&&) noexcept;
  LegSimulation& operator=(LegSimulation&&) noexcept;
  LegSimulation(const LegSimulation&) = delete;
  LegSimulation& operator=(const LegSimulation&) = delete;

  // Joint state at time t0; the hip follows hip.at(t0) (loaded mode: y_h = hip_y0 if given, else y_m(t0),
  // with the speed yd_m(t0); hip_y0 is ignored with a prescribed hip). The reported state then holds zero applied torque. The source is sampled
  // afresh (it may have changed since the last reset).
  void reset(const JointVector& q, const JointVector& qd, double t0_s = 0.0,
             std::optional<double> hip_y0_m = std::nullopt);

  // Advances by dt with the joint torques held; returns the new state.
  const PlantState& step(const JointVector& joint_torques_Nm);
  const PlantState& state() const;

  // Joint accelerations at the current state under these torques, without integrating (the state is
  // unchanged; the reported state's qdd is not updated). hip_y_mps2, if given, receives the hip's
  // vertical acceleration (free in loaded mode, else the prescribed one).
  JointVector accelerations(const JointVector& joint_torques_Nm, double* hip_y_mps2 = nullptr);

  // The belt's speed from the next step on (held over a step; a treadmill that a bench speeds up and
  // slows down, docs/bring-up.md). options().treadmill_speed_mps stays the speed it started with.
  void set_treadmill_speed(double speed_mps);
  double treadmill_speed_mps() const;

  const SimulationOptions& options() const;
  double axis_damping_Ns_per_m() const;  // the one in use
  const LegModel& model() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace legbench::plant
