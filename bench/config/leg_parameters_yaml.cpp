#include <legbench/bench/config/leg_parameters_yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>

#include <legbench/bench/config/yaml_location.h>
#include <legbench/plant/number_text.h>

namespace legbench::config {

namespace {

using plant::kJointCount;
using plant::number_text;

enum class Sign { positive, non_negative, any };

void check_sign(const std::string& file, const YAML::Node& node, const std::string& path, double value, Sign sign) {
  if (sign == Sign::positive && !(value > 0.0)) {
    fail_at(file, node, path, "must be > 0 (got " + number_text(value) + ")");
  }
  if (sign == Sign::non_negative && !(value >= 0.0)) {
    fail_at(file, node, path, "must be >= 0 (got " + number_text(value) + ")");
  }
}

double scalar(const YamlMap& map, const char* key, Sign sign) {
  const YAML::Node node = map.get(key);
  const double value = to_number(map.file(), node, map.path(key));
  check_sign(map.file(), node, map.path(key), value, sign);
  return value;
}

// [a, b, c]: one value per joint/link; errors at the offending item.
plant::JointVector triple(const YamlMap& map, const char* key, Sign sign) {
  const std::vector<YAML::Node> items = to_sequence(map.file(), map.get(key), map.path(key), kJointCount);
  plant::JointVector out;
  for (int i = 0; i < kJointCount; ++i) {
    out[i] = to_number(map.file(), items[i], map.path(key));
    check_sign(map.file(), items[i], map.path(key), out[i], sign);
  }
  return out;
}

Eigen::Vector3d vector3(const std::string& file, const YAML::Node& node, const std::string& path) {
  const std::vector<double> v = to_numbers(file, node, path, 3);
  return {v[0], v[1], v[2]};
}

Eigen::Matrix3d inertia_entry(const std::string& file, const YAML::Node& node, const std::string& path) {
  const std::vector<YAML::Node> rows = to_sequence(file, node, path, std::nullopt);
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  if (rows.size() == 3 && rows[0].IsScalar()) {  // [Ixx, Iyy, Izz]
    for (int i = 0; i < 3; ++i) inertia(i, i) = to_number(file, rows[i], path);
  } else if (rows.size() == 3 && rows[0].IsSequence()) {  // [[Ixx, Ixy, Ixz], [..], [..]]
    for (int r = 0; r < 3; ++r) {
      const std::vector<double> row = to_numbers(file, rows[r], path, 3);
      for (int c = 0; c < 3; ++c) inertia(r, c) = row[c];
    }
  } else {
    fail_at(file, node, path, "each inertia is [Ixx, Iyy, Izz] or a 3x3 list of rows [[..], [..], [..]]");
  }
  const double scale = inertia.cwiseAbs().maxCoeff();
  if (!(inertia - inertia.transpose()).isZero(1e-9 * std::max(scale, 1e-300))) {
    fail_at(file, node, path, "inertia matrix must be symmetric");
  }
  const Eigen::Vector3d principal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia).eigenvalues();
  if (!(principal.minCoeff() > 0.0)) {
    fail_at(file, node, path,
            "principal moments of inertia must be > 0 (smallest " + number_text(principal.minCoeff()) + ")");
  }
  const double tolerance = 1e-9 * principal.sum();
  for (int i = 0; i < 3; ++i) {
    if (principal[i] > principal.sum() - principal[i] + tolerance) {
      fail_at(file, node, path,
              "principal moments must obey the triangle inequality (a rigid body has I1 <= I2 + I3): " +
                  number_text(principal[0]) + ", " + number_text(principal[1]) + ", " + number_text(principal[2]));
    }
  }
  return inertia;
}

void apply_contact(const std::string& file, const YAML::Node& node, const std::string& path,
                   plant::ContactParameters& c) {
  const YamlMap map(file, node, path,
                    {"sphere_radius_m", "heel_center_frame3_m", "toe_center_frame3_m", "stiffness_N_per_m1_5",
                     "dissipation_s_per_m", "static_friction", "dynamic_friction", "viscous_friction_s_per_m",
                     "transition_velocity_mps"});
  if (map.has("sphere_radius_m")) c.sphere_radius_m = scalar(map, "sphere_radius_m", Sign::positive);
  if (map.has("heel_center_frame3_m")) c.heel_center_frame3_m = vector3(file, map.get("heel_center_frame3_m"), map.path("heel_center_frame3_m"));
  if (map.has("toe_center_frame3_m")) c.toe_center_frame3_m = vector3(file, map.get("toe_center_frame3_m"), map.path("toe_center_frame3_m"));
  if (map.has("stiffness_N_per_m1_5")) c.stiffness_N_per_m1_5 = scalar(map, "stiffness_N_per_m1_5", Sign::positive);
  if (map.has("dissipation_s_per_m")) c.dissipation_s_per_m = scalar(map, "dissipation_s_per_m", Sign::non_negative);
  if (map.has("static_friction")) c.static_friction = scalar(map, "static_friction", Sign::non_negative);
  if (map.has("dynamic_friction")) c.dynamic_friction = scalar(map, "dynamic_friction", Sign::non_negative);
  if (map.has("viscous_friction_s_per_m")) c.viscous_friction_s_per_m = scalar(map, "viscous_friction_s_per_m", Sign::non_negative);
  // Friction coefficients of real soles are below 2; a stiff ground above 1e9 N/m^1.5 or a friction of
  // 1e12 is a plant the solver cannot step at 2 kHz (it ends in NaN), not a floor.
  for (const char* key : {"static_friction", "dynamic_friction"}) {
    if (map.has(key) && map.number(key) > 5.0) map.fail(key, "must be at most 5 (got " + number_text(map.number(key)) + ")");
  }
  if (c.viscous_friction_s_per_m > 100.0) map.fail("viscous_friction_s_per_m", "must be at most 100 s/m");
  if (c.stiffness_N_per_m1_5 > 1e9) map.fail("stiffness_N_per_m1_5", "must be at most 1e9 N/m^1.5");
  if (map.has("transition_velocity_mps")) c.transition_velocity_mps = scalar(map, "transition_velocity_mps", Sign::positive);
  if (c.dynamic_friction > c.static_friction) {
    const char* key = map.has("dynamic_friction") ? "dynamic_friction" : "static_friction";
    map.fail(key, "dynamic_friction (" + number_text(c.dynamic_friction) + ") must not exceed static_friction (" +
                      number_text(c.static_friction) + ")");
  }
}

}  // namespace

LegParameterOverrides apply_leg_parameters(const std::string& file, const YAML::Node& node, const std::string& path,
                                           const plant::DriveSet& drives, plant::LegParameters& p) {
  const YamlMap map(file, node, path,
                    {"l1_m", "d3_m", "thigh_length_m", "masses_kg", "link_radius_m", "coms_m", "inertias_kgm2",
                     "viscous_friction_Nms_per_rad", "coulomb_friction_Nm", "friction_velocity_scale_radps",
                     "gravity_mps2", "reflected_inertia", "reflected_inertia_kgm2", "contact"});
  LegParameterOverrides overrides;
  if (map.has("l1_m")) p.l1_m = scalar(map, "l1_m", Sign::positive);
  if (map.has("d3_m")) p.d3_m = scalar(map, "d3_m", Sign::positive);
  if (map.has("thigh_length_m")) p.thigh_length_m = scalar(map, "thigh_length_m", Sign::positive);
  if (map.has("link_radius_m")) p.link_radius_m = scalar(map, "link_radius_m", Sign::positive);
  if (map.has("masses_kg")) {
    const plant::JointVector m = triple(map, "masses_kg", Sign::positive);
    for (int i = 0; i < kJointCount; ++i) p.masses_kg[i] = m[i];
  }
  if (map.has("coms_m")) {
    const std::vector<YAML::Node> items = to_sequence(file, map.get("coms_m"), map.path("coms_m"), kJointCount);
    std::array<Eigen::Vector3d, kJointCount> coms;
    for (int i = 0; i < kJointCount; ++i) coms[i] = vector3(file, items[i], map.path("coms_m"));
    p.coms_m = coms;
  }
  if (map.has("inertias_kgm2")) {
    const std::vector<YAML::Node> items =
        to_sequence(file, map.get("inertias_kgm2"), map.path("inertias_kgm2"), kJointCount);
    std::array<Eigen::Matrix3d, kJointCount> inertias;
    for (int i = 0; i < kJointCount; ++i) inertias[i] = inertia_entry(file, items[i], map.path("inertias_kgm2"));
    p.inertias_kgm2 = inertias;
  }
  if (map.has("viscous_friction_Nms_per_rad")) {
    p.viscous_friction_Nms_per_rad = triple(map, "viscous_friction_Nms_per_rad", Sign::non_negative);
  }
  if (map.has("coulomb_friction_Nm")) p.coulomb_friction_Nm = triple(map, "coulomb_friction_Nm", Sign::non_negative);
  if (map.has("friction_velocity_scale_radps")) {
    p.friction_velocity_scale_radps = scalar(map, "friction_velocity_scale_radps", Sign::positive);
  }
  if (map.has("gravity_mps2")) {
    // 0 (a bench on its side) to 5 g: beyond that no prosthesis is tested, and the plant's solver is not
    // made for it (1e10 m/s^2 ends in a NaN inertia matrix).
    p.gravity_mps2 = scalar(map, "gravity_mps2", Sign::non_negative);
    if (p.gravity_mps2 > 50.0) map.fail("gravity_mps2", "must be at most 50 m/s^2 (got " + number_text(p.gravity_mps2) + ")");
  }
  if (map.has("reflected_inertia") && map.has("reflected_inertia_kgm2")) {
    fail_at(file, map.key_mark("reflected_inertia_kgm2"), map.path("reflected_inertia_kgm2"),
            "give either reflected_inertia (from drives.yaml) or reflected_inertia_kgm2, not both");
  }
  if (map.has("reflected_inertia")) {
    overrides.reflected_inertia = *map.optional_bool("reflected_inertia");
    p.reflected_inertia_kgm2 =
        overrides.reflected_inertia ? plant::reflected_inertias_kgm2(drives) : plant::JointVector::Zero();
  }
  if (map.has("reflected_inertia_kgm2")) {
    p.reflected_inertia_kgm2 = triple(map, "reflected_inertia_kgm2", Sign::non_negative);
  }
  if (map.has("contact")) apply_contact(file, map.get("contact"), map.path("contact"), p.contact);
  return overrides;
}

namespace {
plant::LegParameters apply_overrides(const std::string& file, const YAML::Node& root, const plant::LegParameters& base,
                                     const plant::DriveSet& drives) {
  const YamlMap map(file, root, "", {"parameters"});
  if (!map.has("parameters")) fail_at(file, root, "parameters", "missing: the leg parameters to change (a map)");
  plant::LegParameters leg = base;
  (void)apply_leg_parameters(file, map.get("parameters"), "parameters", drives, leg);
  return leg;
}
}  // namespace

plant::LegParameters load_leg_overrides(const std::string& file, const plant::LegParameters& base,
                                        const plant::DriveSet& drives) {
  return apply_overrides(file, load_yaml_file(file, file), base, drives);
}

plant::LegParameters parse_leg_overrides(const std::string& text, const std::string& display_name,
                                         const plant::LegParameters& base, const plant::DriveSet& drives) {
  return apply_overrides(display_name, parse_yaml(text, display_name), base, drives);
}

}  // namespace legbench::config
