#pragma once
// A frozen description of the leg built once from LegParameters: the D-H constants of each link
// transform and the mass properties of each link in its own frame. Every dynamics algorithm
// (Newton-Euler, Lagrange-Euler, Simbody) reads the same LegModel, so they model the same bodies.

#include <array>

#include <Eigen/Core>

#include <legbench/plant/leg_parameters.h>

namespace legbench::plant {

// One row of the modified D-H table: T(i-1 -> i) = RotX(alpha) TransX(a) RotZ(theta) TransZ(d).
struct DhRow {
  double alpha_rad;
  double a_m;
  double d_m;
};

struct LinkInertial {
  double mass_kg;
  Eigen::Vector3d com_m;          // in the link frame
  Eigen::Matrix3d inertia_kgm2;   // about the COM, in the link frame
};

struct LegModel {
  LegParameters parameters;                   // as given (after defaults were resolved)
  std::array<DhRow, kJointCount> dh;          // rows for frames 1..3
  double toe_d_m;                             // frame 4 (toe) = TransZ(d3) from frame 3
  std::array<LinkInertial, kJointCount> links;

  static LegModel build(const LegParameters& parameters);

  double leg_mass_kg() const { return links[0].mass_kg + links[1].mass_kg + links[2].mass_kg; }
};

// Uniform solid cylinder of the given mass, radius and length, long axis along `axis` (0=x,1=y,2=z).
Eigen::Matrix3d cylinder_inertia(double mass_kg, double radius_m, double length_m, int axis);

}  // namespace legbench::plant
