#include <legbench/bench/run/acceptance.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace legbench::bench {

using plant::kJointCount;
using plant::kJointNames;

void RunStatistics::add_tracking(const plant::JointVector& target_rad, const plant::JointVector& actual_rad) noexcept {
  for (int j = 0; j < kJointCount; ++j) {
    const double error = std::abs(target_rad[j] - actual_rad[j]);
    // NaN counts as the worst error there is.
    max_following_error_rad[j] = error == error ? std::max(max_following_error_rad[j], error) : INFINITY;
  }
}

void RunStatistics::add_currents(const plant::JointVector& current_A) noexcept {
  max_current_A = max_current_A.cwiseMax(current_A.cwiseAbs());
}

std::size_t AcceptanceVerdict::not_judged() const noexcept {
  return static_cast<std::size_t>(std::count_if(checks.begin(), checks.end(), [](const AcceptanceCheck& c) { return !c.judged(); }));
}

// A run of which nothing was judged has not shown anything: not a pass (cannot happen today, `completed`
// is always judged; this keeps it so).
bool verdict_passed(const std::vector<AcceptanceCheck>& checks) noexcept {
  const bool failed = std::any_of(checks.begin(), checks.end(), [](const AcceptanceCheck& c) { return c.state == CheckState::failed; });
  const bool judged = std::any_of(checks.begin(), checks.end(), [](const AcceptanceCheck& c) { return c.judged(); });
  return judged && !failed;
}

namespace {

// A check of `measured` against `limit`, or not judged (measured shown as nothing) when nothing was measured.
AcceptanceCheck judged_or_not(std::string name, bool measured_anything, double measured, double limit, std::string unit,
                              bool within) {
  if (!measured_anything) return {std::move(name), 0.0, limit, std::move(unit), CheckState::not_judged};
  return {std::move(name), measured, limit, std::move(unit), telemetry::check_state(within)};
}

}  // namespace

AcceptanceVerdict evaluate_acceptance(const config::AcceptanceLimits& limits, const RunStatistics& s,
                                      const RunFacts& facts) {
  constexpr double kRadToDeg = 180.0 / std::numbers::pi;
  AcceptanceVerdict verdict;
  auto& checks = verdict.checks;
  const double planned = static_cast<double>(facts.planned_gait_cycles);
  const double completed = facts.safe_stopped || planned == 0.0 ? 0.0 : std::min(1.0, static_cast<double>(s.gait_cycles) / planned);
  checks.push_back({"completed", facts.safe_stopped ? 0.0 : completed, 1.0, "fraction",
                    telemetry::check_state(!facts.safe_stopped && completed >= 1.0)});
  // Tracked in the gait phase only: a run stopped before it tracked nothing (its 0 is no measurement).
  for (int j = 0; j < kJointCount; ++j) {
    const double measured = s.max_following_error_rad[j] * kRadToDeg;
    const double limit = limits.following_error_max_rad[j] * kRadToDeg;
    checks.push_back(judged_or_not(std::string("following_error_") + kJointNames[j], s.gait_cycles > 0, measured, limit,
                                   "deg", measured <= limit));
  }
  if (limits.current_max_A) {
    for (int j = 0; j < kJointCount; ++j) {
      if (!s.current_measured[static_cast<std::size_t>(j)]) continue;
      checks.push_back({std::string("current_") + kJointNames[j], s.max_current_A[j], (*limits.current_max_A)[j], "A",
                        telemetry::check_state(s.max_current_A[j] <= (*limits.current_max_A)[j])});
    }
  }
  for (int j = 0; j < kJointCount; ++j) {
    const double limit = limits.motor_duty_max[j];
    checks.push_back(judged_or_not(std::string("motor_duty_") + kJointNames[j],
                                   s.motor_duty_recorded && !s.recording_unjudged, s.motor_duty[j], limit, "fraction",
                                   s.motor_duty[j] <= limit));
  }
  if (s.drive_temperature_recorded) {
    for (int j = 0; j < kJointCount; ++j) {
      if (!s.temperature_measured[static_cast<std::size_t>(j)]) continue;
      const std::optional<double>& peak = s.max_drive_temperature_C[static_cast<std::size_t>(j)];
      const double limit = limits.drive_temperature_max_C[static_cast<std::size_t>(j)];
      // Never read (a drive without 3201h:02, a run stopped before the first answer): not judged; the
      // events name the SDO abort.
      checks.push_back(judged_or_not(std::string("drive_temperature_") + kJointNames[j], peak.has_value(),
                                     peak.value_or(0.0), limit, "degC", peak.has_value() && *peak <= limit));
    }
  }
  if (s.peak_stance_force_N) {
    const double f = *s.peak_stance_force_N;
    // One check for the band: the limit shown is the bound that was crossed (or the upper one).
    const bool low = f < limits.stance_force_min_N;
    checks.push_back({"stance_force_peak", f, low ? limits.stance_force_min_N : limits.stance_force_max_N, "N",
                      telemetry::check_state(!low && f <= limits.stance_force_max_N)});
  }
  // A safe stop cuts the gait short: `completed` says so, and the coverage of a run stopped early would
  // only point away from the cause.
  if (s.model_check_coverage && !facts.safe_stopped) {
    checks.push_back({"model_check_coverage", *s.model_check_coverage, limits.model_check_coverage_min, "fraction",
                      telemetry::check_state(*s.model_check_coverage >= limits.model_check_coverage_min)});
  }
  if (s.model_checked) {
    for (int j = 0; j < kJointCount; ++j) {
      const double limit = limits.torque_residual_rms_max_Nm[j];
      checks.push_back({std::string("torque_residual_rms_") + kJointNames[j], s.torque_residual_rms_Nm[j], limit, "N m",
                        telemetry::check_state(s.torque_residual_rms_Nm[j] <= limit)});
    }
    for (int j = 0; j < kJointCount; ++j) {
      const double limit = limits.torque_residual_peak_max_Nm[j];
      checks.push_back({std::string("torque_residual_peak_") + kJointNames[j], s.torque_residual_peak_Nm[j], limit, "N m",
                        telemetry::check_state(s.torque_residual_peak_Nm[j] <= limit)});
    }
    for (int j = 0; j < kJointCount; ++j) {
      const double limit = limits.torque_residual_fraction_max[j];
      checks.push_back({std::string("torque_residual_fraction_") + kJointNames[j], s.torque_residual_fraction[j], limit,
                        "fraction", telemetry::check_state(s.torque_residual_fraction[j] <= limit)});
    }
  }
  checks.push_back({"faults", static_cast<double>(s.faults), 0.0, "count", telemetry::check_state(s.faults == 0)});
  // Virtual time has no deadline: a lockstep run's 0 overruns is no measurement.
  checks.push_back(judged_or_not("overruns", facts.real_time, static_cast<double>(s.overruns),
                                 static_cast<double>(limits.overruns_max), "count",
                                 s.overruns <= static_cast<std::uint64_t>(limits.overruns_max)));
  if (facts.real_time) {
    checks.push_back({"wakeup_latency_p999", s.wakeup_latency_p999_s * 1e6, limits.wakeup_latency_p999_max_s * 1e6, "us",
                      telemetry::check_state(s.wakeup_latency_p999_s <= limits.wakeup_latency_p999_max_s)});
  }
  // Real time only, like the wake-up latency: a lockstep exchange waits for every answer.
  if (facts.real_time && s.late_measurement_rows) {
    checks.push_back({"late_tpdos", static_cast<double>(*s.late_measurement_rows), 0.0, "count",
                      telemetry::check_state(*s.late_measurement_rows == 0)});
  }
  // Without a DDS writer (--no-dds) nothing was published, so nothing could be lost or counted.
  checks.push_back(judged_or_not("telemetry_loss", facts.telemetry_published, static_cast<double>(s.telemetry_loss),
                                 static_cast<double>(limits.telemetry_loss_max), "count",
                                 s.telemetry_loss <= static_cast<std::uint64_t>(limits.telemetry_loss_max)));
  if (s.recording_unjudged) checks.push_back({"recording_judged", 0.0, 1.0, "fraction", CheckState::failed});
  if (s.recording_write_failed || s.recording_lost > 0) {
    checks.push_back({"recording_complete", static_cast<double>(s.recording_lost), 0.0, "count", CheckState::failed});
  }
  verdict.passed = verdict_passed(checks);
  return verdict;
}

}  // namespace legbench::bench
