#include <legbench/plant/leg_model.h>

#include <numbers>
#include <stdexcept>

namespace legbench::plant {

Eigen::Matrix3d cylinder_inertia(double mass_kg, double radius_m, double length_m, int axis) {
  const double axial = mass_kg * radius_m * radius_m / 2.0;
  const double transverse = mass_kg * (3.0 * radius_m * radius_m + length_m * length_m) / 12.0;
  Eigen::Matrix3d inertia = Eigen::Vector3d::Constant(transverse).asDiagonal();
  inertia(axis, axis) = axial;
  return inertia;
}

LegModel LegModel::build(const LegParameters& p) {
  for (double m : p.masses_kg) {
    if (!(m > 0.0)) throw std::invalid_argument("LegModel: every link mass must be > 0 kg");
  }
  if (!(p.l1_m > 0.0) || !(p.d3_m > 0.0)) throw std::invalid_argument("LegModel: l1 and d3 must be > 0 m");
  if (!(p.friction_velocity_scale_radps > 0.0)) {
    throw std::invalid_argument("LegModel: friction_velocity_scale_radps must be > 0 rad/s");
  }

  LegModel model;
  model.parameters = p;
  constexpr double kQuarterTurn = std::numbers::pi / 2.0;
  model.dh = {DhRow{0.0, 0.0, 0.0}, DhRow{0.0, p.l1_m, 0.0}, DhRow{kQuarterTurn, 0.0, 0.0}};
  model.toe_d_m = p.d3_m;

  const std::array<Eigen::Vector3d, kJointCount> default_coms{
      Eigen::Vector3d(p.l1_m / 2.0, 0.0, 0.0), Eigen::Vector3d(0.0, -p.d3_m / 2.0, 0.0),
      Eigen::Vector3d(0.0, 0.0, p.d3_m / 2.0)};
  // Long axes: shank x1 (length l1), yoke y2 (length d3), foot z3 (length d3).
  const std::array<int, kJointCount> long_axis{0, 1, 2};
  const std::array<double, kJointCount> length{p.l1_m, p.d3_m, p.d3_m};

  for (int i = 0; i < kJointCount; ++i) {
    LinkInertial& link = model.links[i];
    link.mass_kg = p.masses_kg[i];
    link.com_m = p.coms_m ? (*p.coms_m)[i] : default_coms[i];
    link.inertia_kgm2 = p.inertias_kgm2
                            ? (*p.inertias_kgm2)[i]
                            : cylinder_inertia(p.masses_kg[i], p.link_radius_m, length[i], long_axis[i]);
  }
  model.parameters.coms_m = std::array<Eigen::Vector3d, kJointCount>{
      model.links[0].com_m, model.links[1].com_m, model.links[2].com_m};
  model.parameters.inertias_kgm2 = std::array<Eigen::Matrix3d, kJointCount>{
      model.links[0].inertia_kgm2, model.links[1].inertia_kgm2, model.links[2].inertia_kgm2};
  return model;
}

}  // namespace legbench::plant
