#pragma once
// Compliant contact of one sole sphere (heel or toe ball) with the flat ground or treadmill belt: a pure
// function of the sphere's position and velocity in the world, shared by the Simbody plant's force
// element (plant/simbody_leg.cpp) and the unit tests.
//
// Normal (Hunt-Crossley):  f_n = k x^1.5 (1 + 1.5 c xdot), clamped to >= 0, where x = penetration of
//   the sphere below the ground plane and xdot = dx/dt (> 0 while moving deeper).
// Tangential (Simbody's HuntCrossleyForce law, a regularised Stribeck curve):
//   f_t = f_n (min(v/vt, 1) (mu_d + 2 (mu_s - mu_d) / (1 + (v/vt)^2)) + mu_v v)
//   v = |slip|, slip = tangential velocity of the contact point relative to the belt surface, vt =
//   transition velocity; f_t opposes the slip. mu(v) rises linearly from 0, peaks at mu_s at v = vt and
//   falls toward mu_d above it.
// The force acts on the foot at the contact point, the lowest point of the sphere. World frame:
// y = normal (up), x and z tangential.

#include <Eigen/Core>

#include <legbench/plant/leg_parameters.h>

namespace legbench::plant {

// The ground: the plane y = height_m. On a treadmill its surface moves toward world -X at
// treadmill_speed_mps (0 = still ground).
struct GroundPlane {
  double height_m = -0.95;
  double treadmill_speed_mps = 0.0;

  Eigen::Vector3d surface_velocity_mps() const { return {-treadmill_speed_mps, 0.0, 0.0}; }
};

struct SphereContact {
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();  // on the foot, world frame, applied at point_m
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();  // lowest point of the sphere (world)
  Eigen::Vector3d slip_velocity_mps = Eigen::Vector3d::Zero();  // of point_m relative to the belt, y = 0
  double penetration_m = 0.0;        // depth below the plane, <= 0 when clear of the ground
  double penetration_rate_mps = 0.0;
  double normal_force_N = 0.0;       // = force_N.y()
  bool in_contact = false;           // normal force > 0
};

// mu(v): the regularised Coulomb (Stribeck) + viscous coefficient multiplying f_n, v >= 0.
double friction_coefficient(const ContactParameters& p, double slip_speed_mps);

// Force on one sphere of radius p.sphere_radius_m centred at center_m, moving with center_velocity_mps
// and spinning at angular_velocity_radps (world frame; the spin adds omega x (point - centre) to the
// slip). Allocation-free, no exceptions.
SphereContact sphere_ground_contact(const ContactParameters& p, const GroundPlane& ground,
                                    const Eigen::Vector3d& center_m,
                                    const Eigen::Vector3d& center_velocity_mps,
                                    const Eigen::Vector3d& angular_velocity_radps = Eigen::Vector3d::Zero());

}  // namespace legbench::plant
