// load_recorded_run: see recorded_run.h.

#include <legbench/bench/commands/recorded_run.h>

#include <algorithm>
#include <fstream>

#include <nlohmann/json.hpp>

#include <legbench/bench/config/config_error.h>
#include <legbench/bench/config/input_file.h>
#include <legbench/bench/report/check_state_json.h>

namespace legbench::commands {

namespace {

namespace fs = std::filesystem;
using config::ConfigError;

fs::path required_file(const fs::path& dir, const char* name, const char* why) {
  const fs::path path = dir / name;
  if (!fs::exists(path)) throw ConfigError(path.string() + ": missing (" + why + ")");
  // A FIFO or a device in place of a recording is refused here, not read forever.
  config::check_input_file(path, path.string(), config::kMaxRecordingFileBytes);
  return path;
}

nlohmann::json read_json(const fs::path& path) {
  const std::string text = config::read_input_file(path, path.string(), config::kMaxConfigFileBytes * 16);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& error) {
    throw ConfigError(path.string() + ": not JSON: " + error.what());
  }
}

// json[key] as T, or ConfigError naming the file and the key.
template <typename T>
T field(const nlohmann::json& json, const std::string& key, const fs::path& file) {
  try {
    return json.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw ConfigError(file.string() + ": no `" + key + "` of the expected type");
  }
}

DaemonVerdict read_verdict(const nlohmann::json& verdict, const fs::path& file) {
  DaemonVerdict out;
  out.file = file;
  out.passed = field<bool>(verdict, "passed", file);
  if (!verdict.contains("checks") || !verdict["checks"].is_array()) throw ConfigError(file.string() + ": no `checks` list");
  for (const nlohmann::json& c : verdict["checks"]) {
    DaemonCheck check{.name = field<std::string>(c, "name", file), .limit = field<double>(c, "limit", file),
                      .state = bench::check_state_in_json(c), .stated = bench::has_check_state(c)};
    if (!check.stated) field<bool>(c, "passed", file);  // an old file: `passed` it must have
    // Not judged: measured null, nothing to compare.
    if (check.state != telemetry::CheckState::not_judged) check.measured = field<double>(c, "measured", file);
    out.checks.push_back(std::move(check));
  }
  return out;
}

// One CSV line into its fields, with RFC 4180 quotes ("a, b" and "" inside quotes).
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

// The last complete row of run_status.csv, by column name.
struct LastRunStatus {
  std::vector<std::string> header;
  std::vector<std::string> row;
  const fs::path* file = nullptr;

  double number(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw ConfigError(file->string() + ": no column " + name);
    const std::string& text = row[static_cast<std::size_t>(it - header.begin())];
    try {
      return std::stod(text);
    } catch (const std::exception&) {
      throw ConfigError(file->string() + ": " + name + ": not a number: '" + text + "'");
    }
  }
};

std::optional<LastRunStatus> last_run_status(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path.string() + ": cannot read it");
  LastRunStatus last;
  last.file = &path;
  std::string line;
  if (!std::getline(in, line)) throw ConfigError(path.string() + ":1: no header line");
  last.header = csv_fields(line);
  bool any = false;
  while (std::getline(in, line)) {
    std::vector<std::string> fields = csv_fields(line);
    if (fields.size() != last.header.size()) continue;  // a line cut off by an interrupted recording
    last.row = std::move(fields);
    any = true;
  }
  if (!any) return std::nullopt;
  return last;
}

void load_dds_recording(RecordedRun& run) {
  const fs::path acceptance = required_file(run.dir, "acceptance.json",
                                            "no verdict of the daemon came: did the recording end before the run?");
  const fs::path recording = required_file(run.dir, "recording.json", "not a folder made by `legbench record`");
  const fs::path status = required_file(run.dir, "run_status.csv", "not a folder made by `legbench record`");
  const nlohmann::json acceptance_json = read_json(acceptance);
  run.daemon = read_verdict(acceptance_json, acceptance);
  const nlohmann::json recording_json = read_json(recording);
  run.run_id = field<std::string>(recording_json, "run_id", recording);
  run.telemetry_loss = field<std::uint64_t>(recording_json, "telemetry_lost", recording);
  const nlohmann::json& info = recording_json.contains("run_info") ? recording_json["run_info"] : nlohmann::json();
  if (!info.is_object()) throw ConfigError(recording.string() + ": no run_info: the recording never got the run's RunInfo");
  run.lockstep = field<bool>(info, "lockstep", recording);
  if (info.value("scenario_yaml_truncated", false)) {
    throw ConfigError(run.scenario_yaml.string() + ": cut off: the scenario file is longer than RunInfo carries");
  }
  const std::optional<LastRunStatus> last = last_run_status(status);
  if (!last) throw ConfigError(status.string() + ": no RunStatus was recorded (the plan and the loop's timing are in it)");
  run.planned_gait_cycles = static_cast<std::uint64_t>(last->number("planned_gait_cycles"));
  run.overruns = static_cast<std::uint64_t>(last->number("overruns"));
  run.wakeup_latency_p999_us = last->number("wakeup_p999_us");
  if (run.planned_gait_cycles == 0) {
    run.notes.push_back("the RunStatus has no planned gait cycles (a daemon older than the recorder?): `completed` "
                        "cannot be judged");
  }
  const std::string last_phase = last->row.front();
  if (last_phase != "report") {
    run.notes.push_back("the last RunStatus is from phase " + last_phase +
                        ", not the end of the run: overruns and wake-up latency may be short of the daemon's");
  }
  if (!field<bool>(recording_json, "complete", recording)) {
    run.notes.push_back("recording.json says the recording is not complete");
  }
}

void load_run_folder(RecordedRun& run, const fs::path& report) {
  const nlohmann::json json = read_json(report);
  run.run_id = field<std::string>(json, "run_id", report);
  if (!json.contains("verdict")) throw ConfigError(report.string() + ": no `verdict`");
  run.daemon = read_verdict(json["verdict"], report);
  run.lockstep = field<std::string>(json, "mode", report) == "lockstep";
  run.planned_gait_cycles = field<std::uint64_t>(json, "planned_gait_cycles", report);
  run.safe_stopped = json.contains("stop") && !json["stop"].is_null();
  if (!json.contains("loop")) throw ConfigError(report.string() + ": no `loop`");
  const nlohmann::json& loop = json["loop"];
  run.overruns = field<std::uint64_t>(loop, "overruns", report);
  if (!loop.contains("wakeup_latency")) throw ConfigError(report.string() + ": no `loop.wakeup_latency`");
  run.wakeup_latency_p999_us = field<double>(loop["wakeup_latency"], "p999_us", report);
  if (!json.contains("telemetry")) throw ConfigError(report.string() + ": no `telemetry`");
  // The ring's overflows and the failed DDS writes (reports before write_errors have only the first).
  run.telemetry_loss = field<std::uint64_t>(json["telemetry"], "overflows", report) +
                       json["telemetry"].value("write_errors", std::uint64_t{0});
  // Before `published`: a daemon with a DDS writer counted every topic in `written`, one --no-dds none.
  const nlohmann::json& telemetry = json["telemetry"];
  const bool any_written = telemetry.contains("written") && telemetry["written"].is_object() && !telemetry["written"].empty();
  run.telemetry_published = telemetry.contains("published") ? field<bool>(telemetry, "published", report) : any_written;
  // Reports from before the drive profiles have neither: every drive was an epos4 then.
  if (json.contains("features_off")) run.features_off = field<std::vector<std::string>>(json, "features_off", report);
  if (json.contains("bench_config") && json["bench_config"].is_object() && json["bench_config"].contains("profiles")) {
    const nlohmann::json& profiles = json["bench_config"]["profiles"];
    std::array<config::DriveProfileKind, plant::kJointCount> kinds{};
    for (int j = 0; j < plant::kJointCount; ++j) {
      const char* joint = plant::kJointNames[static_cast<std::size_t>(j)];
      const std::string key = std::string("bench_config.profiles.") + joint;
      if (!profiles.is_object() || !profiles.contains(joint) || !profiles[joint].is_string()) {
        throw ConfigError(report.string() + ": no `" + key + "` of the expected type");
      }
      const std::string name = profiles[joint].get<std::string>();
      const std::optional<config::DriveProfileKind> kind = config::drive_profile_named(name);
      if (!kind) throw ConfigError(report.string() + ": `" + key + "`: '" + name + "' is not a drive profile (epos4 or cia402)");
      kinds[static_cast<std::size_t>(j)] = *kind;
    }
    run.profiles = kinds;
  }
}

bool has_samples(const fs::path& dir) { return fs::is_regular_file(dir / "samples.csv"); }

}  // namespace

RecordedRun load_recorded_run(const fs::path& given) {
  if (!fs::is_directory(given)) throw ConfigError(given.string() + ": not a folder");
  RecordedRun run;
  run.dir = given;
  // `legbench record --out DIR` with one run in it: that run's folder.
  if (!has_samples(given)) {
    std::vector<fs::path> runs;
    for (const auto& entry : fs::directory_iterator(given)) {
      if (entry.is_directory() && has_samples(entry.path())) runs.push_back(entry.path());
    }
    if (runs.size() == 1) run.dir = runs.front();
  }
  run.samples_csv = required_file(run.dir, "samples.csv", "the run's rows");
  run.events_log = required_file(run.dir, "events.log", "the run's events");
  run.scenario_yaml = required_file(run.dir, "scenario.yaml", "the scenario the run is judged by");
  // The daemon's report has had two names; either one makes a run folder.
  for (const char* name : {"report.json", "summary.json"}) {
    if (fs::is_regular_file(run.dir / name)) {
      run.kind = RecordedRunKind::run_folder;
      load_run_folder(run, run.dir / name);
      return run;
    }
  }
  if (!fs::is_regular_file(run.dir / "recording.json") && !fs::is_regular_file(run.dir / "acceptance.json")) {
    throw ConfigError(run.dir.string() +
                      ": neither a run folder of `legbench run` (no summary.json) nor a recording of `legbench record` "
                      "(no recording.json or acceptance.json)");
  }
  run.kind = RecordedRunKind::dds_recording;
  load_dds_recording(run);
  return run;
}

}  // namespace legbench::commands
