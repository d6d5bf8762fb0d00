#include <legbench/bench/run/bench_loop.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <stdexcept>
#include <string>
#include <string_view>

#include <poll.h>

#include <legbench/bench/run/measured_quantities.h>
#include <legbench/drivers/cia402/objects.h>
#include <legbench/drivers/hip/hip_bring_up_pdo.h>
#include <legbench/drivers/hip/hip_time_pdo.h>
#include <legbench/plant/hip_offset.h>
#include <legbench/plant/warped_motion.h>

namespace legbench::bench {

namespace {

using plant::kJointCount;
using plant::kJointNames;

// The drive reaches a target two periods after the loop computed it (see the header), and the torque
// offset acts over the period after the SYNC that latches it, centred 1.5 periods ahead.
constexpr double kTargetLeadPeriods = 2.0;
constexpr double kFeedforwardLeadPeriods = 1.5;
constexpr double kScenarioClockLeadPeriods = 1.0;
constexpr double kMinRampDuration_s = 0.2;
// After a safe stop or at the end: how long the loop keeps exchanging while the drives disable.
constexpr double kShutdownTimeout_s = 0.2;
// Progress: the share of the bar before and after the gait phase.
constexpr double kProgressBeforeGait = 0.05;
constexpr double kProgressAfterGait = 0.95;

std::int64_t wall_clock_ns() {
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
}

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

BusCondition bus_condition(can::ErrorState state) {
  switch (state) {
    case can::ErrorState::error_active: return BusCondition::error_active;
    case can::ErrorState::error_warning: return BusCondition::error_warning;
    case can::ErrorState::error_passive: return BusCondition::error_passive;
    case can::ErrorState::bus_off: return BusCondition::bus_off;
  }
  return BusCondition::error_active;
}

telemetry::Severity severity_of(master::EventKind kind, std::uint32_t code) {
  using master::EventKind;
  switch (kind) {
    case EventKind::emcy: return code == 0 ? telemetry::Severity::info : telemetry::Severity::fault;
    case EventKind::drive_fault:
    case EventKind::heartbeat_lost:
    case EventKind::configuration_failed:
    case EventKind::identity_mismatch:
    case EventKind::bus_load:
    case EventKind::homing_failed:
    case EventKind::foreign_master:
    case EventKind::duplicate_node:
    case EventKind::unexpected_boot_up:
    case EventKind::unexpected_nmt_state:
    case EventKind::drive_left_enabled:
    case EventKind::tpdo_length:
      return telemetry::Severity::fault;
    case EventKind::foreign_sdo_request:
    case EventKind::unexpected_sdo_response:
    case EventKind::unknown_node_emcy:
    case EventKind::missing_tpdo:
    case EventKind::sdo_abort:
    case EventKind::mode_mismatch:
    case EventKind::pdo_error:
    case EventKind::malformed_frame:
    case EventKind::bus_error_state:
    case EventKind::send_failed:
      return telemetry::Severity::warning;
    default:
      return telemetry::Severity::info;
  }
}

const config::Scenario& required(const config::Scenario* scenario) {
  if (scenario == nullptr) throw std::invalid_argument("BenchLoop: no scenario");
  return *scenario;
}
const config::BenchConfig& required(const config::BenchConfig* bench) {
  if (bench == nullptr) throw std::invalid_argument("BenchLoop: no bench configuration");
  return *bench;
}

std::array<canopen::NodeId, kJointCount> drive_nodes(const LoopParts& parts) {
  const auto node = [&parts](int j) {
    if (parts.drives[j] == nullptr) throw std::invalid_argument("BenchLoop: a drive is missing");
    return parts.drives[j]->node();
  };
  static_assert(kJointCount == 3);
  return {node(0), node(1), node(2)};
}

// Every RunPhase but report (which the caller writes) is entered at most once.
constexpr std::size_t kRunPhases = static_cast<std::size_t>(RunPhase::report);

// The drives' max torques (6072h), checked for presence first: the constructor's initialisers need them.
plant::JointVector max_torques(const LoopParts& parts) {
  plant::JointVector out;
  for (int j = 0; j < kJointCount; ++j) {
    if (parts.drives[j] == nullptr) throw std::invalid_argument("BenchLoop: a drive is missing");
    out[j] = parts.drives[j]->config().max_torque_Nm;
  }
  return out;
}

double gait_duration_s(const LoopSettings& settings) {
  const config::Scenario& scenario = required(settings.scenario);
  return scenario.cycle_s * static_cast<double>(settings.gait_cycles.value_or(scenario.cycles));
}

}  // namespace

BenchLoop::BenchLoop(const LoopParts& parts, const LoopSettings& settings)
    : parts_(parts),
      settings_(settings),
      scenario_(required(settings.scenario)),
      bench_(required(settings.bench)),
      period_s_(static_cast<double>(required(settings.bench).sync_period_ms) * 1e-3),
      feedforward_(scenario_.parameters, bench_.drives),
      control_(scenario_.control, bench_.drives, max_torques(parts), period_s_),
      hip_(scenario_.hip_motion()),
      warp_(gait_duration_s(settings), std::min(bench_.lead_in_s, gait_duration_s(settings))),
      bring_up_(plan_bring_up(scenario_, bench_, settings.home_angles_rad)),
      limits_(default_supervisor_limits(bench_.limits.hard_margin_rad)),
      temperature_poll_(parts.master, drive_nodes(parts), settings.temperature_read_period_s, period_s_) {
  for (int j = 0; j < kJointCount; ++j) {
    const cia402::Mode wanted = cia402_mode(scenario_.control.modes[j]);
    if (parts_.drives[j]->config().mode != wanted) {
      throw std::invalid_argument(std::string("BenchLoop: the ") + kJointNames[j] + " drive is configured for " +
                                  std::string(cia402::to_string(parts_.drives[j]->config().mode)) +
                                  ", the scenario's control block asks for " + std::string(cia402::to_string(wanted)));
    }
  }
  // Room for every phase of a run, so that entering one never allocates: the change into rest is made
  // inside the gait's last cycle (and the allocation test's window). Without it the vector's growth
  // policy decides (libstdc++'s capacity of 8 after the fifth append happens to hold rest and disable).
  outcome_.phases.reserve(kRunPhases);
  // Eigen's vectors are not zeroed by {}: the histories start at 0 (inside every joint's range).
  target_history_.fill(plant::JointVector::Zero());
  reference_for_now_history_.fill(plant::JointVector::Zero());
  limits_.following_error_stop_rad = plant::JointVector::Constant(bench_.limits.following_error_stop_rad);
  limits_.missing_tpdo_cycles = bench_.limits.missing_tpdo_cycles;
  limits_.host_stall_cycles = std::max(limits_.missing_tpdo_cycles, static_cast<int>(std::ceil(kHostStallLimit_s / period_s_)));
  host_late_grace_cycles_ = static_cast<std::uint64_t>(limits_.host_stall_cycles);
  limits_.overruns_in_a_row = bench_.limits.overruns_in_a_row;
  for (int j = 0; j < kJointCount; ++j) {
    // A generic CiA 402 drive has no standard object legbench relies on for the current or the winding
    // temperature (drive_profile.h): neither is measured, and the report says so.
    const config::DriveProfileKind profile = bench_.node_settings[j].profile;
    outcome_.statistics.current_measured[j] = measures_current(profile);
    if (!outcome_.statistics.current_measured[j]) {
      outcome_.features_off.push_back(current_not_measured_line(j, bench_.nodes[j], profile));
      outcome_.features_off.push_back(temperature_not_read_line(j, bench_.nodes[j], profile));
      outcome_.statistics.temperature_measured[j] = false;
      temperature_poll_.set_unavailable(j);
    }
  }
  // The gait phase ends when the target two periods ahead reaches the end of the warped run.
  outcome_.planned_gait_cycles = cycles_for(warp_.run_duration_s() - kTargetLeadPeriods * period_s_);
  planned_cycles_.store(outcome_.planned_gait_cycles, std::memory_order_relaxed);
}

std::uint64_t BenchLoop::cycles_for(double seconds) const {
  return static_cast<std::uint64_t>(std::ceil(seconds / period_s_ - 1e-9));
}

plant::JointVector BenchLoop::measured() const {
  plant::JointVector q;
  for (int j = 0; j < kJointCount; ++j) q[j] = parts_.drives[j]->position_rad();
  return q;
}

bool BenchLoop::all_drives(bool (master::Cia402Drive::*predicate)() const) const {
  return std::all_of(parts_.drives.begin(), parts_.drives.end(),
                     [predicate](const master::Cia402Drive* drive) { return (drive->*predicate)(); });
}

void BenchLoop::enter(RunPhase phase) {
  if (!outcome_.phases.empty()) outcome_.phases.back().last_cycle = cycle_index_ == 0 ? 0 : cycle_index_ - 1;
  outcome_.phases.push_back({phase, cycle_index_, cycle_index_});  // within the capacity reserved
  current_ = phase;
  phase_start_ = cycle_index_;
  phase_started_ = false;
  phase_.store(phase, std::memory_order_relaxed);
  char text[64];
  const std::string_view name = to_string(phase);
  std::snprintf(text, sizeof text, "phase %.*s", static_cast<int>(name.size()), name.data());
  post_event(telemetry::Severity::info, "run", static_cast<std::uint32_t>(phase), text);
  if (parts_.phase_observer != nullptr) parts_.phase_observer->entered(phase, cycle_index_);
}

void BenchLoop::post_event(telemetry::Severity severity, const char* source, std::uint32_t code,
                           std::string_view text) noexcept {
  telemetry::EventSample event;
  event.run_time_ns = static_cast<std::int64_t>(std::llround(static_cast<double>(cycle_index_) * period_s_ * 1e9));
  event.severity = severity;
  event.source = source;
  event.code = code;
  event.text.assign(text);
  parts_.recorder.record_event(event);
  if (parts_.telemetry != nullptr) parts_.telemetry->try_push(event);
}

void BenchLoop::forward_master_events(CycleObservation& observation) {
  master::MasterEvent event;
  while (parts_.master.events().pop(event)) {
    int joint = -1;
    for (int j = 0; j < kJointCount; ++j) {
      if (bench_.nodes[j] == static_cast<int>(event.node)) joint = j;
    }
    if (joint >= 0) {
      if (event.kind == master::EventKind::emcy && event.code != 0) {
        emcy_this_cycle_[joint] = static_cast<std::uint16_t>(event.code);
        ++outcome_.statistics.faults;
      }
      if (event.kind == master::EventKind::boot_up && current_ == RunPhase::connect) booted_[joint] = true;
      if (event.kind == master::EventKind::drive_fault) {
        drive_fault_event_[joint] = true;
        ++outcome_.statistics.faults;
      }
    }
    note_foreign_traffic(event, joint, observation);
    char source[32];
    std::snprintf(source, sizeof source, "%s%s", joint >= 0 ? "drive." : "master", joint >= 0 ? kJointNames[joint] : "");
    char text[160];  // EventSample's text holds 159
    const std::string_view kind = master::to_string(event.kind);  // no std::string: names beyond SSO allocate
    std::snprintf(text, sizeof text, "%.*s: %.*s", static_cast<int>(kind.size()), kind.data(),
                  static_cast<int>(event.text().size()), event.text().data());
    post_event(severity_of(event.kind, event.code), source, event.code, text);
  }
  for (int j = 0; j < kJointCount; ++j) {
    observation.drives[j].emcy_code = emcy_this_cycle_[j];
    observation.drives[j].fault = observation.drives[j].fault || drive_fault_event_[j];
  }
}

// What the master found of other nodes' and other masters' traffic, for this cycle's supervision
// (canopen_master.h, "Foreign traffic").
void BenchLoop::note_foreign_traffic(const master::MasterEvent& event, int joint, CycleObservation& o) const {
  using master::EventKind;
  if (event.kind == EventKind::foreign_master && !o.foreign_master) {
    o.foreign_master = ForeignMasterFrame{static_cast<std::uint16_t>(event.code & 0x7FF),
                                          static_cast<std::uint8_t>(event.code >> 16), event.node};
  }
  if (event.kind == EventKind::duplicate_node && event.node == parts_.master.config().master_node.value()) {
    o.duplicate_master_node = event.node;
  }
  if (joint < 0) return;
  DriveObservation& d = o.drives[joint];
  switch (event.kind) {
    case EventKind::duplicate_node:
      d.duplicate = true;
      d.duplicate_cob_id = static_cast<std::uint16_t>(event.code);
      break;
    case EventKind::unexpected_boot_up: d.unexpected_boot_up = true; break;
    case EventKind::unexpected_nmt_state: d.unexpected_nmt_state = static_cast<std::uint8_t>(event.code); break;
    case EventKind::drive_left_enabled: d.left_enabled_for = static_cast<std::uint8_t>(event.code); break;
    case EventKind::tpdo_length:
      d.tpdo_length_pdo = static_cast<std::uint8_t>(event.code);
      d.tpdo_length_bytes = static_cast<std::uint8_t>(event.code >> 8);
      d.tpdo_mapped_bytes = static_cast<std::uint8_t>(event.code >> 16);
      break;
    default: break;
  }
}

void BenchLoop::observe(CycleObservation& o) {
  // The reference for now was computed two cycles ago.
  target_history_[0] = target_history_[1];
  target_history_[1] = target_history_[2];
  tracking_history_[0] = tracking_history_[1];
  tracking_history_[1] = tracking_history_[2];
  tracking_history_[2] = false;
  std::copy_backward(reference_for_now_history_.begin(), reference_for_now_history_.end() - 1,
                     reference_for_now_history_.end());
  std::copy_backward(tracking_for_now_history_.begin(), tracking_for_now_history_.end() - 1,
                     tracking_for_now_history_.end());
  reference_for_now_history_[0] = target_history_[0];
  tracking_for_now_history_[0] = tracking_history_[0];
  o.cycle = cycle_index_;
  o.actual_rad = measured();
  for (int j = 0; j < kJointCount; ++j) {
    o.position_homed[j] = parts_.drives[j]->position_homed();
    // The held references of the cycles before were made of a raw count (or of no TPDO1 at all): from
    // the cycle the position became an angle on, every reference is one, so that the targets the
    // supervisor judges (a late TPDO's matched one too) are never a count taken for an angle.
    if (o.position_homed[j] && !position_was_homed_[j]) {
      for (plant::JointVector& q : target_history_) q[j] = o.actual_rad[j];
      for (plant::JointVector& q : reference_for_now_history_) q[j] = o.actual_rad[j];
    }
    position_was_homed_[j] = o.position_homed[j];
  }
  o.tracking = tracking_history_[0];
  const std::uint64_t syncs = parts_.master.syncs_sent();
  for (int j = 0; j < kJointCount; ++j) {
    const master::Cia402Drive& drive = *parts_.drives[j];
    const master::NodeStatus& status = parts_.master.status(drive.node());
    DriveObservation& d = o.drives[j];
    d.node = drive.node().value();
    d.fault = drive.in_fault();
    d.heartbeat_lost = status.heartbeat_lost;
    d.last_error_code = status.last_emcy ? status.last_emcy->error_code : 0;
    d.cycles_since_tpdo = nodes_started_ && status.tpdo1_received > 0
                              ? static_cast<int>(std::min<std::uint64_t>(syncs - status.sync_of_last_tpdo1, 1'000'000))
                              : 0;
    // Host-timed drives (host_timed_drives.h): late while their TPDO1 is, and for the stall limit after,
    // so that the heartbeats the stall held back may come in after the TPDO1s it did.
    const bool answering = parts_.host_timed != nullptr && parts_.host_timed->answers_syncs(j);
    if (answering && d.cycles_since_tpdo > 0) host_late_until_[j] = cycle_index_ + host_late_grace_cycles_;
    d.host_late = answering && (d.cycles_since_tpdo > 0 || cycle_index_ < host_late_until_[j]);
    const auto age = static_cast<std::size_t>(d.cycles_since_tpdo);
    if (age < kMeasurementAgeLimit) {
      matched_target_[j] = reference_for_now_history_[age][j];
      o.tracking = o.tracking && tracking_for_now_history_[age];
    } else {
      matched_target_[j] = target_history_[0][j];
      o.tracking = false;  // no reference that old: the supervisor stops the run for the missing TPDOs
    }
  }
  o.target_rad = matched_target_;
  // The position loops the loop closes itself (csv, cst) see the same error as the supervisor, each
  // joint's with the SYNC its measurement is of.
  std::array<std::uint64_t, kJointCount> measured_sync{};
  for (int j = 0; j < kJointCount; ++j) {
    measured_sync[j] = syncs - static_cast<std::uint64_t>(o.drives[j].cycles_since_tpdo);
  }
  control_.measure(matched_target_ - o.actual_rad, measured_sync);
  measurement_age_ = 0;
  for (const DriveObservation& d : o.drives) measurement_age_ = std::max(measurement_age_, d.cycles_since_tpdo);
  emcy_this_cycle_ = {};
  drive_fault_event_ = {};
  forward_master_events(o);
  o.bus = bus_condition(parts_.master.bus_error_state());
  o.overruns_in_a_row = static_cast<int>(std::min<std::uint64_t>(cycle_stats_.overruns_in_a_row(), 1'000'000));
  o.stop_requested = stop_requested_.load(std::memory_order_relaxed);
  o.recording_failed = parts_.recorder.recording_failed();
  if (o.tracking && current_ == RunPhase::gait) outcome_.statistics.add_tracking(o.target_rad, o.actual_rad);
  plant::JointVector currents;
  for (int j = 0; j < kJointCount; ++j) currents[j] = parts_.drives[j]->current_A();
  outcome_.statistics.add_currents(currents);
}

// A drive that is not operational takes no RPDO, so the safe stop's Disable voltage would not reach it
// (another master put it in pre-operational, say, and its heartbeat saying so may be 100 ms away): the
// same controlword goes by SDO too, which a node in pre-operational takes. To every drive, once, with the
// safe stop's second step (a missing one, whose PDOs stopped, most of all); the lockstep exchange does
// not wait for a node that stopped answering, and the SDO client times the transfer out.
void BenchLoop::disable_by_sdo_too() {
  for (const master::Cia402Drive* drive : parts_.drives) {
    (void)parts_.master.sdo_write_value(drive->node(), cia402::object::kControlword.address,
                                        cia402::controlword::kDisableVoltage);
  }
}

void BenchLoop::write_set_points(const plant::JointTrajectorySample& target, const plant::JointTrajectorySample& torque_at,
                                 const plant::HipState& hip, bool feedforward) {
  feedforward_now_ = feedforward ? feedforward_.compute(torque_at, hip) : Feedforward{};
  for (int j = 0; j < kJointCount; ++j) {
    master::Cia402Drive& drive = *parts_.drives[j];
    const JointSetPoint set_point = control_.set_point(j, target.q[j], torque_at, feedforward_now_);
    switch (control_.mode(j)) {
      case config::ControlMode::csp: drive.set_position(set_point.position_rad, set_point.torque_Nm); break;
      case config::ControlMode::csv: drive.set_velocity(set_point.velocity_radps, set_point.torque_Nm); break;
      case config::ControlMode::cst: drive.set_torque(set_point.torque_Nm); break;
    }
  }
  target_history_[2] = target.q;
  tracking_history_[2] = true;
}

void BenchLoop::hold_measured() {
  // Not enabled: the drive control holds the set-point at the actual position itself; the history
  // follows the measurement so that the following error is 0 until tracking starts.
  target_history_[2] = measured();
  tracking_history_[2] = false;
  feedforward_now_ = Feedforward{};
  // An enabled drive in csv stands still; in cst it gets no torque (the hold lasts the cycles of the
  // enabling and disabling walks, and a safe stop's quick stop is the drive's own).
  for (int j = 0; j < kJointCount; ++j) {
    master::Cia402Drive& drive = *parts_.drives[j];
    switch (control_.mode(j)) {
      case config::ControlMode::csp: drive.set_position(target_history_[2][j], 0.0); break;
      case config::ControlMode::csv: drive.set_velocity(0.0, 0.0); break;
      case config::ControlMode::cst: drive.set_torque(0.0); break;
    }
  }
}

void BenchLoop::send_bring_up(const hip::BringUpSetPoint& set_point) {
  // Every cycle of every phase, one period ahead like the clock: the robot is told it is to stay lifted
  // from the first cycle on, not only once the drives move (docs/bring-up.md).
  const auto node = canopen::NodeId::from(static_cast<unsigned>(bench_.hip_node));
  if (!node) return;
  (void)parts_.bus.send(hip::encode_bring_up(*node, set_point));  // a dropped one: the robot extrapolates
}

void BenchLoop::send_scenario_clock(const plant::WarpSample& warp) {
  // The clock sent now is the hip's for the next SYNC (one period ahead); the one sent a cycle ago is
  // the scenario time of now, which the recording holds.
  warp_now_ = warp_sent_;
  warp_sent_ = warp;
  const auto node = canopen::NodeId::from(static_cast<unsigned>(bench_.hip_node));
  if (!node) return;  // no hip robot on this bench
  const can::CanFrame frame =
      hip::encode_scenario_clock(*node, hip::ScenarioClock{warp.tau_s, warp.rate, warp.rate_per_s});
  (void)parts_.bus.send(frame);  // a full queue drops one clock reading; the robot extrapolates
}

bool BenchLoop::step_phase() {
  const double t = phase_time_s();
  const double T = period_s_;
  const bool first = !phase_started_;
  phase_started_ = true;
  if (current_ <= RunPhase::ramp) send_bring_up(lifted_set_point(bring_up_));
  switch (current_) {
    case RunPhase::connect:
      if (first) {
        // Boot-ups from before (a drive that powered up first) do not count: every drive must answer
        // this reset, so that none is configured and then reset by it.
        booted_ = {};
        parts_.master.reset_communication_all();
        if (parts_.master.clock().is_lockstep()) wait_for_boot_ups();
      }
      hold_measured();
      if (std::all_of(booted_.begin(), booted_.end(), [](bool b) { return b; })) {
        enter(RunPhase::configure);
      } else if (t > settings_.connect_timeout_s) {
        outcome_.setup_error = "no boot-up from every drive within " + std::to_string(settings_.connect_timeout_s) +
                               " s: check power, wiring, bit rate and node-ids";
        return false;
      }
      return true;
    case RunPhase::configure: {
      if (first) start_probe();
      hold_measured();
      if (!probed_) {
        if (probe_->done()) {
          if (!finish_probe()) return false;
          const auto configured = parts_.master.configure_all();
          if (!configured) {
            outcome_.setup_error = configured.error();
            return false;
          }
          for (master::Cia402Drive* drive : parts_.drives) drive->configure();
        } else if (t > settings_.configure_timeout_s) {
          outcome_.setup_error = "the drives' objects were not all read within " +
                                 std::to_string(settings_.configure_timeout_s) + " s";
          return false;
        }
        return true;
      }
      for (const master::Cia402Drive* drive : parts_.drives) {
        if (drive->configuration_failed() || parts_.master.status(drive->node()).setup == master::NodeSetup::failed) {
          outcome_.setup_error = "configuring node " + std::to_string(drive->node().value()) +
                                 " failed (the events say which object refused what)";
          return false;
        }
      }
      if (!nodes_started_ && parts_.master.all_configured() && all_drives(&master::Cia402Drive::configured)) {
        parts_.master.start_all();
        nodes_started_ = true;
      }
      if (nodes_started_ && all_drives(&master::Cia402Drive::has_actual_values)) {
        enter(RunPhase::home);
      } else if (t > settings_.configure_timeout_s) {
        outcome_.setup_error = "the drives were not configured and sending TPDOs within " +
                               std::to_string(settings_.configure_timeout_s) + " s";
        return false;
      }
      return true;
    }
    case RunPhase::home:
      for (int j = 0; j < kJointCount; ++j) {
        // An absolute encoder's stored offset holds already (the supervisor judged its angle from the
        // first TPDO1); homing it here would replace that offset with the start pose's guess.
        if (parts_.drives[j]->config().absolute_encoder) continue;
        if (!parts_.drives[j]->home_here(settings_.home_angles_rad[j])) {
          outcome_.setup_error = std::string("homing ") + kJointNames[j] + " failed (no position yet, or the offset does not fit)";
          return false;
        }
      }
      hold_measured();
      enter(RunPhase::enable);
      return true;
    case RunPhase::enable:
      if (first) {
        for (master::Cia402Drive* drive : parts_.drives) drive->enable();
      }
      hold_measured();
      if (all_drives(&master::Cia402Drive::enabled)) {
        ramp_.emplace(measured(), scenario_.joints.sample(0.0).q,
                      plant::JointVector::Constant(bench_.limits.ramp_speed_radps), kMinRampDuration_s);
        planned_cycles_.store(cycle_index_ + cycles_for(ramp_->duration_s()) + cycles_for(bring_up_.load_s) +
                                  outcome_.planned_gait_cycles + cycles_for(settings_.rest_s),
                              std::memory_order_relaxed);
        enter(RunPhase::ramp);
      } else if (t > settings_.enable_timeout_s) {
        outcome_.setup_error = "the drives did not reach Operation enabled within " +
                               std::to_string(settings_.enable_timeout_s) + " s";
        return false;
      }
      return true;
    case RunPhase::ramp: {
      const plant::HipState hip = plant::offset_hip(plant::warped(hip_, warp_.at(0.0)), to_offset(lifted_set_point(bring_up_)));
      write_set_points(ramp_->at(t + kTargetLeadPeriods * T), ramp_->at(t + kFeedforwardLeadPeriods * T), hip, true);
      send_scenario_clock(warp_.at(0.0));
      if (t + kTargetLeadPeriods * T >= ramp_->duration_s()) enter(RunPhase::load);
      return true;
    }
    case RunPhase::load: {
      // The joints hold the start pose (the ramp's end); the hip robot's set-point, sent one period
      // ahead as the clock is, reaches the scenario's state at t = 0 with the last cycle of the load.
      const JointReference still = ramp_->at(ramp_->duration_s());
      const plant::HipState hip =
          plant::offset_hip(plant::warped(hip_, warp_.at(0.0)), load_offset(bring_up_, t + kFeedforwardLeadPeriods * T));
      write_set_points(still, still, hip, true);
      send_bring_up(load_set_point(bring_up_, t + kScenarioClockLeadPeriods * T));
      send_scenario_clock(warp_.at(0.0));
      if (t + kScenarioClockLeadPeriods * T >= bring_up_.load_s) {
        enter(RunPhase::gait);
        gait_start_ = cycle_index_;
      }
      return true;
    }
    case RunPhase::gait: {
      ++outcome_.statistics.gait_cycles;
      const plant::WarpSample target_warp = warp_.at(t + kTargetLeadPeriods * T);
      const plant::WarpSample torque_warp = warp_.at(t + kFeedforwardLeadPeriods * T);
      reference_ = plant::warped(scenario_.joints, target_warp);
      write_set_points(reference_, plant::warped(scenario_.joints, torque_warp), plant::warped(hip_, torque_warp), true);
      const plant::WarpSample clock = warp_.at(t + kScenarioClockLeadPeriods * T);
      send_bring_up(gait_set_point(bring_up_, clock.rate));
      send_scenario_clock(clock);
      const double done = std::min(1.0, t / warp_.run_duration_s());
      progress_.store(kProgressBeforeGait + (kProgressAfterGait - kProgressBeforeGait) * done, std::memory_order_relaxed);
      if (t + kTargetLeadPeriods * T >= warp_.run_duration_s()) {
        rest_pose_ = plant::warped(scenario_.joints, warp_.at(warp_.run_duration_s())).q;
        enter(RunPhase::rest);
      }
      return true;
    }
    case RunPhase::rest: {
      const plant::WarpSample end = warp_.at(warp_.run_duration_s());
      plant::JointTrajectorySample still;
      still.q = rest_pose_;
      write_set_points(still, still, plant::warped(hip_, end), true);
      send_bring_up(gait_set_point(bring_up_, end.rate));
      send_scenario_clock(end);
      if (t >= settings_.rest_s) enter(RunPhase::disable);
      return true;
    }
    case RunPhase::disable:
      if (first) {
        for (master::Cia402Drive* drive : parts_.drives) drive->disable();
      }
      hold_measured();
      send_bring_up(gait_set_point(bring_up_, 0.0));
      send_scenario_clock(warp_.at(warp_.run_duration_s()));
      if (planned_cycles_.load(std::memory_order_relaxed) < cycle_index_ + 1) {
        planned_cycles_.store(cycle_index_ + 1, std::memory_order_relaxed);
      }
      if (std::all_of(parts_.drives.begin(), parts_.drives.end(), [](const master::Cia402Drive* d) {
            return d->state() == cia402::State::switch_on_disabled;
          })) {
        outcome_.completed = true;
        progress_.store(1.0, std::memory_order_relaxed);
        return false;
      }
      if (t > settings_.disable_timeout_s) {
        outcome_.setup_error = "the drives did not reach Switch on disabled within " +
                               std::to_string(settings_.disable_timeout_s) + " s";
        return false;
      }
      return true;
    case RunPhase::report:
      return false;
  }
  return false;
}

void BenchLoop::start_probe() {
  std::array<std::vector<ProbeItem>, kJointCount> items;
  for (int j = 0; j < kJointCount; ++j) {
    const master::Cia402Drive& drive = *parts_.drives[j];
    items[j] = probe_items(bench_.node_settings[j], drive.config().mode, drive.node(), parts_.master.pdos(drive.node()));
  }
  probe_.emplace(parts_.master, drive_nodes(parts_), std::move(items));
}

// Required objects missing: the run is refused, every one named (a drive lacking two objects is fixed
// in one go). Optional ones: the feature goes off, said once in the events and in the report.
bool BenchLoop::finish_probe() {
  probed_ = true;
  std::string refused;
  for (const MissingObject& missing : probe_->missing()) {
    const std::string_view profile = config::to_string(bench_.node_settings[missing.joint].profile);
    if (missing.item.required) {
      refused += (refused.empty() ? "" : "; ") + describe(missing, profile);
      continue;
    }
    master::Cia402Drive& drive = *parts_.drives[missing.joint];
    master::DriveConfig writes = drive.config();
    switch (missing.item.feature) {
      case DriveFeature::heartbeat_consumer:
        parts_.master.node_config(drive.node()).master_heartbeat_consumer_time = std::chrono::milliseconds(0);
        break;
      case DriveFeature::interpolation_period: writes.write_interpolation_period = false; break;
      case DriveFeature::following_error_window: writes.following_error_window_rad = 0.0; break;
      case DriveFeature::max_speed: writes.max_speed_radps = 0.0; break;
      case DriveFeature::quick_stop_option: writes.write_quick_stop_option = false; break;
      case DriveFeature::current_limit: writes.output_current_limit_A = 0.0; break;
      case DriveFeature::temperature:
        temperature_poll_.set_unavailable(missing.joint);
        outcome_.statistics.temperature_measured[static_cast<std::size_t>(missing.joint)] = false;
        break;
      case DriveFeature::product_code_check:
        parts_.master.node_config(drive.node()).read_product_code = false;
        break;
      case DriveFeature::none:
        break;
    }
    drive.set_writes(writes);
    const std::string line = describe(missing, profile) + ": " + missing.item.when_missing;
    post_event(telemetry::Severity::warning, "profile", missing.item.object.index, line);
    outcome_.features_off.push_back(line);
  }
  if (!refused.empty()) {
    outcome_.setup_error = "the drives lack objects the bench needs (docs/drive-profiles.md): " + refused;
    return false;
  }
  return true;
}

void BenchLoop::wait_for_boot_ups() {
  // Lockstep: nothing is owed to the master before the drives have booted, so the exchange would not
  // wait for them and virtual time would run on while the emulator's thread is still being scheduled,
  // differently in every run. Wait for the boot-ups in wall time instead (bounded), before any SYNC.
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(settings_.connect_timeout_s));
  CycleObservation scratch;
  while (!std::all_of(booted_.begin(), booted_.end(), [](bool b) { return b; }) &&
         std::chrono::steady_clock::now() < deadline) {
    pollfd fd{parts_.bus.poll_fd(), POLLIN, 0};
    (void)::poll(&fd, 1, 10);
    parts_.master.service();
    forward_master_events(scratch);
  }
}

void BenchLoop::record_cycle(const timing::CycleTiming& timing, double compute_us) {
  CycleRecord row;
  row.cycle = cycle_index_;
  row.run_time_s = static_cast<double>(cycle_index_) * period_s_;
  row.phase = current_;
  row.scenario_time_s = warp_now_.tau_s;
  for (int j = 0; j < kJointCount; ++j) {
    const master::Cia402Drive& drive = *parts_.drives[j];
    row.target_rad[j] = matched_target_[j];
    row.actual_rad[j] = drive.position_rad();
    row.velocity_radps[j] = drive.velocity_radps();
    row.feedforward_Nm[j] = feedforward_now_.joint_torque_Nm[j];
    row.torque_Nm[j] = drive.torque_Nm();
    row.current_A[j] = drive.current_A();
    row.statusword[j] = drive.statusword();
    row.temperature_C[j] = temperature_poll_.temperature_C(j);
  }
  row.contact_known = have_contact_;
  if (have_contact_) {
    for (int i = 0; i < 3; ++i) {
      row.heel_force_N[i] = latest_contact_.heel_force_N[i];
      row.toe_force_N[i] = latest_contact_.toe_force_N[i];
    }
    // Only this row's own reading: in real time a late sample leaves the previous one in place, which a
    // fit through the rows would read as the hip stopping (the model check skips windows with a gap).
    if (latest_contact_.hip_measured && latest_contact_.run_time_ns == plant_time_ns(std::llround(row.run_time_s * 1e9))) {
      row.hip_position_m = latest_contact_.hip_position_m;
    }
  }
  row.wakeup_latency_us = static_cast<double>(timing.latency_ns) * 1e-3;
  row.compute_us = compute_us;
  row.measurement_age_cycles = measurement_age_;
  parts_.recorder.record(row);
}

// The emulated plant steps once per SYNC that reached it: a SYNC the bus refused leaves its time that
// many periods behind the run's (CanopenMaster::syncs_refused), and its samples are matched by it.
std::int64_t BenchLoop::plant_time_ns(std::int64_t run_time_ns) const {
  return run_time_ns - static_cast<std::int64_t>(parts_.master.syncs_refused()) * std::llround(period_s_ * 1e9);
}

void BenchLoop::push_telemetry(std::int64_t run_time_ns) {
  if (parts_.contact != nullptr) {
    // Contact samples carry the bus time of the plant state they describe. Take those up to now: in
    // lockstep the one for now is in by the time the TPDOs for now are (the emulator stepped to this
    // state before it answered this SYNC), so the recording repeats exactly; in real time a late one
    // leaves the previous cycle's in place; a newer one waits.
    for (;;) {
      if (!have_pending_contact_) {
        if (!parts_.contact->try_pop(pending_contact_)) break;
        have_pending_contact_ = true;
      }
      if (pending_contact_.run_time_ns > plant_time_ns(run_time_ns)) break;
      latest_contact_ = pending_contact_;
      have_contact_ = true;
      have_pending_contact_ = false;
      if (parts_.telemetry != nullptr) parts_.telemetry->try_push(latest_contact_);
    }
  }
  if (parts_.telemetry == nullptr) return;
  telemetry::JointStateSample joints;
  joints.run_time_ns = run_time_ns;
  joints.wall_time_ns = wall_clock_ns();
  joints.scenario_time_ns = std::llround(warp_now_.tau_s * 1e9);
  joints.phase = to_string(current_);
  joints.measurement_age_cycles = static_cast<std::uint16_t>(std::min(measurement_age_, 0xFFFF));
  for (int j = 0; j < kJointCount; ++j) {
    const master::Cia402Drive& drive = *parts_.drives[j];
    telemetry::JointValues& v = joints.joints[j];
    v.target_position_rad = matched_target_[j];
    v.actual_position_rad = drive.position_rad();
    v.actual_velocity_radps = drive.velocity_radps();
    v.commanded_torque_Nm = feedforward_now_.joint_torque_Nm[j];
    v.actual_torque_Nm = drive.torque_Nm();
    v.following_error_rad = v.target_position_rad - v.actual_position_rad;
    v.current_A = drive.current_A();
    v.statusword = drive.statusword();
    v.temperature_C = temperature_poll_.temperature_C(j);
  }
  parts_.telemetry->try_push(joints);
  if (settings_.drive_status_every > 0 && cycle_index_ % static_cast<std::uint64_t>(settings_.drive_status_every) == 0) {
    telemetry::DriveStatusSample status;
    status.run_time_ns = run_time_ns;
    for (int j = 0; j < kJointCount; ++j) {
      const master::Cia402Drive& drive = *parts_.drives[j];
      const master::NodeStatus& node = parts_.master.status(drive.node());
      telemetry::DriveValues& d = status.drives[j];
      d.cia402_state = drive.state() ? static_cast<std::uint16_t>(*drive.state()) : 0;
      d.statusword = drive.statusword();
      d.mode = static_cast<std::int8_t>(drive.config().mode);
      d.error_code = node.last_emcy ? node.last_emcy->error_code : 0;
      d.current_A = drive.current_A();
      d.temperature_C = temperature_poll_.temperature_C(j);  // by SDO at a low rate (temperature_poll.h)
    }
    parts_.telemetry->try_push(status);
  }
}

LoopOutcome BenchLoop::run() {
  enter(RunPhase::connect);
  // What the profiles leave unmeasured, in the events as the probe's findings are: a DDS recording has
  // no summary.json, and `legbench check` reads them back from either (measured_quantities.h).
  for (const std::string& line : outcome_.features_off) post_event(telemetry::Severity::warning, "profile", 0, line);
  const bool lockstep = parts_.master.clock().is_lockstep();
  const auto exchange = [&] {
    if (lockstep) {
      (void)parts_.master.lockstep_cycle();  // a node that did not answer is the supervisor's finding
    } else {
      parts_.master.cycle();
    }
  };
  bool running = true;
  std::uint64_t stop_until = 0;
  while (running) {
    const timing::CycleTiming timing = parts_.clock.wait_next_cycle();
    const std::int64_t woke = steady_ns();
    cycle_stats_.record(timing);
    // The run's time is the SYNCs sent, not the clock's period count: the drives advance exactly one
    // interpolation period per SYNC (60C2h), so after an overrun that skipped a period boundary the
    // reference must not jump ahead of them by a period.
    cycle_index_ = parts_.master.syncs_sent();
    cycle_.store(cycle_index_, std::memory_order_relaxed);

    parts_.master.service();
    for (master::Cia402Drive* drive : parts_.drives) drive->update();
    CycleObservation observation;
    observe(observation);
    if (!safe_stop_.triggered()) {
      const Finding finding = supervise(limits_, observation);
      if (finding) {
        safe_stop_.trigger(finding, cycle_index_);
        outcome_.stop = finding;
        const std::string text = describe(finding);  // the one allocation of a stopping run
        post_event(telemetry::Severity::fault, "supervisor", static_cast<std::uint32_t>(finding.reason), text);
        stop_until = cycle_index_ + std::max<std::uint64_t>(2, cycles_for(kShutdownTimeout_s));
      }
    }
    if (safe_stop_.triggered()) {
      // Quick stop at once, disable the cycle after (safe_stop.h); the targets hold the measured pose.
      for (master::Cia402Drive* drive : parts_.drives) {
        // Disable voltage, not the walk down: a drive last heard in Operation enabled that fell silent
        // would otherwise be sent Disable operation (0x0007) and stay powered if it still listens.
        if (cycle_index_ == safe_stop_.trigger_cycle()) {
          drive->quick_stop();
        } else {
          drive->disable_voltage();
        }
        // The controlword of this cycle was made by update() before the supervisor spoke: make it
        // again, so that the quick stop goes out with this cycle's SYNC, not the next one's.
        drive->update();
      }
      if (cycle_index_ == safe_stop_.trigger_cycle() + 1) disable_by_sdo_too();
      hold_measured();
      const bool all_off = std::all_of(parts_.drives.begin(), parts_.drives.end(), [](const master::Cia402Drive* d) {
        return !d->enabled() && d->state() != cia402::State::quick_stop_active;
      });
      if ((safe_stop_.complete(cycle_index_) && all_off) || cycle_index_ >= stop_until) running = false;
    } else {
      running = step_phase();
      if (!running && !outcome_.completed) {
        // A setup error: leave every drive disabled before reporting.
        for (master::Cia402Drive* drive : parts_.drives) drive->disable();
      }
    }
    const double now_run_s = static_cast<double>(cycle_index_) * period_s_;
    exchange();
    // The drives answer SDO once configured and started (before that the configuration owns their
    // queues); until the loop ends, safe stop included: the temperature after a fault matters too.
    temperature_poll_.after_exchange(cycle_index_, nodes_started_);
    const double compute_us = static_cast<double>(steady_ns() - woke) * 1e-3;
    push_telemetry(static_cast<std::int64_t>(std::llround(now_run_s * 1e9)));
    record_cycle(timing, compute_us);
  }
  // Setup errors: a few more exchanges so the disable commands reach the drives.
  if (!outcome_.completed && !safe_stop_.triggered()) {
    const std::uint64_t until = cycle_index_ + cycles_for(kShutdownTimeout_s);
    while (cycle_index_ < until && std::any_of(parts_.drives.begin(), parts_.drives.end(),
                                               [](const master::Cia402Drive* d) { return d->enabled(); })) {
      (void)parts_.clock.wait_next_cycle();
      cycle_index_ = parts_.master.syncs_sent();
      parts_.master.service();
      for (master::Cia402Drive* drive : parts_.drives) {
        drive->update();
        drive->disable();
      }
      exchange();
    }
  }
  if (!outcome_.phases.empty()) outcome_.phases.back().last_cycle = cycle_index_;
  outcome_.cycles = cycle_index_ + 1;
  outcome_.statistics.overruns = cycle_stats_.overruns();
  outcome_.clamped_torque_set_points = control_.clamped_set_points();
  phase_.store(RunPhase::report, std::memory_order_relaxed);
  return outcome_;
}

}  // namespace legbench::bench
