#include <legbench/bench/commands/sweep_plan.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string_view>

#include <fmt/format.h>

#include <legbench/bench/config/config_error.h>
#include <legbench/bench/config/drive_data.h>
#include <legbench/bench/config/text_checks.h>
#include <legbench/bench/config/yaml_location.h>

namespace legbench::commands {

namespace fs = std::filesystem;

namespace {

// The drive data file's top-level keys (bench/config/drive_data.h): a key starting with one of them is
// the drive data's, so that it reads as it is written there.
constexpr std::string_view kDriveDataKeys[] = {"motors", "gearheads", "encoders", "linkages", "drives"};

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot - start));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

std::optional<double> as_number(const YAML::Node& node) {
  if (!node.IsScalar()) return std::nullopt;
  const std::string& text = node.Scalar();
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

// The kinds a value may have; a value replaces only one of its own kind, so that a sweep cannot turn
// a number into a word the loader might read differently (a list's length is the loader's to check).
std::string kind_of(const YAML::Node& node) {
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  if (!node.IsScalar()) return "nothing";
  if (as_number(node)) return "a number";
  if (node.Scalar() == "true" || node.Scalar() == "false") return "a boolean";
  return "a string";
}

std::string known_keys_of(const YAML::Node& map) {
  std::string known;
  for (const auto& entry : map) known += (known.empty() ? "" : ", ") + entry.first.as<std::string>();
  return known.empty() ? "none" : known;
}

YAML::Node parse_value(const SweepKey& key, const std::string& text) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw config::ConfigError("--vary " + key.key + ": the value '" + text + "' is not YAML: " + error.msg);
  }
}

// parts[from..] as maps, one inside the other, `value` in the innermost. Built by returning, never by
// assigning a Node to another (which would rebind the first).
YAML::Node nested(const std::vector<std::string>& parts, std::size_t from, const YAML::Node& value) {
  if (from == parts.size()) return value;
  YAML::Node map(YAML::NodeType::Map);
  map[parts[from]] = nested(parts, from + 1, value);
  return map;
}

// Sets `value` at key.path in `root` (a file's document), after checking that the key is there (or, with
// allow_new, that its parent map is) and that the value is of the old one's kind.
void set_at(YAML::Node root, const std::string& file, const SweepKey& key, const std::string& text, bool allow_new) {
  const YAML::Node value = parse_value(key, text);
  const std::vector<std::string> parts = split_path(key.path);
  // Copies, never assignments: assigning a yaml-cpp Node rebinds the node it refers to in the tree.
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const YAML::Node& parent = chain.back();
    const std::string& part = parts[i];
    if (part.empty()) throw config::ConfigError("--vary " + key.key + ": an empty part in the key path");
    if (parent.IsSequence()) {
      std::size_t index = 0;
      const auto [end, error] = std::from_chars(part.data(), part.data() + part.size(), index);
      if (error != std::errc() || end != part.data() + part.size() || index >= parent.size()) {
        config::fail_at(file, parent, key.key,
                        "'" + part + "' is not an index of this list (0.." + std::to_string(parent.size() - 1) + ")");
      }
      chain.push_back(parent[index]);
      continue;
    }
    if (!parent.IsMap()) {
      config::fail_at(file, parent, key.key, "no such key: '" + part + "' is inside " + kind_of(parent));
    }
    const YAML::Node child = static_cast<const YAML::Node&>(parent)[part];
    if (!child) {
      if (allow_new) {
        // The rest of the path as new maps, the value at its end: the loader checks the names
        // against its schema.
        YAML::Node target = chain.back();
        target[part] = nested(parts, i + 1, value);
        return;
      }
      config::fail_at(file, parent, key.key, "no such key: '" + part + "' (known here: " + known_keys_of(parent) + ")");
    }
    chain.push_back(child);
  }
  const YAML::Node& old = chain.back();
  if (old.IsMap()) config::fail_at(file, old, key.key, "is a map: vary one of its keys (" + known_keys_of(old) + ")");
  if (kind_of(old) != kind_of(value)) {
    config::fail_at(file, old, key.key, "is " + kind_of(old) + "; the value '" + text + "' is " + kind_of(value));
  }
  // The value goes in at the parent: a map's key, or a list's index.
  YAML::Node parent = chain[chain.size() - 2];
  if (parent.IsSequence()) {
    parent[std::stoul(parts.back())] = value;
  } else {
    parent[parts.back()] = value;
  }
}

// 12 significant digits: a scaled time or speed reads as written (1.19 m/s, not 1.1895000000000002),
// far finer than the loader's 1 ms between via-points.
std::string number_text(double value) { return fmt::format("{:.12g}", value); }

// Each [t, value] point of a path (a list of points, or {mode, points}) at t x factor.
void scale_path_times(const YAML::Node& path, double factor) {
  const YAML::Node points = path.IsMap() ? path["points"] : path;
  if (!points || !points.IsSequence()) return;  // the loader says what is wrong with it
  for (std::size_t i = 0; i < points.size(); ++i) {
    YAML::Node point = points[i];
    if (!point.IsSequence() || point.size() == 0) continue;
    if (const auto t = as_number(point[0])) point[0] = number_text(*t * factor);
  }
}

// The scenario walked at another stride: every time of the cycle scaled by stride / cycle_s; the belt
// at the speed of the scaled gait, so that the stance foot (whose path is the same) still rolls on it.
void scale_stride(YAML::Node scenario, const std::string& file, const SweepKey& key, const std::string& text) {
  const YAML::Node value = parse_value(key, text);
  const auto stride_s = as_number(value);
  if (!stride_s || *stride_s <= 0) config::fail_at(file, scenario, key.key, "the value '" + text + "' is not a time > 0 s");
  const YAML::Node cycle = static_cast<const YAML::Node&>(scenario)["cycle_s"];
  const auto cycle_s = cycle ? as_number(cycle) : std::nullopt;
  if (!cycle_s || *cycle_s <= 0) config::fail_at(file, scenario, key.key, "the scenario has no cycle_s to scale");
  // The scenario's own stride leaves the files' numbers as written: the run is the plain run.
  if (*stride_s == *cycle_s) return;
  const double factor = *stride_s / *cycle_s;
  scenario["cycle_s"] = number_text(*stride_s);
  // Looked up through a const node: a missing key is then no key, not one added empty.
  const YAML::Node& root = scenario;
  if (const YAML::Node trajectory = root["trajectory"]; trajectory.IsMap()) {
    if (const YAML::Node joints = trajectory["joints"]; joints.IsMap()) {
      for (const auto& entry : joints) scale_path_times(entry.second, factor);
    }
  }
  if (const YAML::Node hip = root["hip"]; hip.IsMap()) {
    for (const char* name : {"x_m", "y_m", "thigh_deg", "weight_fraction"}) {
      if (const YAML::Node path = hip[name]; path) scale_path_times(path, factor);
    }
  }
  if (const YAML::Node contact = root["contact"]; contact.IsMap()) {
    if (const YAML::Node belt = contact["treadmill_speed_mps"]; belt) {
      YAML::Node writable = contact;
      if (const auto speed = as_number(belt)) writable["treadmill_speed_mps"] = number_text(*speed / factor);
    }
  }
}

std::string emit(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return std::string(out.c_str()) + "\n";
}

}  // namespace

SweepKey parse_vary(const std::string& text) {
  const std::size_t equals = text.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw config::ConfigError("--vary " + text + ": expected KEY=V1,V2,... (e.g. stride_s=1.2,1.3)");
  }
  SweepKey key;
  key.key = text.substr(0, equals);
  int depth = 0;
  std::string value;
  for (std::size_t i = equals + 1; i <= text.size(); ++i) {
    const char c = i < text.size() ? text[i] : ',';
    if (c == '[' || c == '{') ++depth;
    if (c == ']' || c == '}') --depth;
    if (c == ',' && depth <= 0) {
      if (value.empty()) throw config::ConfigError("--vary " + key.key + ": an empty value in '" + text + "'");
      key.values.push_back(value);
      value.clear();
    } else {
      value += c;
    }
  }
  key.path = key.key;
  const std::string first = key.key.substr(0, key.key.find('.'));
  if (key.key == "stride_s") {
    key.target = SweepTarget::stride;
  } else if (first == "bench" && key.key.size() > first.size()) {
    key.target = SweepTarget::bench;
    key.path = key.key.substr(first.size() + 1);
  } else if (std::find(std::begin(kDriveDataKeys), std::end(kDriveDataKeys), first) != std::end(kDriveDataKeys)) {
    key.target = SweepTarget::drives;
  }
  return key;
}

std::vector<std::vector<std::string>> sweep_combinations(const std::vector<SweepKey>& keys) {
  std::vector<std::vector<std::string>> combinations{{}};
  for (const SweepKey& key : keys) {
    std::vector<std::vector<std::string>> longer;
    for (const auto& prefix : combinations) {
      for (const std::string& value : key.values) {
        longer.push_back(prefix);
        longer.back().push_back(value);
      }
    }
    combinations = std::move(longer);
  }
  return combinations;
}

std::string combination_folder(const std::vector<SweepKey>& keys, const std::vector<std::string>& values) {
  const auto plain = [](const std::string& text) {
    std::string out;
    for (const char c : text) {
      const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                        c == '_' || c == '+' || c == '-';
      out += keep ? c : '_';
    }
    return out;
  };
  std::string folder;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    folder += (i == 0 ? "" : ",") + plain(keys[i].key) + "=" + plain(values[i]);
  }
  return folder;
}

SweepSources read_sweep_sources(const std::string& scenario_file, const std::string& bench_file,
                                const std::vector<SweepKey>& keys) {
  SweepSources sources;
  sources.scenario_file = scenario_file;
  sources.scenario_text = config::read_config_file(scenario_file, scenario_file);
  sources.scenario = config::parse_yaml(sources.scenario_text, scenario_file);
  if (!sources.scenario.IsMap()) config::fail_at(scenario_file, sources.scenario, "", "a scenario is a map");
  sources.bench_file = bench_file;
  sources.bench_text = bench_file.empty() ? "{}" : config::read_config_file(bench_file, bench_file);
  const YAML::Node bench = config::parse_yaml(sources.bench_text, bench_file.empty() ? "(defaults)" : bench_file);
  if (!bench.IsMap()) config::fail_at(bench_file, bench, "", "a bench file is a map");
  sources.bench_needed = !bench_file.empty();
  for (const SweepKey& key : keys) {
    sources.drives_needed = sources.drives_needed || key.target == SweepTarget::drives;
    sources.bench_needed = sources.bench_needed || key.target == SweepTarget::bench || key.target == SweepTarget::drives;
  }
  // The bench file's drive data path is relative to the bench file, which moves to the combination.
  const YAML::Node drives_entry = bench["drives"];
  if (drives_entry && drives_entry.IsScalar()) {
    const fs::path given = drives_entry.Scalar();
    sources.drives_file = (given.is_absolute() ? given : fs::absolute(fs::path(bench_file).parent_path() / given)).string();
  }
  if (sources.drives_needed) {
    if (sources.drives_file.empty()) {
      sources.drives_file = config::kEmbeddedDriveDataName;
      sources.drives_text = config::kEmbeddedDriveData;
    } else {
      sources.drives_text = config::read_config_file(sources.drives_file, sources.drives_file);
    }
  }
  return sources;
}

CombinationFiles edit_combination(const SweepSources& sources, const std::vector<SweepKey>& keys,
                                  const std::vector<std::string>& values) {
  // Parsed again for each combination, not cloned: a clone has no marks, and the errors are to say
  // where in the file a key should be.
  YAML::Node scenario = config::parse_yaml(sources.scenario_text, sources.scenario_file);
  const std::string bench_name = sources.bench_file.empty() ? "the bench file (defaults)" : sources.bench_file;
  YAML::Node bench = config::parse_yaml(sources.bench_text, bench_name);
  YAML::Node drives = sources.drives_needed ? config::parse_yaml(sources.drives_text, sources.drives_file) : YAML::Node();
  // A scenario named by its file's stem keeps that name in the combination's scenario.yaml.
  if (!static_cast<const YAML::Node&>(scenario)["name"]) {
    const std::string stem = fs::path(sources.scenario_file).stem().string();
    if (!config::plain_name_problem(stem)) scenario["name"] = stem;
  }
  if (!sources.drives_file.empty() && !sources.drives_needed) bench["drives"] = sources.drives_file;
  // The stride first: a key varied beside it (the belt speed, say) is then the value it is given.
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (keys[i].target == SweepTarget::stride) scale_stride(scenario, sources.scenario_file, keys[i], values[i]);
  }
  for (std::size_t i = 0; i < keys.size(); ++i) {
    switch (keys[i].target) {
      case SweepTarget::stride: break;
      case SweepTarget::scenario: set_at(scenario, sources.scenario_file, keys[i], values[i], false); break;
      // The defaults are written nowhere: a key the bench file leaves out may be added, for the
      // bench loader to check against its schema.
      case SweepTarget::bench: set_at(bench, bench_name, keys[i], values[i], true); break;
      case SweepTarget::drives: set_at(drives, sources.drives_file, keys[i], values[i], false); break;
    }
  }
  CombinationFiles files;
  files.scenario = emit(scenario);
  if (sources.drives_needed) {
    bench["drives"] = "drives.yaml";
    files.drives = emit(drives);
  }
  if (sources.bench_needed) files.bench = emit(bench);
  return files;
}

}  // namespace legbench::commands
