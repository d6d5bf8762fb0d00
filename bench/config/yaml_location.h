#pragma once
// Checked reading of YAML configuration files. Every error is a ConfigError whose message is
// "FILE:LINE:COL: key.path: message", LINE and COL 1-based, pointing at the offending node (for a missing
// key: at the map that should hold it). A file that cannot be read gives "FILE: cannot open: reason".
//
// YamlMap reads one mapping node: it rejects keys it does not know (suggesting the closest known one) and
// duplicate keys, and hands out its values with their key paths. The to_* functions convert scalar and
// sequence nodes, with the error at the node.

#include <cstddef>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include <legbench/bench/config/config_error.h>

namespace legbench::config {

// "FILE:LINE:COL" (1-based); a null mark gives "FILE:1:1".
std::string format_location(const std::string& file, const YAML::Mark& mark);

// Throws ConfigError("FILE:LINE:COL: key_path: message"). An empty key_path prints as "(root)".
[[noreturn]] void fail_at(const std::string& file, const YAML::Mark& mark, const std::string& key_path,
                          const std::string& message);
[[noreturn]] void fail_at(const std::string& file, const YAML::Node& node, const std::string& key_path,
                          const std::string& message);

// Parses YAML text of exactly one document; a syntax error becomes "NAME:LINE:COL: (syntax): what
// yaml-cpp said", a second document "NAME:LINE:COL: (document): ...".
YAML::Node parse_yaml(const std::string& text, const std::string& display_name);
// Reads a whole regular file of at most kMaxConfigFileBytes (bench/config/input_file.h); "NAME: cannot
// open: reason", "NAME: too large ..." if it cannot.
std::string read_config_file(const std::filesystem::path& path, const std::string& display_name);
// Reads and parses a file; display_name is what errors call it (normally the path as the user gave it).
YAML::Node load_yaml_file(const std::filesystem::path& path, const std::string& display_name);

// "a.b" + "c" -> "a.b.c"; "" + "c" -> "c".
std::string join_key_path(const std::string& parent, std::string_view key);
// Levenshtein distance (case-sensitive).
std::size_t edit_distance(std::string_view a, std::string_view b);
// The known key closest to `key`, if it is close enough to be a plausible typo.
std::optional<std::string> closest_key(std::string_view key, const std::vector<std::string>& known);

// A short name of a node's type for messages: "a number", "a list", "a map", "nothing (null)".
std::string describe_node(const YAML::Node& node);

// Scalar and sequence conversions; errors at the node, with its key path.
double to_number(const std::string& file, const YAML::Node& node, const std::string& path);  // finite
long long to_integer(const std::string& file, const YAML::Node& node, const std::string& path);
bool to_bool(const std::string& file, const YAML::Node& node, const std::string& path);
std::string to_string(const std::string& file, const YAML::Node& node, const std::string& path);
// A sequence; with expected_size, exactly that many items.
std::vector<YAML::Node> to_sequence(const std::string& file, const YAML::Node& node, const std::string& path,
                                    std::optional<std::size_t> expected_size = std::nullopt);
// A sequence of exactly `size` finite numbers.
std::vector<double> to_numbers(const std::string& file, const YAML::Node& node, const std::string& path,
                               std::size_t size);

class YamlMap {
 public:
  // `node` must be a map whose keys are all in known_keys (each unknown key is an error at the key, with
  // a suggestion); duplicate keys are errors too.
  YamlMap(std::string file, const YAML::Node& node, std::string path, std::vector<std::string> known_keys);
  YamlMap(std::string file, const YAML::Node& node, std::string path, std::initializer_list<const char*> known_keys);

  bool has(std::string_view key) const;
  // The value, or an undefined node if the key is absent.
  YAML::Node get(std::string_view key) const;
  // The value; absent -> "FILE:L:C (of this map): path.key: missing required key".
  YAML::Node require(std::string_view key, const std::string& hint = {}) const;
  // Where the key itself is written (for errors about a key that may not be there).
  YAML::Mark key_mark(std::string_view key) const;

  double number(std::string_view key) const;
  std::optional<double> optional_number(std::string_view key) const;
  std::string string(std::string_view key) const;
  std::optional<std::string> optional_string(std::string_view key) const;
  std::optional<bool> optional_bool(std::string_view key) const;

  // The key path of a child ("trajectory.joints" + "knee").
  std::string path(std::string_view key) const { return join_key_path(path_, key); }
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  const YAML::Node& node() const { return node_; }
  YAML::Mark mark() const { return node_.Mark(); }

  [[noreturn]] void fail(std::string_view key, const std::string& message) const;  // at the key's value

 private:
  struct Entry {
    std::string key;
    YAML::Node key_node;
    YAML::Node value;
  };
  const Entry* find(std::string_view key) const;

  std::string file_;
  YAML::Node node_;
  std::string path_;
  std::vector<Entry> entries_;
};

}  // namespace legbench::config
