#include <legbench/bench/run/supervisor.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include <legbench/bench/config/scenario.h>
#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/drivers/canopen/emcy.h>
#include <legbench/drivers/canopen/nmt.h>
#include <legbench/drivers/cia402/state_machine.h>
#include <legbench/plant/number_text.h>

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
    case StopReason::foreign_master: return "foreign_master";
    case StopReason::duplicate_node: return "duplicate_node";
    case StopReason::unexpected_boot_up: return "unexpected_boot_up";
    case StopReason::unexpected_nmt_state: return "unexpected_nmt_state";
    case StopReason::drive_left_enabled: return "drive_left_enabled";
    case StopReason::tpdo_length: return "tpdo_length";
    case StopReason::host_stall: return "host_stall";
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
  // Someone else on the bus comes before what the drives do: it may be why they do it.
  if (o.foreign_master) {
    int joint = -1;  // the drive it addressed, if it is one of ours
    for (int j = 0; j < kJointCount; ++j) {
      if (o.foreign_master->node != 0 && o.drives[j].node == o.foreign_master->node) joint = j;
    }
    return {StopReason::foreign_master, joint, o.foreign_master->cob_id,
            static_cast<double>(o.foreign_master->nmt_command), 0.0, o.foreign_master->node};
  }
  if (o.duplicate_master_node != 0) return {.reason = StopReason::duplicate_node, .node = o.duplicate_master_node};
  for (int j = 0; j < kJointCount; ++j) {
    const DriveObservation& d = o.drives[j];
    // Two heartbeats close together from a host-late drive: the ones a stall held back, let through in a
    // burst behind its TPDOs (the TPDO1 count, not time, finds a duplicate among those).
    const bool held_back = d.host_late && (d.duplicate_cob_id & ~canopen::kNodeIdMask) == canopen::kCobIdNmtErrorControlBase;
    if (d.duplicate && !held_back) {
      return {.reason = StopReason::duplicate_node, .joint = j, .code = d.duplicate_cob_id, .node = d.node};
    }
  }
  for (int j = 0; j < kJointCount; ++j) {
    // A drive that faults sends its EMCY with the same answer (or earlier): the code is the cause.
    const DriveObservation& d = o.drives[j];
    if (d.fault) return {StopReason::drive_fault, j, d.emcy_code != 0 ? d.emcy_code : d.last_error_code};
  }
  for (int j = 0; j < kJointCount; ++j) {
    if (o.drives[j].emcy_code != 0) return {StopReason::drive_emcy, j, o.drives[j].emcy_code};
  }
  for (int j = 0; j < kJointCount; ++j) {
    const DriveObservation& d = o.drives[j];
    if (d.unexpected_boot_up) return {.reason = StopReason::unexpected_boot_up, .joint = j, .node = d.node};
    if (d.unexpected_nmt_state) {
      return {.reason = StopReason::unexpected_nmt_state, .joint = j, .code = *d.unexpected_nmt_state, .node = d.node};
    }
    if (d.left_enabled_for) {
      return {.reason = StopReason::drive_left_enabled, .joint = j, .code = *d.left_enabled_for, .node = d.node};
    }
    if (d.tpdo_length_pdo != 0) {
      return {StopReason::tpdo_length, j, d.tpdo_length_pdo, static_cast<double>(d.tpdo_length_bytes),
              static_cast<double>(d.tpdo_mapped_bytes), d.node};
    }
  }
  for (int j = 0; j < kJointCount; ++j) {
    // A host-timed drive's heartbeats are as late as its TPDO1s: the host's, bounded by host_stall.
    if (o.drives[j].heartbeat_lost && !o.drives[j].host_late) return {StopReason::heartbeat_lost, j};
  }
  for (int j = 0; j < kJointCount; ++j) {
    const DriveObservation& d = o.drives[j];
    if (!d.host_late && d.cycles_since_tpdo >= limits.missing_tpdo_cycles) {
      return {StopReason::tpdo_missing, j, 0, static_cast<double>(d.cycles_since_tpdo),
              static_cast<double>(limits.missing_tpdo_cycles)};
    }
  }
  for (int j = 0; j < kJointCount; ++j) {
    const DriveObservation& d = o.drives[j];
    if (d.host_late && d.cycles_since_tpdo >= limits.host_stall_cycles) {
      return {StopReason::host_stall, j, 0, static_cast<double>(d.cycles_since_tpdo),
              static_cast<double>(limits.host_stall_cycles)};
    }
  }
  for (int j = 0; j < kJointCount; ++j) {
    const JointRange& hard = limits.hard[j];
    if (o.position_homed[j] && !hard.contains(o.actual_rad[j])) {  // NaN is outside too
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
    // Before homing the target is the hold at the raw count (nothing is commanded yet): no angle.
    if (o.position_homed[j] && !soft.contains(o.target_rad[j])) {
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

// "knee (node 1)", or "node 5" for a node that is no joint's.
std::string node_text(const std::string& joint, std::uint8_t node) {
  const std::string id = "node " + std::to_string(node);
  return joint.empty() ? id : joint + " (" + id + ")";
}

std::string foreign_master_text(const Finding& f, const std::string& joint) {
  const std::string tail = " that this daemon did not send";
  if (f.code == canopen::kCobIdNmt) {
    const auto command = static_cast<canopen::NmtCommand>(static_cast<std::uint8_t>(f.value));
    const std::string name = canopen::is_known(command) ? std::string(canopen::to_string(command))
                                                        : "command " + std::to_string(static_cast<int>(f.value));
    const std::string to = f.node == 0 ? "all nodes" : "node " + std::to_string(f.node);
    return "another master on the bus: an NMT command (" + name + ", " + to + ")" + tail;
  }
  char id[8];
  std::snprintf(id, sizeof id, "%03Xh", static_cast<unsigned>(f.code));
  if (f.code == canopen::kCobIdSync) return "another master on the bus: a SYNC (" + std::string(id) + ")" + tail;
  return "another master on the bus: an RPDO (" + std::string(id) + ") to " + node_text(joint, f.node) + tail;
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
    case StopReason::host_stall:
      return "the host did not run the emulated " + joint + " drive for " + number_text(f.value) + " cycles (limit " +
             number_text(f.limit) + "): this machine's timing, not the drive";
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
    case StopReason::foreign_master: return foreign_master_text(f, joint);
    case StopReason::duplicate_node: {
      const std::string head = "duplicate node id " + std::to_string(f.node) + " on the bus";
      if (joint.empty()) return head + ": a heartbeat with this daemon's own node-id";
      const bool tpdo = (f.code & ~canopen::kNodeIdMask) == canopen::kCobIdTpdo1Base;
      return head + " (" + joint + (tpdo ? "): two TPDO1 after one SYNC" : "): two heartbeats within half its producer time");
    }
    case StopReason::unexpected_boot_up: return "unexpected boot-up of " + node_text(joint, f.node);
    case StopReason::unexpected_nmt_state: {
      const auto state = static_cast<canopen::NmtState>(f.code);
      const std::string name = canopen::is_known(state) ? std::string(canopen::to_string(state)) : "state " + std::to_string(f.code);
      return "unexpected NMT state (" + name + ") from " + node_text(joint, f.node);
    }
    case StopReason::drive_left_enabled: {
      const bool known = f.code < cia402::kAllStates.size();
      const std::string now = known ? std::string(cia402::to_string(static_cast<cia402::State>(f.code))) : "an unknown state";
      return joint + " drive left Operation enabled (now " + now +
             ") without the master asking: another master on the bus?";
    }
    case StopReason::tpdo_length:
      return node_text(joint, f.node) + " sent a TPDO" + std::to_string(f.code) + " of " + number_text(f.value) +
             " bytes, " + number_text(f.limit) + " mapped: not the drive this daemon configured (a duplicate node id?)";
  }
  return "unknown finding";
}

}  // namespace legbench::bench
