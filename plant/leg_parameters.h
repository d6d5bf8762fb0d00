#pragma once
// Every parameter of the leg model, with the defaults fixed by the project's reading of the paper
// (docs/plant-model.md). SI units throughout.

#include <array>
#include <optional>

#include <Eigen/Core>

namespace legbench::plant {

inline constexpr int kJointCount = 3;

// Joint order everywhere: D-H index 1..3 maps to array index 0..2.
enum class Joint : int { knee = 0, ankle_pf = 1, ankle_ie = 2 };
inline constexpr std::array<const char*, kJointCount> kJointNames{"knee", "ankle_pf", "ankle_ie"};

using JointVector = Eigen::Vector3d;

// Compliant heel and toe spheres on the sole, Hunt-Crossley normal force and regularised Coulomb +
// viscous friction (see contact_force.h).
struct ContactParameters {
  double sphere_radius_m = 0.01;
  Eigen::Vector3d heel_center_frame3_m{0.07, 0.0, -0.05};
  Eigen::Vector3d toe_center_frame3_m{0.07, 0.0, 0.20};
  // Hunt-Crossley: f_n = k x^1.5 (1 + 1.5 c xdot), x = penetration (m), xdot = penetration rate (m/s).
  // k = 5e6 N/m^1.5: about 1.6 mm penetration per sphere with 65 kg standing on heel and toe.
  double stiffness_N_per_m1_5 = 5.0e6;
  double dissipation_s_per_m = 1.0;
  double static_friction = 0.9;
  double dynamic_friction = 0.7;
  double viscous_friction_s_per_m = 0.0;  // adds mu_v * v_slip * f_n
  double transition_velocity_mps = 0.05;   // regularisation of Coulomb friction
};

struct LegParameters {
  // Geometry (modified D-H, Craig): l1 = knee axis to ankle axis, d3 = ankle to toe along z3.
  double l1_m = 0.45;
  double d3_m = 0.25;
  double thigh_length_m = 0.42;  // hip centre to knee axis, along x0

  // Mass properties. COMs in each link's own frame; empty optionals take the plant-model.md defaults:
  // shank [l1/2,0,0], yoke [0,-d3/2,0], foot [0,0,d3/2]; inertias of uniform solid cylinders of radius
  // link_radius_m along each link's long axis (x1, y2, z3), about the COM, in the link frame.
  std::array<double, kJointCount> masses_kg{1.74, 1.34, 1.34};
  double link_radius_m = 0.02;
  std::optional<std::array<Eigen::Vector3d, kJointCount>> coms_m;
  std::optional<std::array<Eigen::Matrix3d, kJointCount>> inertias_kgm2;

  // Joint friction B(qd) = b qd + fc tanh(qd / friction_velocity_scale_radps).
  JointVector viscous_friction_Nms_per_rad = JointVector::Zero();
  JointVector coulomb_friction_Nm = JointVector::Zero();
  double friction_velocity_scale_radps = 0.01;

  // Joint-side reflected inertia of each drive (rotor + gear through the full ratio), added to the
  // diagonal of the joint-space mass matrix (the armature model). Zero unless the option is enabled.
  JointVector reflected_inertia_kgm2 = JointVector::Zero();

  double gravity_mps2 = 9.81;

  ContactParameters contact;
};

}  // namespace legbench::plant
