#pragma once
// The report of a run, written into its folder at the end (also after a safe stop):
//   report.json   everything below, for tools (the dashboard's past-runs page, CI)
//   summary.txt   the same for a person: verdict first, then each check, the stop reason, timing
// The per-cycle data are in samples.csv and events.log (run_recorder.h), written during the run.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/loop/cycle_stats.h"
#include "bench/run/acceptance.h"
#include "bench/run/run_phase.h"

namespace legbench::bench {

// p50 / p99 / p99.9 / max in microseconds, as the loop's statistics give them.
using LatencyFigures = loop::LatencySummary;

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
  std::uint64_t telemetry_samples = 0;
  std::uint64_t telemetry_overflows = 0;
  std::uint64_t recorded_rows = 0;
  std::uint64_t recording_lost = 0;
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_received = 0;
  std::uint64_t tpdos_missed = 0;
  std::vector<std::string> realtime_warnings;
  std::vector<std::string> notable_events;  // faults and warnings, in order
};

// report.json and summary.txt in dir; std::runtime_error naming the file when one cannot be written.
void write_run_report(const std::filesystem::path& dir, const RunSummary& summary);
std::string summary_text(const RunSummary& summary);

}  // namespace legbench::bench
