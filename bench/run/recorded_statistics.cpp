#include "bench/run/recorded_statistics.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace legbench::bench {

void add_recorded_statistics(RunStatistics& statistics, const SamplesTable& t, const plant::DriveSet& drives,
                             bool ground_contact) {
  const std::size_t n = t.rows();
  if (n == 0) return;
  for (int j = 0; j < plant::kJointCount; ++j) {
    const std::vector<double>& current = t.column(std::string(plant::kJointNames[j]) + "_current_A");
    double sum_squares = 0.0;
    for (double i : current) sum_squares += i * i;
    const double nominal = drives[j].motor.nominal_current_A;
    statistics.motor_duty[j] = nominal > 0.0 ? std::sqrt(sum_squares / static_cast<double>(n)) / nominal : 0.0;
  }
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
