#include <legbench/bench/config/drive_data.h>

#include <cmath>
#include <map>
#include <numbers>
#include <string>

#include <legbench/bench/config/yaml_location.h>
#include <legbench/plant/number_text.h>

namespace legbench::config {

namespace {

using plant::DriveSet;

constexpr double kRpmToRadps = 2.0 * std::numbers::pi / 60.0;
constexpr double kGcm2ToKgm2 = 1e-7;

// A number within [min, max], in the file's unit. The ranges are those of small brushed DC drives of
// the maxon kind a prosthesis carries, wide enough for any of them: every one of these numbers sets a
// time constant, a rate or a limit of the emulator's physics and the master's scaling, and a 1e-300 or
// a 1e300 there is a cascade that never settles or a ramp that never ends, not a drive.
double within(const YamlMap& map, const char* key, double min, double max) {
  const double value = map.number(key);
  if (!(value >= min && value <= max)) {
    map.fail(key, "must be from " + plant::number_text(min) + " to " + plant::number_text(max) + " (got " +
                      map.get(key).Scalar() + ")");
  }
  return value;
}

double efficiency(const YamlMap& map, const char* key) {
  const double value = map.number(key);
  if (!(value > 0.0 && value <= 1.0)) map.fail(key, "must be in (0, 1] (got " + map.get(key).Scalar() + ")");
  return value;
}

plant::MotorParameters read_motor(const YamlMap& m, const std::string& id) {
  plant::MotorParameters motor;
  motor.id = id;
  motor.name = m.string("name");
  motor.nominal_voltage_V = within(m, "nominal_voltage_V", 1.0, 100.0);
  motor.nominal_torque_Nm = within(m, "nominal_torque_mNm", 0.1, 1e4) * 1e-3;
  motor.stall_torque_Nm = within(m, "stall_torque_mNm", 0.1, 1e5) * 1e-3;
  motor.torque_constant_Nm_per_A = within(m, "torque_constant_mNm_per_A", 0.1, 1e4) * 1e-3;
  motor.speed_constant_radps_per_V = within(m, "speed_constant_rpm_per_V", 0.1, 1e5) * kRpmToRadps;
  motor.terminal_resistance_ohm = within(m, "terminal_resistance_ohm", 1e-3, 1e3);
  motor.terminal_inductance_H = m.has("terminal_inductance_mH") ? within(m, "terminal_inductance_mH", 0.0, 100.0) * 1e-3 : 0.0;
  motor.rotor_inertia_kgm2 = within(m, "rotor_inertia_gcm2", 1e-3, 1e5) * kGcm2ToKgm2;
  motor.nominal_current_A = within(m, "nominal_current_A", 1e-3, 100.0);
  motor.max_speed_radps = within(m, "max_speed_rpm", 10.0, 1e5) * kRpmToRadps;
  if (motor.stall_torque_Nm < motor.nominal_torque_Nm) {
    m.fail("stall_torque_mNm", "must not be below nominal_torque_mNm");
  }
  // k_n k_M = 1 in SI; maxon lists both, so a mismatch is a typo or a unit slip (Nm/A written as mNm/A).
  const double product = motor.speed_constant_radps_per_V * motor.torque_constant_Nm_per_A;
  if (std::abs(product - 1.0) > 0.03) {
    m.fail("speed_constant_rpm_per_V",
           "disagrees with torque_constant_mNm_per_A: their product must be 30000/pi = 9549 rpm/V x mNm/A "
           "within 3% (got " + std::to_string(product * 60000.0 / (2.0 * std::numbers::pi)) + ")");
  }
  return motor;
}

plant::GearheadParameters read_gearhead(const YamlMap& g, const std::string& id) {
  plant::GearheadParameters gear;
  gear.id = id;
  gear.name = g.string("name");
  gear.ratio = within(g, "ratio", 1.0, 1e4);
  const long long stages = to_integer(g.file(), g.require("stages"), g.path("stages"));
  if (stages < 1 || stages > 10) g.fail("stages", "must be 1 to 10");
  gear.stages = static_cast<int>(stages);
  gear.efficiency = efficiency(g, "efficiency");
  gear.mass_inertia_kgm2 = within(g, "mass_inertia_gcm2", 0.0, 1e5) * kGcm2ToKgm2;
  gear.max_continuous_torque_Nm = within(g, "max_continuous_torque_Nm", 1e-3, 1e4);
  gear.max_intermittent_torque_Nm = within(g, "max_intermittent_torque_Nm", 1e-3, 1e4);
  gear.max_input_speed_radps = within(g, "max_input_speed_rpm", 10.0, 1e5) * kRpmToRadps;
  return gear;
}

plant::EncoderParameters read_encoder(const YamlMap& e, const std::string& id) {
  plant::EncoderParameters encoder;
  encoder.id = id;
  encoder.name = e.string("name");
  const long long cpt = to_integer(e.file(), e.require("counts_per_turn"), e.path("counts_per_turn"));
  const long long quad =
      to_integer(e.file(), e.require("quadrature_counts_per_turn"), e.path("quadrature_counts_per_turn"));
  if (cpt < 1 || cpt > (1 << 24)) e.fail("counts_per_turn", "must be 1 to 16777216");
  if (quad < cpt || quad > 4 * cpt) e.fail("quadrature_counts_per_turn", "must be 1 to 4 times counts_per_turn");
  encoder.counts_per_turn = static_cast<int>(cpt);
  encoder.quadrature_counts_per_turn = static_cast<int>(quad);
  return encoder;
}

plant::LinkageParameters read_linkage(const std::string& file, const YAML::Node& node, const std::string& path,
                                      const std::string& id) {
  const YamlMap head(file, node, path, {"type", "lead_mm", "lever_arm_mm", "ratio", "efficiency"});
  const std::string type = head.string("type");
  plant::LinkageParameters linkage;
  linkage.id = id;
  if (type == "ball_screw_lever") {
    const YamlMap l(file, node, path, {"type", "lead_mm", "lever_arm_mm", "efficiency"});
    linkage.type = plant::LinkageType::ball_screw_lever;
    linkage.lead_m = within(l, "lead_mm", 0.1, 100.0) * 1e-3;
    linkage.lever_arm_m = within(l, "lever_arm_mm", 1.0, 1000.0) * 1e-3;
    linkage.efficiency = efficiency(l, "efficiency");
  } else if (type == "gear_stage") {
    const YamlMap l(file, node, path, {"type", "ratio", "efficiency"});
    linkage.type = plant::LinkageType::gear_stage;
    linkage.ratio = within(l, "ratio", 0.01, 100.0);
    linkage.efficiency = efficiency(l, "efficiency");
  } else {
    head.fail("type", "expected ball_screw_lever or gear_stage, got '" + type + "'");
  }
  return linkage;
}

// A map of named parts: name -> (value node, path).
template <typename Part, typename Reader>
std::map<std::string, Part> read_parts(const YamlMap& root, const char* key, Reader reader) {
  const YAML::Node node = root.require(key);
  if (!node.IsMap()) fail_at(root.file(), node, root.path(key), "expected a map of named parts, got " + describe_node(node));
  std::map<std::string, Part> parts;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string name = to_string(root.file(), it->first, root.path(key));
    const std::string path = join_key_path(root.path(key), name);
    if (parts.count(name) != 0) fail_at(root.file(), it->first, path, "duplicate part name");
    parts.emplace(name, reader(root.file(), it->second, path, name));
  }
  return parts;
}

template <typename Part>
const Part& pick(const YamlMap& drive, const char* key, const std::map<std::string, Part>& parts, const char* kind) {
  const std::string name = drive.string(key);
  const auto it = parts.find(name);
  if (it == parts.end()) {
    std::vector<std::string> names;
    for (const auto& [n, part] : parts) names.push_back(n);
    std::string message = "no " + std::string(kind) + " named '" + name + "'";
    if (const auto suggestion = closest_key(name, names)) message += " (did you mean '" + *suggestion + "'?)";
    drive.fail(key, message);
  }
  return it->second;
}

}  // namespace

DriveSet parse_drive_data(const std::string& yaml_text, const std::string& display_name) {
  const YAML::Node document = parse_yaml(yaml_text, display_name);
  const YamlMap root(display_name, document, "", {"motors", "gearheads", "encoders", "linkages", "drives"});

  const auto motors = read_parts<plant::MotorParameters>(
      root, "motors", [](const std::string& file, const YAML::Node& node, const std::string& path, const std::string& id) {
        return read_motor(YamlMap(file, node, path,
                                  {"name", "nominal_voltage_V", "nominal_torque_mNm", "stall_torque_mNm",
                                   "torque_constant_mNm_per_A", "speed_constant_rpm_per_V", "terminal_resistance_ohm",
                                   "terminal_inductance_mH", "rotor_inertia_gcm2", "nominal_current_A", "max_speed_rpm"}),
                          id);
      });
  const auto gearheads = read_parts<plant::GearheadParameters>(
      root, "gearheads", [](const std::string& file, const YAML::Node& node, const std::string& path, const std::string& id) {
        return read_gearhead(YamlMap(file, node, path,
                                     {"name", "ratio", "stages", "efficiency", "mass_inertia_gcm2",
                                      "max_continuous_torque_Nm", "max_intermittent_torque_Nm", "max_input_speed_rpm"}),
                             id);
      });
  const auto encoders = read_parts<plant::EncoderParameters>(
      root, "encoders", [](const std::string& file, const YAML::Node& node, const std::string& path, const std::string& id) {
        return read_encoder(YamlMap(file, node, path, {"name", "counts_per_turn", "quadrature_counts_per_turn"}), id);
      });
  const auto linkages = read_parts<plant::LinkageParameters>(root, "linkages", read_linkage);

  const YamlMap drives(display_name, root.require("drives"), "drives", {"knee", "ankle_pf", "ankle_ie"});
  DriveSet out;
  for (int i = 0; i < plant::kJointCount; ++i) {
    const char* joint = plant::kJointNames[i];
    const YamlMap d(display_name, drives.require(joint, "every joint needs a drive"), drives.path(joint),
                    {"motor", "gearhead", "linkage", "encoder", "output_current_limit_A"});
    out[i].joint = joint;
    out[i].motor = pick(d, "motor", motors, "motor");
    out[i].gearhead = pick(d, "gearhead", gearheads, "gearhead");
    out[i].linkage = pick(d, "linkage", linkages, "linkage");
    out[i].encoder = pick(d, "encoder", encoders, "encoder");
    if (d.has("output_current_limit_A")) {
      out[i].output_current_limit_A = within(d, "output_current_limit_A", 1e-3, 200.0);
      if (out[i].output_current_limit_A < out[i].motor.nominal_current_A) {
        d.fail("output_current_limit_A", "must not be below the motor's nominal current (" +
                                             d.get("output_current_limit_A").Scalar() + " A < " +
                                             plant::number_text(out[i].motor.nominal_current_A) + " A)");
      }
    }
  }
  return out;
}

DriveSet load_drive_data(const std::filesystem::path& path) {
  const std::string name = path.string();
  return parse_drive_data(read_config_file(path, name), name);
}

const DriveSet& default_drive_data() {
  static const DriveSet drives = parse_drive_data(kEmbeddedDriveData, kEmbeddedDriveDataName);
  return drives;
}

}  // namespace legbench::config
