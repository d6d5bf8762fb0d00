#pragma once
// A recorded run as `legbench check` reads it: either folder it accepts, its files, the daemon's verdict,
// and the figures of the run that are not in samples.csv and events.log (the loop's timing, the
// telemetry lost, the plan):
//
//   a DDS recording (`legbench record`, DIR/<run id>/)   a daemon's run folder (`legbench run`)
//   samples.csv, events.log, scenario.yaml               samples.csv, events.log, scenario.yaml
//   acceptance.json      the daemon's verdict            report.json (or summary.json): its "verdict"
//   run_status.csv       its last row: planned gait      the report: planned_gait_cycles, loop.overruns,
//                        cycles, overruns, wake-up       loop.wakeup_latency.p999_us, mode, stop,
//                        latency p99.9                   telemetry.overflows
//   recording.json       telemetry_lost (seq gaps),    features_off, bench_config.profiles
//                        run_info (lockstep, period)

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <legbench/bench/config/bench_config.h>
#include <legbench/bench/telemetry/check_state.h>
#include <legbench/plant/leg_parameters.h>

namespace legbench::commands {

struct DaemonCheck {
  std::string name;
  double measured = 0.0;  // 0 when not judged (null in the file)
  double limit = 0.0;
  telemetry::CheckState state = telemetry::CheckState::failed;
  // The file says its state ("state"); a daemon before the not-judged state wrote only `passed`, and
  // judged as passed or failed what it had not measured (bench/commands/check_command.cpp allows for it).
  bool stated = false;
};

struct DaemonVerdict {
  bool passed = false;
  std::vector<DaemonCheck> checks;
  std::filesystem::path file;  // where it was read from
};

enum class RecordedRunKind { dds_recording, run_folder };

struct RecordedRun {
  RecordedRunKind kind = RecordedRunKind::dds_recording;
  std::filesystem::path dir;
  std::string run_id;
  std::filesystem::path samples_csv;
  std::filesystem::path events_log;
  std::filesystem::path scenario_yaml;
  DaemonVerdict daemon;
  bool lockstep = false;
  std::uint64_t planned_gait_cycles = 0;
  std::optional<bool> safe_stopped;  // the report says; a recording leaves it to the supervisor's event
  std::uint64_t overruns = 0;
  double wakeup_latency_p999_us = 0.0;
  std::uint64_t telemetry_loss = 0;
  // A DDS writer ran: a recording always (it came over DDS); a run folder unless --no-dds (its
  // telemetry.published, or in a report from before it, whether any topic was written).
  bool telemetry_published = true;
  std::vector<std::string> notes;  // what the reader of the check should know, one sentence each
  // A run folder's word on what its drives could not measure (bench/run/measured_quantities.h): its
  // `features_off` lines and the drive profiles of its `bench_config` (none in a report from before
  // them). A DDS recording has neither; its events.log carries the same lines.
  std::vector<std::string> features_off;
  std::optional<std::array<config::DriveProfileKind, plant::kJointCount>> profiles;
};

// Reads the folder (or the one run folder inside it); config::ConfigError naming the file that is missing
// or unreadable, e.g. "rec/r1/acceptance.json: missing (...)".
RecordedRun load_recorded_run(const std::filesystem::path& dir);

}  // namespace legbench::commands
