#include <legbench/bench/report/recorded_statistics.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

namespace legbench::bench {

void add_drive_temperatures(RunStatistics& statistics, const SamplesTable& t) {
  for (const char* joint : plant::kJointNames) {
    if (!t.has(std::string(joint) + "_temperature_C")) return;  // a recording from before the column
  }
  statistics.drive_temperature_recorded = true;
  for (int j = 0; j < plant::kJointCount; ++j) {
    std::optional<double> peak;
    for (double celsius : t.column(std::string(plant::kJointNames[j]) + "_temperature_C")) {
      if (std::isnan(celsius)) continue;  // no reading yet
      peak = peak ? std::max(*peak, celsius) : celsius;
    }
    statistics.max_drive_temperature_C[static_cast<std::size_t>(j)] = peak;
  }
}

void add_late_measurements(RunStatistics& statistics, const SamplesTable& t) {
  if (!t.has("measurement_age_cycles")) return;
  const std::vector<double>& age = t.column("measurement_age_cycles");
  statistics.late_measurement_rows = static_cast<std::uint64_t>(std::count_if(age.begin(), age.end(), [](double a) { return a != 0.0; }));
}

void add_recorded_statistics(RunStatistics& statistics, const SamplesTable& t, const plant::DriveSet& drives,
                             bool ground_contact) {
  const std::size_t n = t.rows();
  if (n == 0) return;
  statistics.motor_duty_recorded = true;
  // From the torque the drive reports (6077h, a mean over each period, every SYNC), not from its current
  // (30D1h:02, one instant every 5th SYNC: it samples the current loop's ripple at a fixed point of the
  // control cycle, which biases its RMS either way by several amperes at a natural cadence).
  for (int j = 0; j < plant::kJointCount; ++j) {
    const std::vector<double>& drive_torque = t.column(std::string(plant::kJointNames[j]) + "_torque_Nm");
    const double ratio = plant::total_ratio(drives[j]);
    double sum_squares = 0.0;
    for (double tau : drive_torque) sum_squares += (tau / ratio) * (tau / ratio);
    const double nominal = drives[j].motor.nominal_torque_Nm;
    statistics.motor_duty[j] = nominal > 0.0 ? std::sqrt(sum_squares / static_cast<double>(n)) / nominal : 0.0;
  }
  add_drive_temperatures(statistics, t);
  add_late_measurements(statistics, t);
  if (!ground_contact) return;
  const std::vector<double>& known = t.column("contact_known");
  const std::vector<double>& heel = t.column("heel_force_y_N");
  const std::vector<double>& toe = t.column("toe_force_y_N");
  const std::vector<std::string>& phase = t.phases();
  double peak = 0.0;
  bool any = false;
  for (std::size_t k = 0; k < n; ++k) {
    if (known[k] == 0.0 || phase[k] != "gait") continue;
    any = true;
    peak = std::max(peak, heel[k] + toe[k]);
  }
  if (any) statistics.peak_stance_force_N = peak;
}

}  // namespace legbench::bench
