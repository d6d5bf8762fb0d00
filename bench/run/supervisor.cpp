#include "bench/run/supervisor.h"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "bench/config/scenario.h"
#include "drivers/canopen/emcy.h"
#include "plant/number_text.h"

namespace legbench::bench {

using plant::kJointCount;
using plant::kJointNames;

std::string_view to_string(StopReason reason) {
  switch (reason) {
    case StopReason::none: return "none";
    case StopReason::operator_stop: return "operator_stop";
    case StopReason::bus_off: return "bus_off";
    case StopReason::drive_fault: return "drive_fault";
    case StopReason::drive_emcy: return "drive_emcy";
    case StopReason::heartbeat_lost: return "heartbeat_lost";
    case StopReason::tpdo_missing: return "tpdo_missing";
    case StopReason::hard_limit: return "hard_limit";
    case StopReason::following_error: return "following_error";
    case StopReason::soft_limit: return "soft_limit";
    case StopReason::recording_failed: return "recording_failed";
    case StopReason::bus_error_passive: return "bus_error_passive";
    case StopReason::loop_overruns: return "loop_overruns";
  }
  return "unknown";
}

SupervisorLimits default_supervisor_limits(double hard_margin_rad) {
  constexpr double kDegToRad = std::numbers::pi / 180.0;
  SupervisorLimits limits;
  for (int j = 0; j < kJointCount; ++j) {
    const config::JointRangeDeg& range = config::kJointRangesDeg[j];
    limits.soft[j] = {range.min_deg * kDegToRad, range.max_deg * kDegToRad};
    limits.hard[j] = {limits.soft[j].min_rad - hard_margin_rad, limits.soft[j].max_rad + hard_margin_rad};
  }
  return limits;
}

Finding supervise(const SupervisorLimits& limits, const CycleObservation& o) noexcept {
  if (o.stop_requested) return {StopReason::operator_stop};
  if (o.bus == BusCondition::bus_off) return {StopReason::bus_off};
  for (int j = 0; j < kJointCount; ++j) {
    // A drive that faults sends its EMCY with the same answer (or earlier): the code is the cause.
    const DriveObservation& d = o.drives[j];
    if (d.fault) return {StopReason::drive_fault, j, d.emcy_code != 0 ? d.emcy_code : d.last_error_code};
  }
  for (int j = 0; j < kJointCount; ++j) {
    if (o.drives[j].emcy_code != 0) return {StopReason::drive_emcy, j, o.drives[j].emcy_code};
  }
  for (int j = 0; j < kJointCount; ++j) {
    if (o.drives[j].heartbeat_lost) return {StopReason::heartbeat_lost, j};
  }
  for (int j = 0; j < kJointCount; ++j) {
    if (o.drives[j].cycles_since_tpdo >= limits.missing_tpdo_cycles) {
      return {StopReason::tpdo_missing, j, 0, static_cast<double>(o.drives[j].cycles_since_tpdo),
              static_cast<double>(limits.missing_tpdo_cycles)};
    }
  }
  for (int j = 0; j < kJointCount; ++j) {
    const JointRange& hard = limits.hard[j];
    if (!hard.contains(o.actual_rad[j])) {  // NaN is outside too
      return {StopReason::hard_limit, j, 0, o.actual_rad[j], o.actual_rad[j] < hard.min_rad ? hard.min_rad : hard.max_rad};
    }
  }
  if (o.tracking) {
    for (int j = 0; j < kJointCount; ++j) {
      const double error = std::abs(o.target_rad[j] - o.actual_rad[j]);
      if (!(error <= limits.following_error_stop_rad[j])) {
        return {StopReason::following_error, j, 0, error, limits.following_error_stop_rad[j]};
      }
    }
  }
  for (int j = 0; j < kJointCount; ++j) {
    const JointRange& soft = limits.soft[j];
    if (!soft.contains(o.target_rad[j])) {
      return {StopReason::soft_limit, j, 0, o.target_rad[j], o.target_rad[j] < soft.min_rad ? soft.min_rad : soft.max_rad};
    }
  }
  if (o.recording_failed) return {StopReason::recording_failed};
  if (o.bus == BusCondition::error_passive) return {StopReason::bus_error_passive};
  if (o.overruns_in_a_row >= limits.overruns_in_a_row) {
    return {StopReason::loop_overruns, -1, 0, static_cast<double>(o.overruns_in_a_row),
            static_cast<double>(limits.overruns_in_a_row)};
  }
  return {};
}

namespace {
// "8611h following error"
std::string emcy_text(std::uint16_t code) {
  char hex[8];
  std::snprintf(hex, sizeof hex, "%04Xh", code);
  return std::string(hex) + " " + std::string(canopen::emcy_code_name(code));
}
}  // namespace

std::string describe(const Finding& f) {
  using plant::number_text;
  const std::string joint = f.joint >= 0 && f.joint < kJointCount ? std::string(kJointNames[f.joint]) : "";
  switch (f.reason) {
    case StopReason::none: return "no finding";
    case StopReason::operator_stop: return "stop requested by the operator (SIGINT/SIGTERM)";
    case StopReason::bus_off: return "the CAN controller is bus-off";
    case StopReason::drive_fault:
      return joint + " drive is in CiA 402 Fault" + (f.code != 0 ? ": EMCY " + emcy_text(f.code) : std::string());
    case StopReason::drive_emcy: return joint + " drive sent EMCY " + emcy_text(f.code);
    case StopReason::heartbeat_lost: return joint + " drive heartbeat lost";
    case StopReason::tpdo_missing:
      return joint + " drive sent no TPDO1 for " + number_text(f.value) + " cycles (limit " + number_text(f.limit) + ")";
    case StopReason::hard_limit:
      return joint + " at " + number_text(f.value) + " rad is beyond its hard limit " + number_text(f.limit) + " rad";
    case StopReason::following_error:
      return joint + " following error " + number_text(f.value) + " rad exceeds " + number_text(f.limit) + " rad";
    case StopReason::soft_limit:
      return joint + " target " + number_text(f.value) + " rad is beyond its soft limit " + number_text(f.limit) + " rad";
    case StopReason::recording_failed: return "a file of the run's recording could not be written";
    case StopReason::bus_error_passive: return "the CAN controller is error-passive";
    case StopReason::loop_overruns:
      return number_text(f.value) + " loop overruns in a row (limit " + number_text(f.limit) + ")";
  }
  return "unknown finding";
}

}  // namespace legbench::bench
