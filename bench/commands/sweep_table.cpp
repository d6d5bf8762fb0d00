#include <legbench/bench/commands/sweep_table.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <legbench/bench/run/text_escaping.h>

namespace legbench::commands {

namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

// The run folders `legbench run --out FOLDER` made: each a folder with a summary.json; named
// <UTC time>-<scenario>, so that the newest sorts last.
std::vector<fs::path> run_folders(const fs::path& dir) {
  std::vector<fs::path> found;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(dir, error)) {
    if (entry.is_directory() && fs::exists(entry.path() / "summary.json")) found.push_back(entry.path());
  }
  std::sort(found.begin(), found.end());
  return found;
}

std::string verdict_of(int exit_code) {
  switch (exit_code) {
    case 0: return "PASS";
    case 1: return "FAIL";
    case 3: return "STOPPED";
    default: return "ERROR";
  }
}

// A CSV field (RFC 4180): quoted when it holds a comma, a quote or a line break (a list's value does).
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

// The shortest text that reads back as the same double: the figures are those of summary.json.
std::string number_text(double value) { return fmt::format("{}", value); }

const SweepCheck* find_check(const SweepRow& row, const std::string& name) {
  for (const SweepCheck& check : row.checks) {
    if (check.name == name) return &check;
  }
  return nullptr;
}

}  // namespace

SweepRow read_sweep_row(const fs::path& sweep_dir, const std::string& folder, std::vector<std::string> values,
                        std::optional<int> exit_code) {
  SweepRow row;
  row.values = std::move(values);
  row.folder = folder;
  const fs::path dir = sweep_dir / folder;
  if (!exit_code) {
    std::istringstream text(read_text(dir / kExitCodeFile));
    int code = 0;
    if (text >> code) exit_code = code;
  }
  const std::vector<fs::path> runs = run_folders(dir);
  bool summary_read = false;
  if (!runs.empty()) {
    row.run_folder = (fs::path(folder) / runs.back().filename()).string();
    try {
      const nlohmann::json summary = nlohmann::json::parse(read_text(runs.back() / "summary.json"));
      for (const nlohmann::json& check : summary.at("verdict").at("checks")) {
        SweepCheck c;
        c.name = check.at("name").get<std::string>();
        if (check.at("measured").is_number()) c.measured = check.at("measured").get<double>();
        c.state = check.value("state", std::string());
        c.unit = check.value("unit", std::string());
        row.checks.push_back(std::move(c));
      }
      const nlohmann::json& stop = summary.at("stop");
      if (stop.is_object()) row.note = stop.value("reason", std::string()) + ": " + stop.value("detail", std::string());
      // A run folder from another machine (`--plan`) has no exit code beside it: the summary's.
      if (!exit_code) exit_code = stop.is_object() ? 3 : summary.at("verdict").at("passed").get<bool>() ? 0 : 1;
      summary_read = true;
    } catch (const std::exception& error) {
      row.note = runs.back().string() + "/summary.json: " + error.what();
      row.checks.clear();
    }
  } else {
    row.note = "no run folder with a summary.json";
  }
  row.exit_code = exit_code;
  // Without the run's summary there are no figures to judge by, whatever the exit code says.
  row.verdict = exit_code && summary_read ? verdict_of(*exit_code) : "ERROR";
  return row;
}

std::vector<std::string> sweep_check_names(const std::vector<SweepRow>& rows) {
  std::vector<std::string> names;
  for (const SweepRow& row : rows) {
    for (const SweepCheck& check : row.checks) {
      if (std::find(names.begin(), names.end(), check.name) == names.end()) names.push_back(check.name);
    }
  }
  return names;
}

std::string sweep_csv(const std::vector<std::string>& keys, const std::vector<SweepRow>& rows) {
  const std::vector<std::string> checks = sweep_check_names(rows);
  std::string csv;
  for (const std::string& key : keys) csv += csv_field(key) + ",";
  csv += "verdict,exit_code";
  for (const std::string& name : checks) csv += fmt::format(",{}", csv_field(name));
  csv += "\n";
  for (const SweepRow& row : rows) {
    for (const std::string& value : row.values) csv += csv_field(value) + ",";
    csv += row.verdict + "," + (row.exit_code ? std::to_string(*row.exit_code) : "");
    for (const std::string& name : checks) {
      const SweepCheck* check = find_check(row, name);
      csv += ',';
      if (check != nullptr && check->measured) csv += number_text(*check->measured);
    }
    csv += "\n";
  }
  return csv;
}

std::string sweep_markdown(const std::string& title, const std::vector<std::string>& keys,
                           const std::vector<SweepRow>& rows, const std::string& notes) {
  const std::vector<std::string> checks = sweep_check_names(rows);
  std::string md = fmt::format("# {}\n\n", bench::markdown_escaped(title));
  std::size_t passed = 0;
  for (const SweepRow& row : rows) passed += row.verdict == "PASS" ? 1 : 0;
  md += fmt::format("{} of {} runs passed. A failed check's figure is in bold; — is a check not judged.\n\n", passed,
                    rows.size());
  std::string header = "|";
  std::string rule = "|";
  for (const std::string& key : keys) {
    header += fmt::format(" {} |", bench::markdown_escaped(key));
    rule += "---|";
  }
  header += " verdict |";
  rule += "---|";
  for (const std::string& name : checks) {
    header += fmt::format(" {} |", bench::markdown_escaped(name));
    rule += "---:|";
  }
  md += fmt::format("{}\n{}\n", header, rule);
  for (const SweepRow& row : rows) {
    md += "|";
    for (const std::string& value : row.values) md += fmt::format(" {} |", bench::markdown_escaped(value));
    md += row.verdict == "PASS" ? fmt::format(" {} |", row.verdict) : fmt::format(" **{}** |", row.verdict);
    for (const std::string& name : checks) {
      const SweepCheck* check = find_check(row, name);
      if (check == nullptr || !check->measured) {
        md += " — |";
      } else {
        const std::string figure = fmt::format("{:.4g}", *check->measured);
        md += check->state == "failed" ? fmt::format(" **{}** |", figure) : fmt::format(" {} |", figure);
      }
    }
    md += "\n";
  }
  bool any_note = false;
  for (const SweepRow& row : rows) {
    if (row.note.empty()) continue;
    if (!any_note) md += "\n## Runs that did not complete\n\n";
    any_note = true;
    md += fmt::format("- `{}`: {}\n", row.folder, bench::markdown_escaped(row.note));
  }
  if (!notes.empty()) md += "\n" + notes + "\n";
  return md;
}

}  // namespace legbench::commands
