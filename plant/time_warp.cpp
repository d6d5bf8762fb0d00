#include <legbench/plant/time_warp.h>

#include <string>

#include <legbench/plant/number_text.h>

namespace legbench::plant {

TimeWarp::TimeWarp(double scenario_duration_s, double lead_s) : duration_s_(scenario_duration_s), lead_s_(lead_s) {
  if (!(lead_s > 0.0) || !(scenario_duration_s >= lead_s)) {
    throw std::invalid_argument("TimeWarp: the lead-in must be > 0 and at most the scenario's duration (lead " +
                                number_text(lead_s) + " s, duration " +
                                number_text(scenario_duration_s) + " s)");
  }
}

WarpSample TimeWarp::at(double t_s) const noexcept {
  const double L = lead_s_;
  const double D = duration_s_;
  if (!(t_s > 0.0)) return {0.0, 0.0, 0.0};  // NaN too
  if (t_s < L) return {t_s * t_s / (2.0 * L), t_s / L, 1.0 / L};
  if (t_s < D) return {t_s - L / 2.0, 1.0, 0.0};
  if (t_s < D + L) {
    const double left = D + L - t_s;
    return {D - left * left / (2.0 * L), left / L, -1.0 / L};
  }
  return {D, 0.0, 0.0};
}

}  // namespace legbench::plant
