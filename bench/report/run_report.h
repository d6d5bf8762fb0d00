#pragma once
// The report of a run, written into its folder at the end (also after a safe stop):
//   summary.json  everything below, for tools (the dashboard's past-runs page, CI, `legbench check`):
//                 verdict, checks, run id, versions, bench configuration, timing, files
//   report.md     the same for a person: verdict first, each check, the stop reason, the figures
//                 (run_figures.h: PNGs beside it), timing, events, the files of the folder
// The per-cycle data are in samples.csv and events.log (run_recorder.h), written during the run, the
// bus in bus.log (bus_log.h).

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <legbench/bench/timing/cycle_stats.h>
#include <legbench/bench/config/bench_config.h>
#include <legbench/bench/run/acceptance.h>
#include <legbench/bench/run/recording_health.h>
#include <legbench/bench/report/run_figures.h>
#include <legbench/bench/run/run_phase.h>

namespace legbench::bench {

// p50 / p99 / p99.9 / max in microseconds, as the loop's statistics give them.
using LatencyFigures = timing::LatencySummary;

struct RunSummary {
  std::string run_id;
  std::string scenario;         // name
  std::string scenario_source;  // file
  std::string bench;
  std::string bus;
  bool lockstep = false;
  std::string started_utc;  // ISO 8601
  std::string ended_utc;
  double wall_s = 0.0;       // elapsed wall time
  double run_time_s = 0.0;   // bus time: cycles x period
  double period_s = 0.0;
  std::uint64_t cycles = 0;
  std::uint64_t planned_gait_cycles = 0;  // loop cycles the gait phase should take
  std::vector<PhaseSpan> phases;
  std::string stop_reason;  // empty: the run completed
  std::string stop_detail;
  AcceptanceVerdict verdict;
  LatencyFigures wakeup_latency;
  LatencyFigures compute_time;
  std::uint64_t overruns = 0;
  bool telemetry_published = true;  // a DDS writer ran (not --no-dds); summary.json telemetry.published
  std::uint64_t telemetry_samples = 0;
  std::uint64_t telemetry_overflows = 0;     // samples the loop's ring dropped
  std::uint64_t telemetry_write_errors = 0;  // DDS writes that failed (a reader that did not keep up)
  std::vector<std::pair<std::string, std::uint64_t>> telemetry_written;  // per topic ("JointState", n)
  std::uint64_t recorded_rows = 0;
  std::uint64_t recording_lost = 0;
  std::vector<RecordingLoss> recording_losses;  // what each file could not record (recording_health.h)
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_received = 0;
  std::uint64_t tpdos_missed = 0;
  std::vector<std::string> realtime_warnings;
  std::vector<std::string> fault_notes;     // --fault specs the run never reached (their time after its end)
  std::vector<std::string> notable_events;  // faults and warnings, in order
  std::vector<std::string> features_off;    // optional drive objects missing: what went off (drive_profile.h)
  // Gait rows the model check left out for late TPDOs or late cycles, and where each stretch starts (s).
  std::size_t model_check_timing_excluded_rows = 0;
  std::vector<double> model_check_timing_excluded_from_s;
  config::BenchConfig bench_config;
  std::vector<RunFigure> figures;            // drawn into the folder (empty: no gnuplot)
  std::string figures_note;                  // why there are none, when there are none
  std::vector<std::string> files;            // the folder's files, for the report's list
};

// The versions a run was made with: legbench and the libraries that shape its numbers.
std::vector<std::pair<std::string, std::string>> run_versions();

// summary.json and report.md in dir, each whole or not at all (a temporary file, fsync, rename: never
// a 0-byte or cut summary.json); std::runtime_error naming the file and the reason when one cannot be
// written (the other may be written).
void write_run_report(const std::filesystem::path& dir, const RunSummary& summary);
void write_summary_json(const std::filesystem::path& dir, const RunSummary& summary);
void write_report_markdown(const std::filesystem::path& dir, const RunSummary& summary);
// `text` into `path` through path.tmp, synced and renamed; the temporary file is removed on failure.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);
// The terminal's summary: verdict, checks, phases, loop, events.
std::string summary_text(const RunSummary& summary);
std::string report_markdown(const RunSummary& summary);

}  // namespace legbench::bench
