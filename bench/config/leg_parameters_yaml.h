#pragma once
// Applies a `parameters:` YAML map onto LegParameters. Every key is checked (unknown keys, types, sizes,
// physical ranges); errors are ConfigError "FILE:LINE:COL: parameters.key: message". SI units, the unit in
// each key's name:
//
//   l1_m, d3_m, thigh_length_m, link_radius_m: > 0
//   masses_kg: [m1, m2, m3], each > 0
//   coms_m: [[x, y, z] x 3], each in its own link frame
//   inertias_kgm2: 3 entries, each a 3x3 list of rows or its diagonal [Ixx, Iyy, Izz]; about the COM, in the
//                  link frame; symmetric, principal moments > 0 and obeying the triangle inequality
//   viscous_friction_Nms_per_rad, coulomb_friction_Nm: [b1, b2, b3], each >= 0
//   friction_velocity_scale_radps: > 0
//   gravity_mps2: >= 0 (magnitude)
//   reflected_inertia: true | false: the drives' (J_rotor + J_gear) N^2 from drives.yaml on the mass
//                      matrix diagonal (or reflected_inertia_kgm2: [J1, J2, J3] explicitly; not both)
//   contact: {sphere_radius_m, heel_center_frame3_m, toe_center_frame3_m, stiffness_N_per_m1_5,
//             dissipation_s_per_m, static_friction, dynamic_friction, viscous_friction_s_per_m,
//             transition_velocity_mps}

#include <string>

#include <yaml-cpp/yaml.h>

#include <legbench/plant/drive_parameters.h>
#include <legbench/plant/leg_parameters.h>

namespace legbench::config {

// What the map asked for beyond plain numbers.
struct LegParameterOverrides {
  bool reflected_inertia = false;  // reflected_inertia: true was given
};

// `node` is the value of the `parameters` key (key path `path`, normally "parameters"). Keys that are
// absent keep the values already in `parameters`.
LegParameterOverrides apply_leg_parameters(const std::string& file, const YAML::Node& node, const std::string& path,
                                           const plant::DriveSet& drives, plant::LegParameters& parameters);

// A file whose top-level `parameters:` map (the keys above) is applied over `base`: how an emulated leg
// is made to differ from the model the daemon uses (`legbench run --plant FILE`). ConfigError naming
// the file, line and key.
plant::LegParameters load_leg_overrides(const std::string& file, const plant::LegParameters& base,
                                        const plant::DriveSet& drives);
// The same from the file's text (a run request carries it): errors name `display_name`.
plant::LegParameters parse_leg_overrides(const std::string& text, const std::string& display_name,
                                         const plant::LegParameters& base, const plant::DriveSet& drives);

}  // namespace legbench::config
