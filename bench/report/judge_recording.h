#pragma once
// Judging a run from its recording (samples.csv as a SamplesTable, events.log), the one code that both
// the daemon (`legbench run`, at the end of a run) and `legbench check` (later, on a run folder or a
// DDS recording) call, so that the two cannot drift apart:
//
//   judge_recording          what the daemon itself takes from the recording after the run: motor duty
//                            and stance force (recorded_statistics.h) and the model check (model_check.h)
//   recount_loop_statistics  what the loop counts cycle by cycle while it runs (following error, current,
//                            gait cycles), counted again from the rows: only `legbench check` needs it
//   count_faults             the daemon's fault count, from the events (events_log.h)
//
// The loop judges cycle k by the phase it was in when the cycle began — the phase row k-1 of the
// recording ended in — and each row holds the phase the cycle ended in; so the loop's gait cycles are
// the rows after a gait row, not the gait rows (the same number, shifted by one).

#include <cstdint>
#include <optional>
#include <vector>

#include <legbench/bench/config/scenario.h>
#include <legbench/bench/run/acceptance.h>
#include <legbench/bench/run/events_log.h>
#include <legbench/bench/report/model_check.h>
#include <legbench/bench/report/samples_table.h>
#include <legbench/plant/drive_parameters.h>

namespace legbench::bench {

// Fills statistics.motor_duty, .peak_stance_force_N and, when the model check compared any rows,
// .model_checked and the torque residuals. Returns the model check (samples == 0: none was made, e.g.
// a recording without the gait). std::out_of_range naming a column the table lacks.
ModelCheckResult judge_recording(RunStatistics& statistics, const SamplesTable& samples, const config::Scenario& scenario,
                                 const plant::DriveSet& drives);

// Sets statistics.max_following_error_rad, .max_current_A and .gait_cycles as the loop counts them:
// the current over every row; the following error and the gait cycles over the rows after a gait row.
// After a safe stop at safe_stop_s (the supervisor's event) the loop counts no more gait cycles from
// that cycle on, and the following error for one cycle more (the references in flight).
void recount_loop_statistics(RunStatistics& statistics, const SamplesTable& samples, std::optional<double> safe_stop_s);

std::uint64_t count_faults(const std::vector<LoggedEvent>& events);

}  // namespace legbench::bench
