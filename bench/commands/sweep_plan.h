#pragma once
// `legbench sweep`'s plan: the keys it varies (--vary KEY=V1,V2,...), the Cartesian product of their
// values, and each combination's files, made by editing the YAML of the scenario, the bench file and
// the drive data at a dotted key path. The child `legbench run` reads the edited files as it reads any
// other, so that every check of the input is its own, and the combination folder keeps what was run.
//
// A key selects its file by its first part:
//   stride_s            the whole scenario time-scaled to this cycle (cycle_s, every via-point time,
//                       and the belt speed, so that the foot still rolls on the belt)
//   bench.PATH          the bench file (--config, or the defaults: then only keys the schema knows)
//   motors. gearheads. encoders. linkages. drives.   (the drive data's own top-level keys) the drive
//                       data: the bench file's `drives:` file, or the built-in plant/params/drives.yaml,
//                       e.g. drives.knee.output_current_limit_A
//   anything else       the scenario, e.g. hip.load_mass_kg, parameters.masses_kg.1 (a list's index)
// A key must name a value the file has (bench keys: or one its schema takes), and a value must be of
// the kind of the one it replaces (a number, a string, a boolean, a list): ConfigError otherwise.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace legbench::commands {

enum class SweepTarget { stride, scenario, bench, drives };

struct SweepKey {
  std::string key;                  // as given, e.g. "hip.load_mass_kg": the column's name
  std::vector<std::string> values;  // as given, each a YAML value
  SweepTarget target = SweepTarget::scenario;
  std::string path;                 // the key path inside its file (no "bench." prefix)
};

// "KEY=V1,V2,..." (commas inside [] or {} belong to a value). ConfigError for an empty key or value.
SweepKey parse_vary(const std::string& text);

// Every combination of the keys' values, the first key's changing slowest; each one value per key.
std::vector<std::vector<std::string>> sweep_combinations(const std::vector<SweepKey>& keys);

// The folder of a combination, "key=value,key=value": every character but ASCII letters, digits and
// . _ + - becomes '_' (a list's brackets and commas, a '/'), so that it is one plain folder name.
std::string combination_folder(const std::vector<SweepKey>& keys, const std::vector<std::string>& values);

// The files a sweep edits, as read once.
struct SweepSources {
  std::string scenario_file;   // as given
  std::string scenario_text;
  YAML::Node scenario;         // as parsed (for its name)
  std::string bench_file;      // empty: no --config
  std::string bench_text;      // "{}" without --config
  std::string drives_file;     // the drive data's file (absolute), or the built-in's name
  std::string drives_text;     // only when a drive data key is varied
  bool bench_needed = false;   // a bench file goes to the combinations (--config, or bench or drive keys)
  bool drives_needed = false;  // a drive data key is varied
};

SweepSources read_sweep_sources(const std::string& scenario_file, const std::string& bench_file,
                                const std::vector<SweepKey>& keys);

// One combination's edited files, as text.
struct CombinationFiles {
  std::string scenario;
  std::optional<std::string> bench;   // bench.yaml, when needed
  std::optional<std::string> drives;  // drives.yaml (the bench file's `drives:` then names it)
};

// The combination's files; ConfigError "FILE:LINE:COL: KEY: ..." (the node that holds the key) for a
// key the file does not have or a value of another kind.
CombinationFiles edit_combination(const SweepSources& sources, const std::vector<SweepKey>& keys,
                                  const std::vector<std::string>& values);

}  // namespace legbench::commands
