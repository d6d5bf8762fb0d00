#pragma once
// The verdict of a run: each acceptance check (name, measured, limit, unit, passed), from statistics
// the loop accumulates every cycle (RunStatistics::add: no allocation) and the limits of the scenario
// (config::AcceptanceLimits). The run passes when every check passes; a run that ended in a safe stop
// fails the "completed" check whatever else it measured.
//
// Checks:
//   completed                     gait cycles run / planned (1 = all)
//   following_error_<joint>       max |target - actual| over the gait phase, deg (limit from the scenario)
//   current_<joint>               max |motor current|, A (only when the scenario sets current_max_A, and
//                                 not for a drive whose profile measures no current)
//   torque_residual_rms_<joint>   RMS of (reported - model-predicted) drive torque over the gait, N m
//   torque_residual_peak_<joint>  its largest |value|, N m
//   torque_residual_fraction_<joint>  the RMS over the peak reported torque (model_check.h); both
//                                 only when the model check ran (a recording with the gait in it)
//   model_check_coverage          rows the model check compared / rows of the gait, at least the
//                                 scenario's minimum (only when the recording has gait rows, and for a
//                                 scenario with a ground contact forces; not after a safe stop)
//   motor_duty_<joint>            RMS motor torque over the run / max. continuous torque (recorded_statistics.h)
//   drive_temperature_<joint>     the highest motor (winding) temperature the drive reported over the run
//                                 (3201h:02 by SDO, bench/run/temperature_poll.h), degC; fails as "not
//                                 read" (measured 0) when the drive never answered; only when the
//                                 recording has the temperature columns, and not for a drive without
//                                 3201h:02 (its profile's probe found so: "not measured")
//   stance_force_peak             peak vertical ground force in the gait, N, within [min, max]
//                                 (only when the recording has the contact forces)
//   faults                        EMCY errors and drive faults seen (limit 0)
//   overruns                      loop cycles that overran (real time; lockstep: always 0)
//   wakeup_latency_p999           us (real-time runs only)
//   telemetry_loss                samples the DDS ring dropped
//   recording_judged              the checks taken from the recording (motor duty, drive temperature,
//                                 stance force, the model check) could be computed; only when they could
//                                 not (an unreadable samples.csv): FAILED, measured 0, and the motor duty
//                                 checks with it, so that no check the run was owed is silently absent
//   recording_complete            rows, lines, frames and files of the run folder that could not be
//                                 recorded (a full disk, a file-size limit, a full ring), limit 0; only
//                                 when something was lost (recording_health.h)

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bench/config/scenario.h"
#include "plant/leg_parameters.h"

namespace legbench::bench {

struct RunStatistics {
  plant::JointVector max_following_error_rad = plant::JointVector::Zero();
  plant::JointVector max_current_A = plant::JointVector::Zero();
  std::uint64_t gait_cycles = 0;    // loop cycles in the gait phase (counted by the loop)
  std::uint64_t faults = 0;         // EMCY errors + drive faults
  std::uint64_t overruns = 0;
  std::uint64_t telemetry_loss = 0;
  double wakeup_latency_p999_s = 0.0;
  // From the recording after the run (recorded_statistics.h).
  plant::JointVector motor_duty = plant::JointVector::Zero();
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
  // The recording itself (run_recorder.h, recording_health.h): what it could not take, and whether the
  // checks above that come from it could be computed at all.
  std::uint64_t recording_lost = 0;
  bool recording_write_failed = false;
  bool recording_unjudged = false;

  void add_tracking(const plant::JointVector& target_rad, const plant::JointVector& actual_rad) noexcept;
  void add_currents(const plant::JointVector& current_A) noexcept;
};

struct AcceptanceCheck {
  std::string name;
  double measured = 0.0;
  double limit = 0.0;
  std::string unit;
  bool passed = false;
};

struct AcceptanceVerdict {
  bool passed = false;
  std::vector<AcceptanceCheck> checks;
};

struct RunFacts {
  std::uint64_t planned_gait_cycles = 0;
  bool safe_stopped = false;
  bool real_time = false;  // lockstep runs have no wake-up latency to judge
};

AcceptanceVerdict evaluate_acceptance(const config::AcceptanceLimits& limits, const RunStatistics& statistics,
                                      const RunFacts& facts);

}  // namespace legbench::bench
