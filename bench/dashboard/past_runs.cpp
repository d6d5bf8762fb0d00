// Past runs from their folders: see past_runs.h.

#include <legbench/bench/dashboard/past_runs.h>

#include <algorithm>
#include <sstream>
#include <vector>

#include <legbench/bench/config/config_error.h>
#include <legbench/bench/dashboard/confined_directory.h>
#include <legbench/bench/dashboard/envelope_bucket.h>
#include <legbench/bench/dashboard/plot_streams.h>
#include <legbench/bench/report/check_state_json.h>
#include <legbench/bench/report/samples_table.h>

namespace legbench::dashboard {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// What is read of a run folder at most: a summary or an event log beyond these is not a run's.
constexpr std::uint64_t kMaxSummaryBytes = 16ull << 20;
constexpr std::uint64_t kMaxEventsBytes = 64ull << 20;
constexpr std::uint64_t kMaxSamplesBytes = 512ull << 20;

std::optional<json> read_json(const ConfinedDirectory& dir, const std::string& name) {
  const std::optional<std::string> text = dir.read_file(name, kMaxSummaryBytes);
  if (!text) return std::nullopt;
  json value = json::parse(*text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) return std::nullopt;
  return value;
}

template <typename T>
T value_or(const json& object, const char* key, T fallback) {
  const auto it = object.find(key);
  if (it == object.end() || it->is_null()) return fallback;
  try {
    return it->get<T>();
  } catch (const json::exception&) {
    return fallback;
  }
}

json list_entry(const std::string& folder, const json& summary) {
  json entry = {{"folder", folder}};
  entry["run_id"] = value_or<std::string>(summary, "run_id", "");
  const json scenario = summary.value("scenario", json::object());
  entry["scenario"] = scenario.is_object() ? value_or<std::string>(scenario, "name", "") : "";
  entry["bench"] = value_or<std::string>(summary, "bench", "");
  entry["started_utc"] = value_or<std::string>(summary, "started_utc", "");
  entry["ended_utc"] = value_or<std::string>(summary, "ended_utc", "");
  const json verdict = summary.value("verdict", json::object());
  entry["passed"] = verdict.is_object() ? value_or<bool>(verdict, "passed", false) : false;
  entry["not_judged"] = verdict.is_object() ? bench::not_judged_in_json(verdict.value("checks", json())) : 0;
  const json stop = summary.value("stop", json());
  entry["stop"] = stop.is_object() ? stop.value("reason", json()) : json();
  entry["lockstep"] = value_or<std::string>(summary, "mode", "") == "lockstep";
  entry["cycles"] = value_or<std::uint64_t>(summary, "cycles", 0);
  return entry;
}

// "0.000000 info drive.knee: boot-up: boot-up" (bench/run/events_log.h)
json parse_event_line(const std::string& line) {
  std::istringstream in(line);
  double time_s = 0;
  std::string severity;
  in >> time_s >> severity;
  std::string rest;
  std::getline(in, rest);
  if (!rest.empty() && rest.front() == ' ') rest.erase(0, 1);
  const std::size_t colon = rest.find(": ");
  json event = {{"time_s", time_s}, {"severity", severity}};
  event["source"] = colon == std::string::npos ? "" : rest.substr(0, colon);
  event["text"] = colon == std::string::npos ? rest : rest.substr(colon + 2);
  return event;
}

template <typename Values>
json stream_points(const bench::SamplesTable& table, std::size_t series, std::size_t max_points, Values values) {
  const std::vector<double>& time = table.column("run_time_s");
  const std::size_t per_point = std::max<std::size_t>(1, (table.rows() + max_points - 1) / std::max<std::size_t>(1, max_points));
  EnvelopeBucket bucket(series);
  std::vector<double> row_values(series);
  json points = json::array();
  for (std::size_t row = 0; row < table.rows(); ++row) {
    values(table, row, std::span<double>(row_values));
    bucket.add(time[row], row_values);
    if (bucket.samples() == per_point) points.push_back(to_json(bucket.take()));
  }
  if (!bucket.empty()) points.push_back(to_json(bucket.take()));
  return points;
}

}  // namespace

json to_json(const EnvelopePoint& p) {
  return {{"t", {p.t_first_s, p.t_last_s}}, {"n", p.samples}, {"min", p.min}, {"max", p.max}, {"last", p.last}};
}

bool is_run_folder_name(const std::string& name) {
  if (name.empty() || name == "." || name == ".." || name.size() > 200) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_' ||
           c == '.';
  });
}

json list_past_runs(const fs::path& runs_dir) {
  json list = json::array();
  const std::optional<ConfinedDirectory> runs = ConfinedDirectory::open_root(runs_dir);
  if (!runs) return list;
  // Only what load_past_run and the file route would open: real folders (no symlinks) with a
  // summary.json that is a regular file. Newest first: the names start with the UTC time.
  std::vector<std::string> folders = runs->directories();
  std::sort(folders.rbegin(), folders.rend());
  for (const std::string& folder : folders) {
    if (!is_run_folder_name(folder)) continue;
    const std::optional<ConfinedDirectory> dir = runs->open_directory(folder);
    if (!dir) continue;
    const std::vector<std::string> files = dir->regular_files();
    if (!std::binary_search(files.begin(), files.end(), "summary.json")) continue;
    const std::optional<json> summary = read_json(*dir, "summary.json");
    if (!summary || !summary->is_object()) {
      list.push_back({{"folder", folder}, {"error", "summary.json cannot be read"}});
      continue;
    }
    list.push_back(list_entry(folder, *summary));
  }
  return list;
}

std::optional<json> load_past_run(const fs::path& runs_dir, const std::string& folder, std::size_t max_points) {
  if (!is_run_folder_name(folder)) return std::nullopt;
  const std::optional<ConfinedDirectory> runs = ConfinedDirectory::open_root(runs_dir);
  if (!runs) return std::nullopt;
  const std::optional<ConfinedDirectory> dir = runs->open_directory(folder);
  if (!dir) return std::nullopt;
  json run = {{"folder", folder}};
  run["summary"] = read_json(*dir, "summary.json").value_or(json());

  json events = json::array();
  if (const std::optional<std::string> log = dir->read_file("events.log", kMaxEventsBytes)) {
    std::istringstream events_in(*log);
    for (std::string line; std::getline(events_in, line);) {
      if (!line.empty()) events.push_back(parse_event_line(line));
    }
  }
  run["events"] = std::move(events);

  // The files the file route serves: plain names of regular files.
  std::vector<std::string> files;
  for (const std::string& name : dir->regular_files()) {
    if (is_run_folder_name(name)) files.push_back(name);
  }
  run["files"] = files;

  json streams = json::object();
  if (std::binary_search(files.begin(), files.end(), "samples.csv")) {
    const std::optional<std::string> csv = dir->read_file("samples.csv", kMaxSamplesBytes);
    const std::string source = folder + "/samples.csv";
    if (!csv) throw config::ConfigError(source + ": cannot be read (or is larger than 512 MiB)");
    std::istringstream csv_in(*csv);
    const bench::SamplesTable table = bench::SamplesTable::read_csv(csv_in, source);
    streams["joints"] = {{"names", joint_series_names()},
                         {"points", stream_points(table, kJointSeries, max_points,
                                                  [](const bench::SamplesTable& t, std::size_t r, std::span<double> out) {
                                                    joint_series_values(t, r, out);
                                                  })}};
    streams["contact"] = {{"names", contact_series_names()},
                          {"points", stream_points(table, kContactSeries, max_points,
                                                   [](const bench::SamplesTable& t, std::size_t r, std::span<double> out) {
                                                     contact_series_values(t, r, out);
                                                   })}};
  }
  run["streams"] = std::move(streams);
  return run;
}

}  // namespace legbench::dashboard
