#include <legbench/bench/config/yaml_location.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>
#include <utility>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <legbench/bench/config/input_file.h>
#include <legbench/bench/config/text_checks.h>

namespace legbench::config {

std::string format_location(const std::string& file, const YAML::Mark& mark) {
  const int line = mark.is_null() || mark.line < 0 ? 1 : mark.line + 1;
  const int column = mark.is_null() || mark.column < 0 ? 1 : mark.column + 1;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

void fail_at(const std::string& file, const YAML::Mark& mark, const std::string& key_path,
             const std::string& message) {
  throw ConfigError(format_location(file, mark) + ": " + (key_path.empty() ? "(root)" : key_path) + ": " +
                    message);
}

void fail_at(const std::string& file, const YAML::Node& node, const std::string& key_path,
             const std::string& message) {
  fail_at(file, node.IsDefined() ? node.Mark() : YAML::Mark::null_mark(), key_path, message);
}

namespace {

// Takes the parser's events and keeps where the last document started.
class DocumentMarks final : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override { start = mark; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
  YAML::Mark start = YAML::Mark::null_mark();
};

// Where a second document starts, if the text has one. Some malformed texts ("!,") leave yaml-cpp's
// parser making empty documents at one place forever: that is a syntax error there.
std::optional<YAML::Mark> second_document(const std::string& text, const std::string& display_name) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentMarks marks;
  if (!parser.HandleNextDocument(marks)) return std::nullopt;
  if (!parser.HandleNextDocument(marks)) return std::nullopt;
  const YAML::Mark second = marks.start;
  if (parser.HandleNextDocument(marks) && marks.start.pos == second.pos) {
    fail_at(display_name, second, "(syntax)", "invalid YAML: the parser cannot get past this point");
  }
  return second;
}


}  // namespace

YAML::Node parse_yaml(const std::string& text, const std::string& display_name) {
  try {
    // A second document would be silently ignored: most likely two files pasted into one. Counted
    // with the event parser, at most two documents (YAML::LoadAll loops forever on some inputs).
    if (const std::optional<YAML::Mark> second = second_document(text, display_name)) {
      fail_at(display_name, *second, "(document)",
              "a second YAML document (after '---'); a configuration file holds exactly one");
    }
    return YAML::Load(text);
  } catch (const YAML::ParserException& error) {
    fail_at(display_name, error.mark, "(syntax)", "invalid YAML: " + error.msg);
  } catch (const YAML::Exception& error) {
    fail_at(display_name, error.mark, "(syntax)", "invalid YAML: " + error.msg);
  }
}

std::string read_config_file(const std::filesystem::path& path, const std::string& display_name) {
  std::string text = read_input_file(path, display_name, kMaxConfigFileBytes);
  // YAML is UTF-8 here; what is not would reach reports, JSON and DDS strings (the scenario's text
  // travels in RunInfo).
  if (const std::size_t at = first_invalid_utf8(text); at != std::string::npos) {
    YAML::Mark mark;
    mark.line = static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
    const std::size_t newline = at == 0 ? std::string::npos : text.rfind('\n', at - 1);
    mark.column = static_cast<int>(newline == std::string::npos ? at : at - newline - 1);
    fail_at(display_name, mark, "(encoding)", "not UTF-8 (" + byte_text(static_cast<unsigned char>(text[at])) + ")");
  }
  return text;
}

YAML::Node load_yaml_file(const std::filesystem::path& path, const std::string& display_name) {
  return parse_yaml(read_config_file(path, display_name), display_name);
}

std::string join_key_path(const std::string& parent, std::string_view key) {
  if (parent.empty()) return std::string(key);
  std::string out = parent;
  out += '.';
  out += key;
  return out;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const std::size_t substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      row[j] = std::min({above + 1, row[j - 1] + 1, substitution});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::optional<std::string> closest_key(std::string_view key, const std::vector<std::string>& known) {
  std::optional<std::string> best;
  std::size_t best_distance = 0;
  for (const std::string& candidate : known) {
    const std::size_t d = edit_distance(key, candidate);
    if (!best || d < best_distance) {
      best = candidate;
      best_distance = d;
    }
  }
  // A plausible typo: a third of the longer name, at least 2 edits; or one name contains the other.
  if (best) {
    const std::size_t longest = std::max(key.size(), best->size());
    const bool contains = !key.empty() && (best->find(key) != std::string::npos ||
                                           key.find(*best) != std::string_view::npos);
    if (best_distance <= std::max<std::size_t>(2, longest / 3) || contains) return best;
  }
  return std::nullopt;
}

std::string describe_node(const YAML::Node& node) {
  if (!node.IsDefined()) return "nothing";
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "nothing (null)";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

namespace {

[[noreturn]] void expected(const std::string& file, const YAML::Node& node, const std::string& path,
                           const std::string& what) {
  fail_at(file, node, path, "expected " + what + ", got " + describe_node(node));
}

}  // namespace

double to_number(const std::string& file, const YAML::Node& node, const std::string& path) {
  if (!node.IsDefined() || !node.IsScalar()) expected(file, node, path, "a number");
  std::string_view text = node.Scalar();
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double value = 0.0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || result.ec != std::errc() || result.ptr != text.data() + text.size()) {
    expected(file, node, path, "a number");
  }
  if (!std::isfinite(value)) fail_at(file, node, path, "expected a finite number, got '" + node.Scalar() + "'");
  return value;
}

long long to_integer(const std::string& file, const YAML::Node& node, const std::string& path) {
  if (!node.IsDefined() || !node.IsScalar()) expected(file, node, path, "an integer");
  std::string_view text = node.Scalar();
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  long long value = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || result.ec != std::errc() || result.ptr != text.data() + text.size()) {
    expected(file, node, path, "an integer");
  }
  return value;
}

bool to_bool(const std::string& file, const YAML::Node& node, const std::string& path) {
  if (node.IsDefined() && node.IsScalar()) {
    const std::string& s = node.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  expected(file, node, path, "true or false");
}

std::string to_string(const std::string& file, const YAML::Node& node, const std::string& path) {
  if (!node.IsDefined() || !node.IsScalar()) expected(file, node, path, "a text");
  return node.Scalar();
}

std::vector<YAML::Node> to_sequence(const std::string& file, const YAML::Node& node, const std::string& path,
                                    std::optional<std::size_t> expected_size) {
  if (!node.IsDefined() || !node.IsSequence()) {
    expected(file, node, path,
             expected_size ? "a list of " + std::to_string(*expected_size) + " items" : std::string("a list"));
  }
  std::vector<YAML::Node> items;
  items.reserve(node.size());
  for (const YAML::Node& item : node) items.push_back(item);
  if (expected_size && items.size() != *expected_size) {
    fail_at(file, node, path,
            "expected a list of " + std::to_string(*expected_size) + " items, got " + std::to_string(items.size()));
  }
  return items;
}

std::vector<double> to_numbers(const std::string& file, const YAML::Node& node, const std::string& path,
                               std::size_t size) {
  const std::vector<YAML::Node> items = to_sequence(file, node, path, size);
  std::vector<double> out;
  out.reserve(size);
  for (const YAML::Node& item : items) out.push_back(to_number(file, item, path));
  return out;
}

YamlMap::YamlMap(std::string file, const YAML::Node& node, std::string path,
                 std::initializer_list<const char*> known_keys)
    : YamlMap(std::move(file), node, std::move(path), std::vector<std::string>(known_keys.begin(), known_keys.end())) {}

YamlMap::YamlMap(std::string file, const YAML::Node& node, std::string path, std::vector<std::string> known_keys)
    : file_(std::move(file)), node_(node), path_(std::move(path)) {
  if (!node_.IsDefined() || !node_.IsMap()) expected(file_, node_, path_, "a map");
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const YAML::Node key_node = it->first;
    if (!key_node.IsScalar()) fail_at(file_, key_node, path_, "keys must be plain names, got " + describe_node(key_node));
    const std::string key = key_node.Scalar();
    if (std::find(known_keys.begin(), known_keys.end(), key) == known_keys.end()) {
      std::string message = "unknown key '" + key + "'";
      if (const auto suggestion = closest_key(key, known_keys)) {
        message += " (did you mean '" + *suggestion + "'?)";
      } else {
        message += " (known keys:";
        for (std::size_t i = 0; i < known_keys.size(); ++i) message += (i == 0 ? " " : ", ") + known_keys[i];
        message += ")";
      }
      fail_at(file_, key_node, join_key_path(path_, key), message);
    }
    if (const Entry* previous = find(key)) {
      fail_at(file_, key_node, join_key_path(path_, key),
              "duplicate key (first given at line " + std::to_string(previous->key_node.Mark().line + 1) + ")");
    }
    entries_.push_back(Entry{key, key_node, it->second});
  }
}

const YamlMap::Entry* YamlMap::find(std::string_view key) const {
  for (const Entry& entry : entries_) {
    if (entry.key == key) return &entry;
  }
  return nullptr;
}

bool YamlMap::has(std::string_view key) const { return find(key) != nullptr; }

YAML::Node YamlMap::get(std::string_view key) const {
  const Entry* entry = find(key);
  return entry ? entry->value : YAML::Node(YAML::NodeType::Undefined);
}

YAML::Node YamlMap::require(std::string_view key, const std::string& hint) const {
  const Entry* entry = find(key);
  if (!entry) fail_at(file_, node_, path(key), "missing required key" + (hint.empty() ? "" : " (" + hint + ")"));
  return entry->value;
}

YAML::Mark YamlMap::key_mark(std::string_view key) const {
  const Entry* entry = find(key);
  return entry ? entry->key_node.Mark() : node_.Mark();
}

double YamlMap::number(std::string_view key) const { return to_number(file_, require(key), path(key)); }

std::optional<double> YamlMap::optional_number(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  return to_number(file_, get(key), path(key));
}

std::string YamlMap::string(std::string_view key) const { return to_string(file_, require(key), path(key)); }

std::optional<std::string> YamlMap::optional_string(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  return to_string(file_, get(key), path(key));
}

std::optional<bool> YamlMap::optional_bool(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  return to_bool(file_, get(key), path(key));
}

void YamlMap::fail(std::string_view key, const std::string& message) const {
  const Entry* entry = find(key);
  fail_at(file_, entry ? entry->value : node_, path(key), message);
}

}  // namespace legbench::config
