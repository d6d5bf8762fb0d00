#pragma once
// The verdict of a run: each acceptance check (name, measured, limit, unit, state), from statistics
// the loop accumulates every cycle (RunStatistics::add: no allocation) and the limits of the scenario
// (config::AcceptanceLimits). A check is passed, failed, or not judged (bench/telemetry/check_state.h):
// not judged when the run measured nothing to judge it on (its `measured` is then 0 and means nothing;
// the files write null). The run passes when no judged check failed: a not-judged check neither fails
// it nor counts as a pass, and every output names how many were not judged ("PASS (2 checks not
// judged)", verdict_text.h). A run that ended in a safe stop fails the "completed" check whatever else
// it measured.
//
// Checks:
//   completed                     gait cycles run / planned (1 = all)
//   following_error_<joint>       max |target - actual| over the gait phase, deg (limit from the scenario);
//                                 not judged when no gait cycle ran (a safe stop before the gait)
//   current_<joint>               max |motor current|, A (only when the scenario sets current_max_A, and
//                                 not for a drive whose profile measures no current)
//   torque_residual_rms_<joint>   RMS of (reported - model-predicted) drive torque over the gait, N m
//   torque_residual_peak_<joint>  its largest |value|, N m
//   torque_residual_fraction_<joint>  the RMS over the peak reported torque (model_check.h); both
//                                 only when the model check ran (a recording with the gait in it)
//   model_check_coverage          rows the model check compared / rows of the gait, at least the
//                                 scenario's minimum (only when the recording has gait rows, and for a
//                                 scenario with a ground contact forces; not after a safe stop)
//   motor_duty_<joint>            RMS motor torque over the run / max. continuous torque (recorded_statistics.h);
//                                 not judged without a recorded row (or with an unreadable recording)
//   drive_temperature_<joint>     the highest motor (winding) temperature the drive reported over the run
//                                 (3201h:02 by SDO, bench/run/temperature_poll.h), degC; not judged when
//                                 the drive never answered (a run stopped before the first reading: the
//                                 events say which); only when the recording has the temperature columns,
//                                 and not for a drive without 3201h:02 (its profile's probe found so: "not
//                                 measured")
//   stance_force_peak             peak vertical ground force in the gait, N, within [min, max]
//                                 (only when the recording has the contact forces)
//   faults                        EMCY errors and drive faults seen (limit 0)
//   overruns                      loop cycles that overran; not judged in lockstep (virtual time has no
//                                 deadline to overrun: the count is 0 by construction)
//   wakeup_latency_p999           us (real-time runs only)
//   late_tpdos                    rows whose TPDO1 of some drive came after the next SYNC (limit 0; a
//                                 timing check like the two above; real-time runs only: a lockstep exchange
//                                 waits for every answer); only when the recording has measurement_age_cycles
//   telemetry_loss                samples the DDS ring dropped; not judged without a DDS writer (--no-dds)
//   recording_judged              the checks taken from the recording (motor duty, drive temperature, late TPDOs,
//                                 stance force, the model check) could be computed; only when they could
//                                 not (an unreadable samples.csv): FAILED, measured 0 (a fact of the run:
//                                 its recording is unreadable, so the run cannot pass on it), and the motor
//                                 duty checks not judged with it, so that no check the run was owed is
//                                 silently absent
//   recording_complete            rows, lines, frames and files of the run folder that could not be
//                                 recorded (a full disk, a file-size limit, a full ring), limit 0; only
//                                 when something was lost (recording_health.h)

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <legbench/bench/config/scenario.h>
#include <legbench/bench/telemetry/check_state.h>
#include <legbench/plant/leg_parameters.h>

namespace legbench::bench {

struct RunStatistics {
  plant::JointVector max_following_error_rad = plant::JointVector::Zero();
  plant::JointVector max_current_A = plant::JointVector::Zero();
  std::uint64_t gait_cycles = 0;    // loop cycles in the gait phase (counted by the loop)
  std::uint64_t faults = 0;         // EMCY errors + drive faults
  std::uint64_t overruns = 0;
  std::uint64_t telemetry_loss = 0;
  double wakeup_latency_p999_s = 0.0;
  std::optional<std::uint64_t> late_measurement_rows;  // from the recording; none: it has no such column
  // From the recording after the run (recorded_statistics.h).
  plant::JointVector motor_duty = plant::JointVector::Zero();
  bool motor_duty_recorded = false;  // the recording had rows to take it from
  bool drive_temperature_recorded = false;
  // The drive has the object at all (its drive profile, drive_profile.h): a quantity a drive cannot
  // report is "not measured" (no check; the run report says so), not a failed or passed check.
  std::array<bool, plant::kJointCount> temperature_measured{true, true, true};
  std::array<bool, plant::kJointCount> current_measured{true, true, true};
  std::array<std::optional<double>, plant::kJointCount> max_drive_temperature_C{};  // none: never read
  std::optional<double> peak_stance_force_N;
  // The model check (model_check.h), from the recording after the run.
  bool model_checked = false;
  std::optional<double> model_check_coverage;  // rows compared / gait rows; none without gait rows
  plant::JointVector torque_residual_rms_Nm = plant::JointVector::Zero();
  plant::JointVector torque_residual_peak_Nm = plant::JointVector::Zero();
  plant::JointVector torque_residual_fraction = plant::JointVector::Zero();
  // Gait rows the model check left out for timing (model_check.h), and where each stretch starts, s.
  std::size_t model_check_timing_excluded_rows = 0;
  std::vector<double> model_check_timing_excluded_from_s;
  // The recording itself (run_recorder.h, recording_health.h): what it could not take, and whether the
  // checks above that come from it could be computed at all.
  std::uint64_t recording_lost = 0;
  bool recording_write_failed = false;
  bool recording_unjudged = false;

  void add_tracking(const plant::JointVector& target_rad, const plant::JointVector& actual_rad) noexcept;
  void add_currents(const plant::JointVector& current_A) noexcept;
};

using telemetry::CheckState;

struct AcceptanceCheck {
  std::string name;
  double measured = 0.0;  // 0 when not judged
  double limit = 0.0;
  std::string unit;
  CheckState state = CheckState::failed;

  bool passed() const noexcept { return state == CheckState::passed; }
  bool judged() const noexcept { return state != CheckState::not_judged; }
};

struct AcceptanceVerdict {
  bool passed = false;  // no judged check failed
  std::vector<AcceptanceCheck> checks;

  std::size_t not_judged() const noexcept;
};

struct RunFacts {
  std::uint64_t planned_gait_cycles = 0;
  bool safe_stopped = false;
  bool real_time = false;            // lockstep runs have no wake-up latency or overruns to judge
  bool telemetry_published = true;   // a DDS writer ran (not --no-dds): its losses can be judged
};

// The verdict of `checks`: passed when none of the judged ones failed.
bool verdict_passed(const std::vector<AcceptanceCheck>& checks) noexcept;

AcceptanceVerdict evaluate_acceptance(const config::AcceptanceLimits& limits, const RunStatistics& statistics,
                                      const RunFacts& facts);

}  // namespace legbench::bench
