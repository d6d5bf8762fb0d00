#pragma once
// The leg as a Simbody MultibodySystem, shared by the Simbody inverse dynamics
// (simbody_inverse_dynamics.h) and the forward-dynamics plant (leg_simulation.h).
//
// Tree (mobilities in this order; q = u = qdot for all of them):
//   Ground -Planar-> thigh/socket body: rotation phi about world +Z, then the hip centre's translation
//                    along world X and Y (Planar's q = (phi, x_h, y_h), translations in the Ground
//                    frame). Body frame = world rotated by phi about Z, origin at the hip centre. It
//                    carries the load mass (a point mass at the hip centre) and, if asked, a thigh mass.
//          -Pin(z1)-> shank (link 1) -Pin(z2)-> yoke (link 2) -Pin(z3)-> foot (link 3)
// Frame 0 on the thigh: origin (0, -l_thigh, 0), x0 = (0,-1,0), y0 = (-1,0,0), z0 = (0,0,-1). Each link
// body's frame is its D-H frame 1..3, so LegModel's COMs and inertias apply unchanged. Gravity
// -g along world Y (Force::Gravity).
//
// One base body instead of a slider-slider-pin chain: the same mobilities and the same mass
// distribution (the load is a point mass at the hip centre, whichever body carries it), but Simbody's
// realize() costs grow with the number of bodies (measured: about 40 % less per realize than the
// three-body chain), and there are no massless intermediate bodies.
//
// Base motion: `free` (no Motion: the inverse dynamics, and the forward simulation's composite solver,
// pass the base accelerations to the operators themselves) or `prescribed` (for the articulated solver:
// an acceleration-level Motion::Custom prescribes udot of all three base mobilities from the
// HipMotionSource: phi_dd and x_dd, and y_dd or, when the vertical slider is free, 0). The forward
// simulation writes the base q and u itself at every stage (exact at position level) and, for the
// loaded hip, turns the prescribed y into a free one with the Motion's multiplier (see
// leg_simulation.cpp). `prescribe_vertical = false` selects that y_dd = 0.
//
// The optional force element (Force::Custom) applies the drive torques and joint friction as mobility
// forces, the vertical-axis force of the loaded hip, and the heel/toe contact forces.
//
// Not thread-safe: one SimbodyLeg per thread. Neither copyable nor movable (Simbody keeps pointers).

#include <array>
#include <memory>

#include <Eigen/Geometry>

#include <legbench/plant/simbody_compat.h>  // includes <Simbody.h>; see there why only through it

#include <legbench/plant/contact_force.h>
#include <legbench/plant/hip_motion.h>
#include <legbench/plant/leg_model.h>

namespace legbench::plant {

enum class BaseMotion { free, prescribed };

// Mass properties of the base bodies; the defaults leave them massless (they do not change the joint
// torques or the joint accelerations when the base is prescribed).
struct BaseBodies {
  double load_mass_kg = 0.0;         // point mass at the hip centre
  double thigh_mass_kg = 0.0;        // more mass on the socket body, at thigh_com_m (thigh body frame)
  Eigen::Vector3d thigh_com_m = Eigen::Vector3d::Zero();
  double thigh_inertia_kgm2 = 0.0;   // about its COM, same about every axis
};

// Inputs of the force element, written before each realize().
struct LegForceInputs {
  JointVector joint_torque_Nm = JointVector::Zero();
  bool joint_friction = false;  // B(qd) of LegParameters, opposing the joint motion
  // Loaded hip: F = (1 - w) (M g + k (y_m - y) + c (yd_m - yd)) on the vertical slider; y_m, yd_m, w from
  // the HipMotionSource at the state's time.
  bool vertical_axis = false;
  double axis_load_mass_kg = 0.0;
  double axis_stiffness_N_per_m = 0.0;
  double axis_damping_Ns_per_m = 0.0;
  // Heel and toe spheres against the ground plane.
  bool contact = false;
  GroundPlane ground;
};

// What the force element applied during the latest realize(Dynamics).
struct LegForceOutputs {
  SphereContact heel, toe;
  JointVector friction_Nm = JointVector::Zero();  // B(qd), the torque the friction opposes motion with
  double axis_force_N = 0.0;
};

// Samples a HipMotionSource once per distinct time; the Motions and the force element share it.
class HipSampler {
 public:
  explicit HipSampler(const HipMotionSource* source) : source_(source) {}
  const HipState& at(double t_s) const;
  double weight_fraction(double t_s) const;
  const HipMotionSource* source() const { return source_; }
  void invalidate() const { state_valid_ = weight_valid_ = false; }  // the source changed

 private:
  const HipMotionSource* source_;
  mutable double t_state_ = 0.0, t_weight_ = 0.0;
  mutable bool state_valid_ = false, weight_valid_ = false;
  mutable HipState state_;
  mutable double weight_ = 1.0;
};

class SimbodyLeg {
 public:
  // Mobility (q and u) indices, fixed by the Planar mobilizer and the order the bodies are built in.
  static constexpr int kThigh = 0, kHipX = 1, kHipY = 2, kFirstJoint = 3, kMobilities = 6;

  // hip is required (and must outlive this object) unless base == free; with_force_element adds the
  // Force::Custom described above. prescribe_vertical: the Motion prescribes y_dd from the source
  // (true) or y_dd = 0 (false, for the loaded hip).
  SimbodyLeg(const LegModel& model, BaseMotion base, const BaseBodies& base_bodies,
             const HipMotionSource* hip, bool with_force_element, bool prescribe_vertical = true);
  ~SimbodyLeg();
  SimbodyLeg(const SimbodyLeg&) = delete;
  SimbodyLeg& operator=(const SimbodyLeg&) = delete;

  const LegModel& model() const { return model_; }
  BaseMotion base_motion() const { return base_; }
  const BaseBodies& base_bodies() const { return base_bodies_; }
  const SimTK::MultibodySystem& system() const { return system_; }
  const SimTK::SimbodyMatterSubsystem& matter() const { return matter_; }
  const SimTK::Force::Gravity& gravity() const { return gravity_; }
  // 0..2 = shank, yoke, foot.
  const SimTK::MobilizedBody& link(int i) const { return links_[i]; }
  const SimTK::MobilizedBody& thigh() const { return thigh_; }
  // Frame 0 in the thigh body frame, and frame 4 (toe) in the foot's.
  const SimTK::Transform& thigh_from_frame0() const { return thigh_from_frame0_; }
  const SimTK::Vec3& toe_in_foot() const { return toe_in_foot_; }

  // The working state (realized through Instance stage at construction).
  SimTK::State& state() { return state_; }
  const SimTK::State& state() const { return state_; }

  LegForceInputs& force_inputs() { return *inputs_; }
  const LegForceOutputs& force_outputs() const { return *outputs_; }
  const HipSampler& hip_sampler() const { return *sampler_; }

  // The base Motion's multiplier tau on the hip's y (valid after realize(Acceleration) with base ==
  // prescribed): Simbody's equations read M udot = f_applied - bias - tau, so -tau is the force that
  // holds y_dd at its prescribed value.
  double vertical_motion_force(const SimTK::State& s) const;

  // Writes the base coordinates (x, y, phi) and speeds, and the joint coordinates and speeds.
  void set_base(SimTK::State& s, double x, double y, double phi, double xd, double yd, double phid) const;
  void set_joints(SimTK::State& s, const JointVector& q, const JointVector& qd) const;

  // Frames 0..4 (4 = toe) in the world; the state must be realized to Position.
  std::array<Eigen::Isometry3d, 5> frames(const SimTK::State& s) const;

  // Joint-space (plus the vertical slider, row/column 0) mass matrix computed from the realized body
  // poses: composite over the links' world inertias, no Simbody temporaries, no allocation. Row 0 is the
  // hip y coordinate (load mass + leg), rows 1..3 the joints. Armature is not included. Agrees with
  // SimbodyMatterSubsystem::calcM to rounding (tested).
  Eigen::Matrix4d slider_and_joint_mass_matrix(const SimTK::State& s) const;

  // Residual generalized forces r = J^T (M A + b - F) - tau on the hip y (row 0) and the joints (rows
  // 1..3), with the free accelerations (y_dd and the joint qdd) zero and the base accelerations
  // base_udot = (phi_dd, x_dd, y_dd): M A + b from the body mass properties, the prescribed base
  // accelerations and Simbody's velocity-dependent inertial forces (getTotalCentrifugalForces), F and tau
  // the body and mobility forces of all force elements (MultibodySystem's Dynamics-stage sums). Then
  // M_ff udot_f = -r is the forward dynamics of the free coordinates. The state must be realized to
  // Dynamics. No allocation.
  Eigen::Vector4d free_residual(const SimTK::State& s, const Eigen::Vector3d& base_udot) const;

  // Linearised damping of the contact friction in the same coordinates (0 = hip y, 1..3 = joints):
  // D = sum over spheres in contact of c J^T P J, J = Jacobian of the contact point's velocity, P the
  // tangential projector (world x and z), c = |f_t| / |v_slip| the secant slope of the friction law
  // (its limit f_n mu'(0) at zero slip). Uses the force outputs of the latest realize(Dynamics).
  Eigen::Matrix4d contact_friction_damping(const SimTK::State& s) const;

 private:
  LegModel model_;
  BaseMotion base_;
  BaseBodies base_bodies_;
  std::unique_ptr<HipSampler> sampler_;
  std::unique_ptr<LegForceInputs> inputs_;
  std::unique_ptr<LegForceOutputs> outputs_;

  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  SimTK::Force::Gravity gravity_;
  SimTK::MobilizedBody thigh_;
  bool prescribe_vertical_;
  mutable SimTK::Vector motion_forces_;
  std::array<SimTK::MobilizedBody, kJointCount> links_;
  SimTK::Transform thigh_from_frame0_;
  SimTK::Vec3 toe_in_foot_;
  SimTK::State state_;
};

// SimTK <-> Eigen.
inline Eigen::Vector3d to_eigen(const SimTK::Vec3& v) { return {v[0], v[1], v[2]}; }
inline SimTK::Vec3 to_simtk(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Isometry3d to_eigen(const SimTK::Transform& x);

}  // namespace legbench::plant
