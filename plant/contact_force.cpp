#include <legbench/plant/contact_force.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace legbench::plant {

double friction_coefficient(const ContactParameters& p, double slip_speed_mps) {
  const double v = std::abs(slip_speed_mps);
  const double vrel = v / p.transition_velocity_mps;
  return std::min(vrel, 1.0) *
             (p.dynamic_friction + 2.0 * (p.static_friction - p.dynamic_friction) / (1.0 + vrel * vrel)) +
         p.viscous_friction_s_per_m * v;
}

SphereContact sphere_ground_contact(const ContactParameters& p, const GroundPlane& ground,
                                    const Eigen::Vector3d& center_m,
                                    const Eigen::Vector3d& center_velocity_mps,
                                    const Eigen::Vector3d& angular_velocity_radps) {
  SphereContact c;
  const Eigen::Vector3d to_point(0.0, -p.sphere_radius_m, 0.0);
  c.point_m = center_m + to_point;
  c.penetration_m = ground.height_m - c.point_m.y();
  // The lowest point's material velocity; omega x (-r Y) has no y component, so the rate is the centre's.
  const Eigen::Vector3d point_velocity = center_velocity_mps + angular_velocity_radps.cross(to_point);
  c.penetration_rate_mps = -point_velocity.y();
  c.slip_velocity_mps = point_velocity - ground.surface_velocity_mps();
  c.slip_velocity_mps.y() = 0.0;
  if (!(c.penetration_m > 0.0)) return c;

  const double x = c.penetration_m;
  const double fn = p.stiffness_N_per_m1_5 * x * std::sqrt(x) *
                    (1.0 + 1.5 * p.dissipation_s_per_m * c.penetration_rate_mps);
  if (!(fn > 0.0)) return c;  // separating faster than the dissipation allows: no pull

  c.normal_force_N = fn;
  c.in_contact = true;
  c.force_N.y() = fn;
  const double v = c.slip_velocity_mps.norm();
  if (v > 0.0) {
    const double ft = fn * friction_coefficient(p, v);
    c.force_N.x() = -ft * c.slip_velocity_mps.x() / v;
    c.force_N.z() = -ft * c.slip_velocity_mps.z() / v;
  }
  return c;
}

}  // namespace legbench::plant
