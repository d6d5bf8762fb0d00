#pragma once
// events.log, the run's events one per line: "run_time_s severity source: text", e.g.
//   1.234000 fault drive.knee: emcy: 0x8611 following error
// written by the daemon (RunRecorder) and by `legbench record` from the Event topic, read back by
// `legbench check`. And which of those events the daemon's `faults` check counts.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <legbench/bench/telemetry/telemetry_sample.h>

namespace legbench::bench {

struct LoggedEvent {
  double run_time_s = 0.0;
  telemetry::Severity severity = telemetry::Severity::info;
  std::string source;  // "run", "supervisor", "master", "drive.<joint>"
  std::string text;
};

std::string_view severity_name(telemetry::Severity severity);  // "info", "warning", "fault"

// One line of events.log, with its '\n'.
std::string event_log_line(double run_time_s, telemetry::Severity severity, std::string_view source,
                           std::string_view text);

// The whole file; config::ConfigError naming FILE:LINE for a line that is not an event (a last line
// cut off mid-write by an interrupted run is left out, as SamplesTable does).
std::vector<LoggedEvent> read_events_log(const std::filesystem::path& path);

// What the daemon's `faults` check counts (BenchLoop::forward_master_events): an EMCY that reports an
// error (code != 0; the "no error" EMCY of a reset is info) or a drive that went to Fault, from one of
// the three drives. In the log those are the fault lines of source "drive.<joint>" whose text starts
// with the master's event kind "emcy" or "drive-fault"; other faults of a drive (a lost heartbeat, a
// refused configuration) stop or refuse the run but are not counted there, so not here either.
bool counts_as_fault(const LoggedEvent& event);

// When the supervisor stopped the run (its fault event, the first one), if it did.
std::optional<double> safe_stop_time_s(const std::vector<LoggedEvent>& events);

}  // namespace legbench::bench
