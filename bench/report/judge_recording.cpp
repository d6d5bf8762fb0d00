#include <legbench/bench/report/judge_recording.h>

#include <algorithm>
#include <array>
#include <string>

#include <legbench/bench/report/recorded_statistics.h>

namespace legbench::bench {

namespace {

// run_time_s is written with 6 decimals, the events' times too: equal times differ by less than this.
constexpr double kTimeTolerance_s = 5e-7;

}  // namespace

ModelCheckResult judge_recording(RunStatistics& statistics, const SamplesTable& samples, const config::Scenario& scenario,
                                 const plant::DriveSet& drives) {
  const bool ground_contact = scenario.contact.has_value();
  add_recorded_statistics(statistics, samples, drives, ground_contact);
  ModelCheckResult check = check_model(samples, scenario.parameters, drives, scenario.hip_motion(), ground_contact);
  const auto gait_rows = static_cast<std::size_t>(std::count(samples.phases().begin(), samples.phases().end(), "gait"));
  // A scenario with a ground compares only rows whose contact forces are known: a bench without a force
  // plate records none (contact_known 0 everywhere), and its model check is not made, not failed.
  const std::vector<double>& known = samples.column("contact_known");
  const bool comparable = !ground_contact || std::any_of(known.begin(), known.end(), [](double k) { return k != 0.0; });
  // Rows the host's timing kept from being compared are not the leg's: not in the coverage's rows.
  const std::size_t judged_rows = gait_rows - std::min(gait_rows, check.timing_excluded_rows);
  if (judged_rows > 0 && comparable) {
    statistics.model_check_coverage = static_cast<double>(check.samples) / static_cast<double>(judged_rows);
  }
  statistics.model_check_timing_excluded_rows = check.timing_excluded_rows;
  statistics.model_check_timing_excluded_from_s = check.timing_excluded_from_s;
  if (check.samples == 0) return check;
  statistics.model_checked = true;
  statistics.torque_residual_rms_Nm = check.rms_residual_Nm;
  statistics.torque_residual_peak_Nm = check.peak_residual_Nm;
  statistics.torque_residual_fraction = check.rms_fraction();
  return check;
}

void recount_loop_statistics(RunStatistics& statistics, const SamplesTable& t, std::optional<double> safe_stop_s) {
  const std::size_t n = t.rows();
  const std::vector<std::string>& phase = t.phases();
  const std::vector<double>& time = t.column("run_time_s");
  std::array<const std::vector<double>*, plant::kJointCount> target{};
  std::array<const std::vector<double>*, plant::kJointCount> actual{};
  std::array<const std::vector<double>*, plant::kJointCount> current{};
  for (int j = 0; j < plant::kJointCount; ++j) {
    const std::string joint = plant::kJointNames[j];
    target[j] = &t.column(joint + "_target_rad");
    actual[j] = &t.column(joint + "_actual_rad");
    current[j] = &t.column(joint + "_current_A");
  }
  statistics.max_following_error_rad.setZero();
  statistics.max_current_A.setZero();
  statistics.gait_cycles = 0;
  for (std::size_t k = 0; k < n; ++k) {
    plant::JointVector currents;
    for (int j = 0; j < plant::kJointCount; ++j) currents[j] = (*current[j])[k];
    statistics.add_currents(currents);
    if (k == 0 || phase[k - 1] != "gait") continue;
    const double period_s = time[k] - time[k - 1];
    const bool before_stop = !safe_stop_s || time[k] < *safe_stop_s - kTimeTolerance_s;
    const bool tracked = !safe_stop_s || time[k] <= *safe_stop_s + period_s + kTimeTolerance_s;
    if (before_stop) ++statistics.gait_cycles;
    if (tracked) {
      plant::JointVector target_rad;
      plant::JointVector actual_rad;
      for (int j = 0; j < plant::kJointCount; ++j) {
        target_rad[j] = (*target[j])[k];
        actual_rad[j] = (*actual[j])[k];
      }
      statistics.add_tracking(target_rad, actual_rad);
    }
  }
}

std::uint64_t count_faults(const std::vector<LoggedEvent>& events) {
  return static_cast<std::uint64_t>(std::count_if(events.begin(), events.end(), counts_as_fault));
}

}  // namespace legbench::bench
