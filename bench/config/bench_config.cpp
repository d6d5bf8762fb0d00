#include <legbench/bench/config/bench_config.h>

#include <charconv>
#include <climits>
#include <cstdint>
#include <numbers>
#include <set>

#include <legbench/bench/config/drive_data.h>
#include <legbench/bench/config/text_checks.h>
#include <legbench/bench/config/yaml_location.h>
#include <legbench/plant/number_text.h>

namespace legbench::config {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr int kMinNodeId = 1;
constexpr int kMaxNodeId = 127;

int integer_in(const YamlMap& map, std::string_view key, long long min, long long max) {
  const long long value = to_integer(map.file(), map.get(key), map.path(key));
  if (value < min || value > max) {
    map.fail(key, "must be an integer from " + std::to_string(min) + " to " + std::to_string(max) + " (got " +
                      std::to_string(value) + ")");
  }
  return static_cast<int>(value);
}

// An angle or angular rate in degrees within (min, max]: every one of them sets a stop threshold, a
// window written to the drives or the length of a ramp, so none may be 0, tiny or absurd (a ramp at
// 1e-300 deg/s would never end).
double degrees_in(const YamlMap& map, std::string_view key, double current_rad, double min_deg, double max_deg,
                  std::string_view unit) {
  if (!map.has(key)) return current_rad;
  const double value = map.number(key);
  if (!(value >= min_deg && value <= max_deg)) {
    map.fail(key, "must be from " + plant::number_text(min_deg) + " to " + plant::number_text(max_deg) + " " + std::string(unit) +
                      " (got " + plant::number_text(value) + ")");
  }
  return value * kDegToRad;
}

// A number within [min, max] (min excluded when open_min), or the key's error.
double number_in(const YamlMap& map, std::string_view key, double min, double max, bool open_min, std::string_view unit) {
  const double value = map.number(key);
  if (!((open_min ? value > min : value >= min) && value <= max)) {
    map.fail(key, std::string("must be ") + (open_min ? "> " : "at least ") + plant::number_text(min) + " and at most " +
                      plant::number_text(max) + " " + std::string(unit) + " (got " + plant::number_text(value) + ")");
  }
  return value;
}

void parse_bring_up(const YamlMap& map, BringUpSettings& out) {
  if (map.has("foot_clearance_m")) out.foot_clearance_m = number_in(map, "foot_clearance_m", 0.0, 0.2, false, "m");
  if (map.has("hip_lift_max_m")) out.hip_lift_max_m = number_in(map, "hip_lift_max_m", 0.0, 1.0, false, "m");
  if (map.has("load_s")) out.load_s = number_in(map, "load_s", 0.2, 30.0, false, "s");
  if (map.has("treadmill_speed_max_mps")) {
    out.treadmill_speed_max_mps = number_in(map, "treadmill_speed_max_mps", 0.0, 10.0, false, "m/s");
  }
}

void parse_limits(const YamlMap& limits, BenchLimits& out) {
  // The joints move within about 130 deg (config::kJointRangesDeg): a threshold beyond 45 deg protects
  // nothing; the ramp's speed bounds its duration (at 1 deg/s the longest ramp takes about 2 minutes).
  out.following_error_stop_rad = degrees_in(limits, "following_error_stop_deg", out.following_error_stop_rad, 0.01, 45.0, "deg");
  out.following_error_window_rad =
      degrees_in(limits, "following_error_window_deg", out.following_error_window_rad, 0.01, 45.0, "deg");
  out.hard_margin_rad = degrees_in(limits, "hard_margin_deg", out.hard_margin_rad, 0.01, 30.0, "deg");
  out.ramp_speed_radps = degrees_in(limits, "ramp_speed_deg_per_s", out.ramp_speed_radps, 1.0, 360.0, "deg/s");
  if (limits.has("missing_tpdo_cycles")) out.missing_tpdo_cycles = integer_in(limits, "missing_tpdo_cycles", 1, 1000);
  if (limits.has("overruns_in_a_row")) out.overruns_in_a_row = integer_in(limits, "overruns_in_a_row", 1, 100000);
}

// 1018h values are written in hex on every data sheet: 0x000000FB, or a plain integer.
std::uint32_t identity_value(const YamlMap& map, std::string_view key) {
  const YAML::Node node = map.get(key);
  const std::string text = to_string(map.file(), node, map.path(key));
  std::uint64_t value = 0;
  const bool hex = text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
  const char* begin = text.data() + (hex ? 2 : 0);
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(begin, end, value, hex ? 16 : 10);
  if (begin == end || result.ec != std::errc() || result.ptr != end || value > 0xFFFFFFFFu) {
    map.fail(key, "must be a 32-bit unsigned integer, e.g. 0x000000FB (got '" + text + "')");
  }
  return static_cast<std::uint32_t>(value);
}

// One joint's node: an id, or a map of the id and what the bench expects of that drive.
int parse_node(const YamlMap& nodes, std::string_view joint, NodeSettings& out) {
  const YAML::Node value = nodes.get(joint);
  if (!value.IsMap()) return integer_in(nodes, joint, kMinNodeId, kMaxNodeId);
  const YamlMap node(nodes.file(), value, nodes.path(joint),
                     {"id", "profile", "vendor_id", "product_code", "absolute_encoder", "home_offset_counts"});
  node.require("id");
  const int id = integer_in(node, "id", kMinNodeId, kMaxNodeId);
  if (node.has("profile")) {
    const std::string profile = node.string("profile");
    const std::optional<DriveProfileKind> kind = drive_profile_named(profile);
    if (!kind) node.fail("profile", "must be epos4 or cia402 (got '" + profile + "'; docs/drive-profiles.md)");
    out = default_node_settings(*kind);
  }
  if (node.has("vendor_id")) out.vendor_id = identity_value(node, "vendor_id");
  if (node.has("product_code")) out.product_code = identity_value(node, "product_code");
  if (const auto absolute = node.optional_bool("absolute_encoder")) out.absolute_encoder = *absolute;
  if (node.has("home_offset_counts")) {
    if (!out.absolute_encoder) {
      node.fail("home_offset_counts", "applies to an absolute encoder only: set absolute_encoder: true, or remove it "
                                      "(an incremental encoder is homed at the start pose of every run)");
    }
    const long long offset = to_integer(node.file(), node.get("home_offset_counts"), node.path("home_offset_counts"));
    if (offset < INT32_MIN || offset > INT32_MAX) {
      node.fail("home_offset_counts", "must fit 6064h (a 32-bit signed count; got " + std::to_string(offset) + ")");
    }
    out.home_offset_counts = static_cast<std::int32_t>(offset);
  } else if (out.absolute_encoder) {
    node.require("home_offset_counts", "an absolute encoder needs its stored offset: the position actual value "
                                       "(increments) with the joint at 0");
  }
  return id;
}

}  // namespace

std::string_view to_string(DriveProfileKind profile) {
  switch (profile) {
    case DriveProfileKind::epos4: return "epos4";
    case DriveProfileKind::cia402: return "cia402";
  }
  return "epos4";
}

std::optional<DriveProfileKind> drive_profile_named(std::string_view name) {
  for (const DriveProfileKind kind : {DriveProfileKind::epos4, DriveProfileKind::cia402}) {
    if (name == to_string(kind)) return kind;
  }
  return std::nullopt;
}

NodeSettings default_node_settings(DriveProfileKind profile) {
  NodeSettings settings;
  settings.profile = profile;
  // epos4: maxon's vendor-id (the product code differs per EPOS4 variant and firmware: not checked
  // unless the bench file gives it). cia402: any vendor's drive.
  if (profile == DriveProfileKind::epos4) settings.vendor_id = kMaxonVendorId;
  return settings;
}

BenchConfig default_bench_config() {
  BenchConfig config;
  config.drives = default_drive_data();
  config.drives_source = kEmbeddedDriveDataName;
  config.source = "(defaults)";
  return config;
}

BenchConfig parse_bench_config(const std::string& yaml_text, const std::string& display_name,
                               const std::filesystem::path& base_dir) {
  const std::string& file = display_name;
  const YAML::Node document = parse_yaml(yaml_text, file);
  const YamlMap root(file, document, "",
                     {"bench", "bus", "sync_period_ms", "nodes", "hip_node", "drives", "limits", "realtime",
                      "lead_in_s", "bring_up"});
  BenchConfig config = default_bench_config();
  config.source = display_name;
  if (root.has("bench")) {
    config.bench = root.string("bench");
    if (config.bench.empty()) root.fail("bench", "must not be empty");
    // It reaches reports, JSON and DDS strings: printable UTF-8 of a bounded length.
    if (const auto problem = printable_text_problem(config.bench, kMaxNameLength)) root.fail("bench", "the bench's name " + *problem);
  }
  if (root.has("bus")) {
    config.bus = root.string("bus");
    if (const auto problem = printable_text_problem(config.bus, 256)) root.fail("bus", "the bus URL " + *problem);
    if (config.bus != kEmbeddedBus && config.bus.rfind("socketcan:", 0) != 0 && config.bus.rfind("virtual:", 0) != 0) {
      root.fail("bus", "must be 'embedded', socketcan:IFACE or virtual:PATH (got '" + config.bus + "')");
    }
  }
  if (root.has("sync_period_ms")) config.sync_period_ms = integer_in(root, "sync_period_ms", 1, 10);
  if (root.has("nodes")) {
    const YamlMap nodes(file, root.get("nodes"), "nodes", {plant::kJointNames[0], plant::kJointNames[1], plant::kJointNames[2]});
    for (int j = 0; j < plant::kJointCount; ++j) {
      nodes.require(plant::kJointNames[j]);
      config.nodes[j] = parse_node(nodes, plant::kJointNames[j], config.node_settings[j]);
    }
  }
  if (root.has("hip_node")) config.hip_node = integer_in(root, "hip_node", kMinNodeId, kMaxNodeId);
  const std::set<int> distinct{config.nodes[0], config.nodes[1], config.nodes[2], config.hip_node};
  if (distinct.size() != 4) {
    root.fail(root.has("nodes") ? "nodes" : "hip_node",
              "node-ids must be distinct (knee " + std::to_string(config.nodes[0]) + ", ankle_pf " +
                  std::to_string(config.nodes[1]) + ", ankle_ie " + std::to_string(config.nodes[2]) + ", hip " +
                  std::to_string(config.hip_node) + ")");
  }
  if (root.has("drives")) {
    const std::filesystem::path given = root.string("drives");
    const std::filesystem::path path = given.is_absolute() ? given : base_dir / given;
    config.drives = load_drive_data(path);
    config.drives_source = path.string();
  }
  if (root.has("limits")) {
    parse_limits(YamlMap(file, root.get("limits"), "limits",
                         {"following_error_stop_deg", "following_error_window_deg", "hard_margin_deg",
                          "ramp_speed_deg_per_s", "missing_tpdo_cycles", "overruns_in_a_row"}),
                 config.limits);
  }
  if (root.has("realtime")) {
    const YamlMap realtime(file, root.get("realtime"), "realtime", {"priority", "cpu", "lock_memory"});
    if (realtime.has("priority")) config.realtime.priority = integer_in(realtime, "priority", 0, 99);
    if (realtime.has("cpu")) config.realtime.cpu = integer_in(realtime, "cpu", -1, 1023);
    if (const auto lock = realtime.optional_bool("lock_memory")) config.realtime.lock_memory = *lock;
  }
  if (root.has("lead_in_s")) {
    config.lead_in_s = root.number("lead_in_s");
    if (!(config.lead_in_s > 0.0 && config.lead_in_s <= 10.0)) {
      root.fail("lead_in_s", "must be > 0 and at most 10 s (got " + plant::number_text(config.lead_in_s) + ")");
    }
  }
  if (root.has("bring_up")) parse_bring_up(YamlMap(file, root.get("bring_up"), "bring_up",
                                                    {"foot_clearance_m", "hip_lift_max_m", "load_s",
                                                     "treadmill_speed_max_mps"}),
                                            config.bring_up);
  return config;
}

BenchConfig load_bench_config(const std::filesystem::path& path) {
  const std::string name = path.string();
  return parse_bench_config(read_config_file(path, name), name, path.parent_path());
}

}  // namespace legbench::config
