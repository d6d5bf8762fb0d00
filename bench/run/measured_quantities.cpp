#include <legbench/bench/run/measured_quantities.h>

#include <optional>

#include <legbench/bench/run/drive_probe.h>
#include <legbench/bench/run/drive_profile.h>

namespace legbench::bench {

namespace {

constexpr std::string_view kCurrentNotMeasured = "the motor current is not measured";
constexpr std::string_view kTemperatureNotRead = "the motor temperature is not read";

std::string node_prefix(int joint, int node, config::DriveProfileKind profile) {
  return std::string(plant::kJointNames[static_cast<std::size_t>(joint)]) + " (node " + std::to_string(node) +
         ", profile " + std::string(config::to_string(profile)) + "): ";
}

// The joint a line is about: its first word, followed by " (node ".
std::optional<int> joint_of(std::string_view line) {
  for (int j = 0; j < plant::kJointCount; ++j) {
    const std::string prefix = std::string(plant::kJointNames[static_cast<std::size_t>(j)]) + " (node ";
    if (line.starts_with(prefix)) return j;
  }
  return std::nullopt;
}

// "optional object 3201h:02 " for the profiles' temperature object (drive_probe.cpp's wording).
bool names_missing_temperature_object(std::string_view line) {
  for (const ProfileObject& object : profile_objects()) {
    if (object.feature != DriveFeature::temperature) continue;
    if (line.find("optional object " + object_text(object.object) + " ") != std::string_view::npos) return true;
  }
  return false;
}

}  // namespace

void MeasuredQuantities::take_profile(int joint, config::DriveProfileKind profile) {
  if (measures_current(profile)) return;  // the profiles without a current object have no temperature one either
  current[static_cast<std::size_t>(joint)] = false;
  temperature[static_cast<std::size_t>(joint)] = false;
}

bool MeasuredQuantities::take_feature_off_line(std::string_view line) {
  const std::optional<int> joint = joint_of(line);
  if (!joint) return false;
  const auto j = static_cast<std::size_t>(*joint);
  if (line.find(kCurrentNotMeasured) != std::string_view::npos) {
    current[j] = false;
    return true;
  }
  if (line.find(kTemperatureNotRead) != std::string_view::npos || names_missing_temperature_object(line)) {
    temperature[j] = false;
    return true;
  }
  return false;
}

std::string current_not_measured_line(int joint, int node, config::DriveProfileKind profile) {
  return node_prefix(joint, node, profile) + std::string(kCurrentNotMeasured) +
         " (no standard object): current checks not measured, the current column 0";
}

std::string temperature_not_read_line(int joint, int node, config::DriveProfileKind profile) {
  return node_prefix(joint, node, profile) + std::string(kTemperatureNotRead) +
         " (no standard object): temperature checks not measured";
}

}  // namespace legbench::bench
