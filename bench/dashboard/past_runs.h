#pragma once
// Past runs for the dashboard: the run folders the daemon writes (runs/<UTC>-<scenario>/, see
// bench/report/run_report.h), listed from their summary.json and opened into the same plot streams as
// the live feed (plot_streams.h), downsampled with the same envelopes.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace legbench::dashboard {

// Every folder of `runs_dir` with a summary.json, newest first (the folder names start with the UTC
// time): [{folder, run_id, scenario, bench, started_utc, ended_utc, passed, not_judged, stop, lockstep,
// cycles}] (not_judged: how many checks of the verdict were not judged, bench/report/check_state_json.h).
// A summary.json that cannot be read is listed with "error". No runs_dir: an empty list. Everything
// is read through ConfinedDirectory (confined_directory.h): a symlinked run folder, or one whose
// summary.json is a symlink, is not listed, as the file route would not serve it.
nlohmann::json list_past_runs(const std::filesystem::path& runs_dir);

// A folder name as listed: one path component of plain characters, nothing that leaves runs_dir.
bool is_run_folder_name(const std::string& name);

// One past run: {folder, summary, events: [{time_s, severity, source, text}], files: [...] (the
// regular files with plain names, those the file route serves),
// streams: {joints: {names, points}, contact: {names, points}}} with at most `max_points` points per
// stream; points are {t: [first, last], min, max, last}. nullopt when there is no such run folder.
// config::ConfigError for a samples.csv that cannot be read.
std::optional<nlohmann::json> load_past_run(const std::filesystem::path& runs_dir, const std::string& folder,
                                            std::size_t max_points = 1500);

// A point as the feed and the API send it.
struct EnvelopePoint;
nlohmann::json to_json(const EnvelopePoint& point);

}  // namespace legbench::dashboard
