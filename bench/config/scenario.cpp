#include <legbench/bench/config/scenario.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include <legbench/bench/config/drive_data.h>
#include <legbench/bench/config/leg_parameters_yaml.h>
#include <legbench/bench/config/text_checks.h>
#include <legbench/bench/config/yaml_location.h>
#include <legbench/plant/leg_model.h>
#include <legbench/plant/number_text.h>

namespace legbench::config {

namespace {

using plant::number_text;
using plant::TrajectoryMode;
using plant::ViaPoint;
using plant::ViaPointTrajectory;

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kMaxSamples = 1.0e7;
constexpr double kMinViaPointSpacing_s = 1e-3;
// The loaded hip's axis: a whole body on one leg at most; stiffer or more damped than a bench's axis
// asks the plant's integrator for ever smaller steps (a run that never ends in lockstep).
constexpr double kMaxLoadMass_kg = 200.0;
constexpr double kMaxAxisStiffness_N_per_m = 1e6;
constexpr double kMaxAxisDamping_Ns_per_m = 1e5;
// A gait cycle of a minute covers slow movements (sit-to-stand).
constexpr double kMaxCycle_s = 60.0;
constexpr double kAbsoluteZero_C = -273.15;

TrajectoryMode parse_mode(const std::string& file, const YAML::Node& node, const std::string& path) {
  const std::string text = to_string(file, node, path);
  if (text == "cubic_rest") return TrajectoryMode::cubic_rest;
  if (text == "periodic_spline") return TrajectoryMode::periodic_spline;
  std::string message = "unknown trajectory mode '" + text + "' (expected cubic_rest or periodic_spline";
  if (const auto s = closest_key(text, {"cubic_rest", "periodic_spline"})) message += "; did you mean '" + *s + "'?";
  fail_at(file, node, path, message + ")");
}

// How to read and check the values of one via-point path.
struct PathSpec {
  double scale = 1.0;                // value in the file -> SI (degrees -> radians)
  std::optional<double> min_value;   // in file units
  std::optional<double> max_value;
  std::string what = "value";        // "angle" ...
  std::string unit;                  // " deg" ...
  std::string range_owner;           // "the knee's range"
  bool check_curve = true;           // periodic_spline: the curve between via-points must stay in range
};

std::string range_text(const PathSpec& spec) {
  return number_text(*spec.min_value) + " .. " + number_text(*spec.max_value) + spec.unit;
}

// A path: [[t, v], ...] or {mode: ..., points: [[t, v], ...]}.
ViaPointTrajectory parse_path(const std::string& file, const YAML::Node& node, const std::string& path,
                              TrajectoryMode default_mode, double cycle_s, const PathSpec& spec) {
  TrajectoryMode mode = default_mode;
  YAML::Node points_node = node;
  if (node.IsDefined() && node.IsMap()) {
    const YamlMap map(file, node, path, {"mode", "points"});
    if (map.has("mode")) mode = parse_mode(file, map.get("mode"), map.path("mode"));
    points_node = map.require("points");
  } else if (!node.IsDefined() || !node.IsSequence()) {
    fail_at(file, node, path,
            "expected a list of [t_s, value] via-points (or {mode, points}), got " + describe_node(node));
  }

  const std::vector<YAML::Node> items = to_sequence(file, points_node, path);
  if (items.size() < 2) {
    fail_at(file, points_node, path, "a trajectory needs at least 2 via-points (got " + std::to_string(items.size()) + ")");
  }
  const double tolerance = 1e-9 * cycle_s;
  std::vector<ViaPoint> points;
  points.reserve(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    const YAML::Node& item = items[i];
    if (!item.IsSequence() || item.size() != 2) {
      fail_at(file, item, path, "each via-point is [t_s, value], got " + describe_node(item) +
                                    (item.IsSequence() ? " of " + std::to_string(item.size()) + " items" : ""));
    }
    const double t = to_number(file, item[0], path);
    const double value = to_number(file, item[1], path);
    if (i == 0 && std::abs(t) > tolerance) {
      fail_at(file, item[0], path, "first via-point must be at t = 0 (got " + number_text(t) + ")");
    }
    if (i > 0 && !(t > points.back().t_s)) {
      fail_at(file, item[0], path,
              "times must increase (" + number_text(t) + " after " + number_text(points.back().t_s) + ")");
    }
    // Closer via-points than this ask for speeds no drive has (and for steps below any SYNC period).
    if (i > 0 && t - points.back().t_s < kMinViaPointSpacing_s) {
      fail_at(file, item[0], path,
              "via-points must be at least " + number_text(kMinViaPointSpacing_s * 1e3) + " ms apart (" + number_text(t) +
                  " s is " + number_text(t - points.back().t_s) + " s after the one before)");
    }
    if (i + 1 == items.size() && std::abs(t - cycle_s) > tolerance) {
      fail_at(file, item[0], path,
              "last via-point must be at t = cycle_s = " + number_text(cycle_s) + " (got " + number_text(t) + ")");
    }
    if ((spec.min_value && value < *spec.min_value) || (spec.max_value && value > *spec.max_value)) {
      fail_at(file, item[1], path,
              spec.what + " " + number_text(value) + spec.unit + " at t = " + number_text(t) + " is outside " +
                  spec.range_owner + " " + range_text(spec));
    }
    points.push_back(ViaPoint{t, value * spec.scale});
  }
  if (mode == TrajectoryMode::periodic_spline && points.back().value != points.front().value) {
    fail_at(file, items.back()[1], path,
            "periodic_spline needs the last value equal to the first (" +
                number_text(points.front().value / spec.scale) + " vs " +
                number_text(points.back().value / spec.scale) + ")");
  }

  try {
    ViaPointTrajectory trajectory(std::move(points), mode, cycle_s);
    // A spline may overshoot between via-points: check the curve too.
    if (mode == TrajectoryMode::periodic_spline && spec.check_curve && (spec.min_value || spec.max_value)) {
      constexpr int kChecks = 4000;
      for (int k = 0; k <= kChecks; ++k) {
        const double t = cycle_s * k / kChecks;
        const double value = trajectory.sample(t).value / spec.scale;
        const double slack = 1e-9 * (1.0 + std::abs(value));
        if ((spec.min_value && value < *spec.min_value - slack) || (spec.max_value && value > *spec.max_value + slack)) {
          fail_at(file, points_node, path,
                  "the periodic_spline between the via-points leaves " + spec.range_owner + " " + range_text(spec) +
                      ": it reaches " + number_text(std::round(value * 1000.0) / 1000.0) + spec.unit + " near t = " +
                      number_text(std::round(t * 1000.0) / 1000.0) + " (add via-points or use cubic_rest)");
        }
      }
    }
    return trajectory;
  } catch (const std::invalid_argument& error) {
    fail_at(file, points_node, path, error.what());
  }
}

// The value of a path's first via-point (t = 0), where a start pose the bench refuses is written; the
// path itself when it has no such item (the parse has already refused that).
KeyLocation start_location(const std::string& file, const YAML::Node& path_node, const std::string& path) {
  YAML::Node points = path_node;
  if (points.IsMap() && points["points"]) points = points["points"];
  if (points.IsSequence() && points.size() > 0 && points[0].IsSequence() && points[0].size() == 2) {
    return {format_location(file, points[0][1].Mark()), path};
  }
  return {format_location(file, path_node.Mark()), path};
}

plant::JointTrajectory parse_joints(const YamlMap& trajectory, TrajectoryMode mode, double cycle_s,
                                    ScenarioLocations& locations) {
  const std::string& file = trajectory.file();
  const YamlMap joints(file, trajectory.require("joints"), trajectory.path("joints"),
                       {plant::kJointNames[0], plant::kJointNames[1], plant::kJointNames[2]});
  std::vector<ViaPointTrajectory> parsed;
  for (int i = 0; i < plant::kJointCount; ++i) {
    const char* joint = plant::kJointNames[i];
    PathSpec spec;
    spec.scale = kDegToRad;
    spec.min_value = kJointRangesDeg[i].min_deg;
    spec.max_value = kJointRangesDeg[i].max_deg;
    spec.what = "angle";
    spec.unit = " deg";
    spec.range_owner = std::string("the ") + joint + "'s range";
    parsed.push_back(parse_path(file, joints.require(joint, "every joint needs a trajectory"), joints.path(joint), mode,
                                cycle_s, spec));
    locations.joint_start[i] = start_location(file, joints.get(joint), joints.path(joint));
  }
  return plant::JointTrajectory(std::move(parsed[0]), std::move(parsed[1]), std::move(parsed[2]));
}

HipScenario parse_hip(const std::string& file, const YAML::Node& node, TrajectoryMode default_mode, double cycle_s) {
  const YamlMap hip(file, node, "hip",
                    {"mode", "trajectory_mode", "x_m", "y_m", "thigh_deg", "load_mass_kg", "weight_fraction",
                     "axis_stiffness_N_per_m", "axis_damping_Ns_per_m"});
  HipScenario out;
  if (hip.has("mode")) {
    const std::string mode = hip.string("mode");
    if (mode == "prescribed") {
      out.mode = HipMode::prescribed;
    } else if (mode == "loaded") {
      out.mode = HipMode::loaded;
    } else {
      std::string message = "unknown hip mode '" + mode + "' (expected prescribed or loaded";
      if (const auto s = closest_key(mode, {"prescribed", "loaded"})) message += "; did you mean '" + *s + "'?";
      hip.fail("mode", message + ")");
    }
  }
  TrajectoryMode mode = default_mode;
  if (hip.has("trajectory_mode")) mode = parse_mode(file, hip.get("trajectory_mode"), hip.path("trajectory_mode"));

  PathSpec metres;
  metres.unit = " m";
  if (hip.has("x_m")) out.trajectories.x_m = parse_path(file, hip.get("x_m"), hip.path("x_m"), mode, cycle_s, metres);
  if (hip.has("y_m")) out.trajectories.y_m = parse_path(file, hip.get("y_m"), hip.path("y_m"), mode, cycle_s, metres);
  if (hip.has("thigh_deg")) {
    PathSpec degrees;
    degrees.scale = kDegToRad;
    degrees.unit = " deg";
    out.trajectories.thigh_rad = parse_path(file, hip.get("thigh_deg"), hip.path("thigh_deg"), mode, cycle_s, degrees);
  }

  if (out.mode == HipMode::prescribed) {
    for (const char* key : {"load_mass_kg", "weight_fraction", "axis_stiffness_N_per_m", "axis_damping_Ns_per_m"}) {
      if (hip.has(key)) {
        fail_at(file, hip.key_mark(key), hip.path(key), "only used with hip mode: loaded (this hip is prescribed)");
      }
    }
    return out;
  }

  // Loaded: the vertical axis carries load_mass_kg and lets go by the weight fraction.
  const YAML::Node mass = hip.require("load_mass_kg", "hip mode loaded needs the mass the bench puts on the leg");
  out.load_mass_kg = to_number(file, mass, hip.path("load_mass_kg"));
  if (!(out.load_mass_kg > 0.0 && out.load_mass_kg <= kMaxLoadMass_kg)) {
    hip.fail("load_mass_kg", "must be > 0 and at most " + number_text(kMaxLoadMass_kg) + " kg (got " +
                                 number_text(out.load_mass_kg) + ")");
  }
  if (hip.has("weight_fraction")) {
    PathSpec fraction;
    fraction.min_value = 0.0;
    fraction.max_value = 1.0;
    fraction.what = "weight fraction";
    fraction.range_owner = "the range";
    fraction.check_curve = false;  // the loaded hip clamps w(t) to [0, 1]; a spline may overshoot
    out.trajectories.weight_fraction =
        parse_path(file, hip.get("weight_fraction"), hip.path("weight_fraction"), mode, cycle_s, fraction);
  }
  if (hip.has("axis_stiffness_N_per_m")) {
    out.axis_stiffness_N_per_m = hip.number("axis_stiffness_N_per_m");
    if (!(out.axis_stiffness_N_per_m > 0.0 && out.axis_stiffness_N_per_m <= kMaxAxisStiffness_N_per_m)) {
      hip.fail("axis_stiffness_N_per_m", "must be > 0 and at most " + number_text(kMaxAxisStiffness_N_per_m) + " N/m");
    }
  }
  out.axis_damping_Ns_per_m = 2.0 * std::sqrt(out.axis_stiffness_N_per_m * out.load_mass_kg);
  if (hip.has("axis_damping_Ns_per_m")) {
    out.axis_damping_Ns_per_m = hip.number("axis_damping_Ns_per_m");
    if (!(out.axis_damping_Ns_per_m >= 0.0 && out.axis_damping_Ns_per_m <= kMaxAxisDamping_Ns_per_m)) {
      hip.fail("axis_damping_Ns_per_m", "must be >= 0 and at most " + number_text(kMaxAxisDamping_Ns_per_m) + " N s/m");
    }
  }
  return out;
}

ContactScenario parse_contact(const std::string& file, const YAML::Node& node, ScenarioLocations& locations) {
  const YamlMap contact(file, node, "contact", {"ground_y_m", "treadmill_speed_mps"});
  ContactScenario out;
  // An absent speed (0) is never refused; the map is named for completeness.
  locations.treadmill_speed_mps = {format_location(file, contact.has("treadmill_speed_mps")
                                                             ? contact.get("treadmill_speed_mps").Mark()
                                                             : node.Mark()),
                                   contact.path("treadmill_speed_mps")};
  out.ground_y_m = contact.number("ground_y_m");
  locations.ground_y_m = {format_location(file, contact.get("ground_y_m").Mark()), contact.path("ground_y_m")};
  // World y = 0 is the hip's height; the leg reaches 0.87 m below it to the ankle (thigh + shank). A
  // ground above -0.5 m would stand inside any leg the bench carries, and one more than 3 m down is no
  // ground at all (the plant would be asked for a contact that never comes, or one it cannot solve).
  if (!(out.ground_y_m >= -3.0 && out.ground_y_m <= -0.5)) {
    contact.fail("ground_y_m", "must be from -3 to -0.5 m, below the hip (got " + number_text(out.ground_y_m) + ")");
  }
  if (const auto speed = contact.optional_number("treadmill_speed_mps")) {
    if (!(*speed >= 0.0 && *speed <= 10.0)) {
      contact.fail("treadmill_speed_mps", "must be from 0 to 10 m/s (the belt moves backward, world -X, at this speed)");
    }
    out.treadmill_speed_mps = *speed;
  }
  return out;
}

// A number for every joint, or a map with a value per joint (all three).
std::array<double, plant::kJointCount> parse_per_joint(const YamlMap& parent, std::string_view key, double scale,
                                                        double minimum, const std::string& unit) {
  std::array<double, plant::kJointCount> out{};
  const YAML::Node node = parent.get(key);
  const auto checked = [&](const YamlMap& map, std::string_view name, double value) {
    if (!(value > minimum)) map.fail(name, "must be > " + number_text(minimum) + " " + unit + " (got " + number_text(value) + ")");
    return value * scale;
  };
  if (node.IsMap()) {
    const YamlMap joints(parent.file(), node, parent.path(key),
                         {plant::kJointNames[0], plant::kJointNames[1], plant::kJointNames[2]});
    for (int j = 0; j < plant::kJointCount; ++j) {
      joints.require(plant::kJointNames[j]);
      out[j] = checked(joints, plant::kJointNames[j], joints.number(plant::kJointNames[j]));
    }
    return out;
  }
  const double value = checked(parent, key, parent.number(key));
  out.fill(value);
  return out;
}

AcceptanceLimits parse_acceptance(const std::string& file, const YAML::Node& node) {
  const YamlMap acceptance(file, node, "acceptance",
                           {"following_error_max_deg", "current_max_A", "overruns_max", "wakeup_latency_p999_max_us",
                            "telemetry_loss_max", "torque_residual_rms_max_Nm", "torque_residual_peak_max_Nm",
                            "torque_residual_fraction_max", "motor_duty_max", "stance_force_min_N", "stance_force_max_N",
                            "drive_temperature_max_C", "model_check_coverage_min"});
  AcceptanceLimits out;
  if (acceptance.has("following_error_max_deg")) {
    out.following_error_max_rad = parse_per_joint(acceptance, "following_error_max_deg", kDegToRad, 0.0, "deg");
  }
  if (acceptance.has("current_max_A")) out.current_max_A = parse_per_joint(acceptance, "current_max_A", 1.0, 0.0, "A");
  const auto count = [&](std::string_view key, long long& target) {
    if (!acceptance.has(key)) return;
    const long long value = to_integer(file, acceptance.get(key), acceptance.path(key));
    if (value < 0) acceptance.fail(key, "must be an integer >= 0 (got " + std::to_string(value) + ")");
    target = value;
  };
  if (acceptance.has("torque_residual_rms_max_Nm")) {
    out.torque_residual_rms_max_Nm = parse_per_joint(acceptance, "torque_residual_rms_max_Nm", 1.0, 0.0, "N m");
  }
  if (acceptance.has("torque_residual_peak_max_Nm")) {
    out.torque_residual_peak_max_Nm = parse_per_joint(acceptance, "torque_residual_peak_max_Nm", 1.0, 0.0, "N m");
  }
  if (acceptance.has("torque_residual_fraction_max")) {
    out.torque_residual_fraction_max = parse_per_joint(acceptance, "torque_residual_fraction_max", 1.0, 0.0, "");
  }
  if (acceptance.has("motor_duty_max")) out.motor_duty_max = parse_per_joint(acceptance, "motor_duty_max", 1.0, 0.0, "");
  if (acceptance.has("drive_temperature_max_C")) {
    // Above absolute zero: anything else is a typo (a limit in K, a sign lost).
    out.drive_temperature_max_C = parse_per_joint(acceptance, "drive_temperature_max_C", 1.0, kAbsoluteZero_C, "degC");
  }
  for (const auto& [key, target] : {std::pair<std::string_view, double*>{"stance_force_min_N", &out.stance_force_min_N},
                                    std::pair<std::string_view, double*>{"stance_force_max_N", &out.stance_force_max_N}}) {
    if (const auto value = acceptance.optional_number(key)) {
      if (!(*value >= 0.0)) acceptance.fail(key, "must be >= 0 N");
      *target = *value;
    }
  }
  if (const auto coverage = acceptance.optional_number("model_check_coverage_min")) {
    if (!(*coverage >= 0.0 && *coverage <= 1.0)) acceptance.fail("model_check_coverage_min", "must be in [0, 1]");
    out.model_check_coverage_min = *coverage;
  }
  if (out.stance_force_min_N > out.stance_force_max_N) {
    acceptance.fail("stance_force_min_N", "must not exceed stance_force_max_N");
  }
  count("overruns_max", out.overruns_max);
  count("telemetry_loss_max", out.telemetry_loss_max);
  if (const auto latency_us = acceptance.optional_number("wakeup_latency_p999_max_us")) {
    if (!(*latency_us > 0.0)) acceptance.fail("wakeup_latency_p999_max_us", "must be > 0 us");
    out.wakeup_latency_p999_max_s = *latency_us * 1e-6;
  }
  return out;
}

ControlMode parse_control_mode(const std::string& file, const YAML::Node& node, const std::string& path) {
  const std::string text = to_string(file, node, path);
  for (const ControlMode mode : {ControlMode::csp, ControlMode::csv, ControlMode::cst}) {
    if (text == to_string(mode)) return mode;
  }
  std::string message =
      "unknown control mode '" + text + "' (expected csp, csv or cst: cyclic synchronous position, velocity or torque";
  if (const auto s = closest_key(text, {"csp", "csv", "cst"})) message += "; did you mean '" + *s + "'?";
  fail_at(file, node, path, message + ")");
}

ControlScenario parse_control(const std::string& file, const YAML::Node& node) {
  const YamlMap control(file, node, "control", {"mode", "csv_kp_per_s", "cst_kp_Nm_per_deg", "cst_kd_Nms_per_deg"});
  ControlScenario out;
  if (control.has("mode")) {
    const YAML::Node mode = control.get("mode");
    if (mode.IsMap()) {
      // Per joint: all three, as every per-joint map of a scenario (a joint left out is a slip, not csp).
      const YamlMap joints(file, mode, control.path("mode"),
                           {plant::kJointNames[0], plant::kJointNames[1], plant::kJointNames[2]});
      for (int j = 0; j < plant::kJointCount; ++j) {
        const char* joint = plant::kJointNames[j];
        out.modes[j] = parse_control_mode(file, joints.require(joint, "a per-joint mode names every joint"),
                                          joints.path(joint));
      }
    } else {
      out.modes.fill(parse_control_mode(file, mode, control.path("mode")));
    }
  }
  // A gain of a mode no joint runs would be silently ignored: an error, as the loaded hip's keys are.
  const auto gains = [&](std::string_view key, ControlMode mode, double scale, const std::string& unit,
                         std::array<double, plant::kJointCount>& target) {
    if (!control.has(key)) return;
    if (!out.uses(mode)) {
      fail_at(file, control.key_mark(key), control.path(key),
              std::string("only used with control mode ") + std::string(to_string(mode)) + " (no joint runs " +
                  std::string(to_string(mode)) + ")");
    }
    target = parse_per_joint(control, key, scale, 0.0, unit);
  };
  gains("csv_kp_per_s", ControlMode::csv, 1.0, "1/s", out.csv_kp_per_s);
  gains("cst_kp_Nm_per_deg", ControlMode::cst, ControlScenario::kPerDeg, "N m/deg", out.cst_kp_Nm_per_rad);
  gains("cst_kd_Nms_per_deg", ControlMode::cst, ControlScenario::kPerDeg, "N m s/deg", out.cst_kd_Nms_per_rad);
  return out;
}

}  // namespace

std::string_view to_string(ControlMode mode) {
  switch (mode) {
    case ControlMode::csp: return "csp";
    case ControlMode::csv: return "csv";
    case ControlMode::cst: return "cst";
  }
  return "csp";
}

bool ControlScenario::uses(ControlMode mode) const {
  for (const ControlMode m : modes) {
    if (m == mode) return true;
  }
  return false;
}

std::size_t Scenario::sample_count() const {
  return static_cast<std::size_t>(std::llround(duration_s() / sample_period_s)) + 1;
}

plant::HipTrajectory Scenario::hip_motion() const {
  if (!hip) return plant::HipTrajectory();
  return plant::HipTrajectory(hip->trajectories);
}

plant::SimulationOptions Scenario::simulation_options() const {
  plant::SimulationOptions options;
  options.dt_s = sample_period_s;
  if (hip && hip->mode == HipMode::loaded) {
    options.hip_mode = plant::HipMode::loaded;
    options.load_mass_kg = hip->load_mass_kg;
    options.axis_stiffness_N_per_m = hip->axis_stiffness_N_per_m;
    options.axis_damping_Ns_per_m = hip->axis_damping_Ns_per_m;
  }
  if (contact) {
    options.ground = true;
    options.ground_y_m = contact->ground_y_m;
    options.treadmill_speed_mps = contact->treadmill_speed_mps;
  }
  return options;
}

Scenario parse_scenario(const std::string& yaml_text, const std::string& display_name, const plant::DriveSet& drives) {
  const std::string& file = display_name;
  const YAML::Node document = parse_yaml(yaml_text, file);
  const YamlMap root(file, document, "",
                     {"name", "cycle_s", "cycles", "sample_period_s", "trajectory", "hip", "contact", "parameters",
                      "acceptance", "control"});

  const double cycle_s = root.number("cycle_s");
  if (!(cycle_s > 0.0)) root.fail("cycle_s", "must be > 0 s (got " + number_text(cycle_s) + ")");
  if (cycle_s > kMaxCycle_s) {
    root.fail("cycle_s", "must be at most " + number_text(kMaxCycle_s) + " s (got " + number_text(cycle_s) + ")");
  }
  int cycles = 1;
  if (root.has("cycles")) {
    const long long value = to_integer(file, root.get("cycles"), "cycles");
    if (value < 1 || value > 100000) root.fail("cycles", "must be an integer from 1 to 100000 (got " + std::to_string(value) + ")");
    cycles = static_cast<int>(value);
    if (cycles * cycle_s > kMaxRunDuration_s) {
      root.fail("cycles", std::to_string(cycles) + " cycles of " + number_text(cycle_s) + " s last longer than a run may (" +
                              number_text(kMaxRunDuration_s / 3600.0) + " h)");
    }
  }
  double period = 0.001;
  if (const auto value = root.optional_number("sample_period_s")) {
    period = *value;
    if (!(period > 0.0)) root.fail("sample_period_s", "must be > 0 s (got " + number_text(period) + ")");
    if (period > cycle_s) root.fail("sample_period_s", "must not exceed cycle_s = " + number_text(cycle_s) + " s");
  }
  if (cycles * cycle_s / period > kMaxSamples) {
    root.fail(root.has("sample_period_s") ? "sample_period_s" : "cycle_s",
              "too many samples (" + number_text(std::round(cycles * cycle_s / period)) + "; at most 1e7)");
  }

  const YamlMap trajectory(file, root.require("trajectory"), "trajectory", {"mode", "joints"});
  TrajectoryMode mode = TrajectoryMode::cubic_rest;
  if (trajectory.has("mode")) mode = parse_mode(file, trajectory.get("mode"), trajectory.path("mode"));

  ScenarioLocations locations;
  Scenario scenario(parse_joints(trajectory, mode, cycle_s, locations));
  scenario.source = display_name;
  // The name names the run folder, the figures' titles and the DDS topics' run id: a plain file name.
  // Without one, the file's stem made plain.
  if (root.has("name")) {
    scenario.name = root.string("name");
    if (const auto problem = plain_name_problem(scenario.name)) root.fail("name", "the scenario's name " + *problem);
  } else {
    scenario.name = to_plain_name(std::filesystem::path(display_name).stem().string());
  }
  scenario.cycle_s = cycle_s;
  scenario.cycles = cycles;
  scenario.sample_period_s = period;
  scenario.trajectory_mode = mode;
  if (root.has("hip")) scenario.hip = parse_hip(file, root.get("hip"), mode, cycle_s);
  if (root.has("contact")) scenario.contact = parse_contact(file, root.get("contact"), locations);
  scenario.locations = std::move(locations);
  if (root.has("acceptance")) scenario.acceptance = parse_acceptance(file, root.get("acceptance"));
  if (root.has("control")) scenario.control = parse_control(file, root.get("control"));
  if (root.has("parameters")) {
    const LegParameterOverrides overrides =
        apply_leg_parameters(file, root.get("parameters"), "parameters", drives, scenario.parameters);
    scenario.reflected_inertia = overrides.reflected_inertia;
    try {
      (void)plant::LegModel::build(scenario.parameters);
    } catch (const std::invalid_argument& error) {
      fail_at(file, root.get("parameters"), "parameters", error.what());
    }
  }
  return scenario;
}

Scenario load_scenario(const std::filesystem::path& path, const plant::DriveSet& drives) {
  const std::string name = path.string();
  return parse_scenario(read_config_file(path, name), name, drives);
}

Scenario load_scenario(const std::filesystem::path& path) { return load_scenario(path, default_drive_data()); }

}  // namespace legbench::config
