#include <legbench/drivers/emulator/drive_emulator.h>

#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>

#include <legbench/drivers/canopen/sync.h>

namespace legbench::emulator {

using std::chrono::nanoseconds;

namespace {

AxisConfigs with_demand_feedforward(AxisConfigs axes, double factor) {
  for (AxisConfig& axis : axes) axis.demand_velocity_feedforward = factor;
  return axes;
}


constexpr double kOverTemperatureMarginK = 2.0;  // the injected heat puts the winding this far past its limit

EmulatedDriveConfig drive_config(const plant::DriveParameters& drive, const AxisConfig& axis, canopen::NodeId node,
                                 nanoseconds period) {
  EmulatedDriveConfig config;
  config.node = node;
  config.units = axis.units;
  config.rated_current_mA = static_cast<std::uint32_t>(std::lround(drive.motor.nominal_current_A * 1000.0));
  // As shipped: the factory limit until a master writes the bench's (Cia402Drive::configure).
  config.output_current_limit_mA =
      static_cast<std::uint32_t>(std::lround(plant::factory_output_current_limit_A(drive.motor) * 1000.0));
  const double rpm = axis.max_motor_speed_radps * 60.0 / (2.0 * std::numbers::pi);
  config.max_motor_speed = static_cast<std::uint32_t>(std::lround(rpm / axis.units.velocity_unit_rpm));
  config.following_error = axis.following_error;
  config.interpolation_period = period;
  return config;
}

// Lockstep (DriveEmulator::after_step_): EMCYs (COB-ID 081h-0FFh) wait for the next SYNC, every other
// frame goes on.
class EmcyHolder final : public FrameSink {
 public:
  EmcyHolder(FrameSink& out, FrameList& held) : out_(out), held_(held) {}
  void send(const can::CanFrame& frame) override {
    const bool emcy = !frame.is_extended() && frame.id() > 0x080 && frame.id() <= 0x0FF;
    if (emcy) {
      held_.send(frame);
    } else {
      out_.send(frame);
    }
  }
  void flush() override { out_.flush(); }

 private:
  FrameSink& out_;
  FrameList& held_;
};

EmulatorOptions with_holding_brakes(EmulatorOptions options) {
  options.physics.holding_brakes = options.holding_brakes;
  return options;
}

}  // namespace

DriveEmulator::DriveEmulator(const plant::LegParameters& leg, const plant::DriveSet& drives,
                             const plant::HipMotionSource& hip, EmulatorOptions options)
    : options_(with_holding_brakes(std::move(options))),
      leg_(leg),
      axis_configs_(with_demand_feedforward(make_axis_configs(drives, leg, options_.bandwidths),
                                            options_.demand_velocity_feedforward)),
      hip_(hip),
      physics_(std::make_unique<DriveSetPhysics>(leg_, axis_configs_, hip_, options_.physics)),
      period_(options_.physics.timing.period) {
  std::set<unsigned> seen;
  for (const canopen::NodeId node : options_.nodes) {
    if (!seen.insert(node.value()).second) {
      throw std::invalid_argument("emulator: node-id " + std::to_string(node.value()) + " given to two joints");
    }
  }
  for (int i = 0; i < kAxisCount; ++i) {
    drives_[static_cast<std::size_t>(i)] = std::make_unique<EmulatedDrive>(
        drive_config(drives[static_cast<std::size_t>(i)], axis_configs_[static_cast<std::size_t>(i)],
                     options_.nodes[static_cast<std::size_t>(i)], period_),
        &physics_->axis(i));
  }
  physics_->reset(options_.start_q, plant::JointVector::Zero());
  faults_.reserve(options_.faults.size() + 16);
  for (const FaultSpec& spec : options_.faults) faults_.push_back({spec, axis_of(spec), false});
}

int DriveEmulator::axis_of(const FaultSpec& spec) const {
  if (spec.joint) return *spec.joint;
  for (int i = 0; i < kAxisCount; ++i) {
    if (spec.node && options_.nodes[static_cast<std::size_t>(i)].value() == *spec.node) return i;
  }
  std::string nodes;
  for (const canopen::NodeId node : options_.nodes) nodes += (nodes.empty() ? "" : ", ") + std::to_string(node.value());
  throw FaultSpecError("fault spec '" + spec.text + "': node " + std::to_string(spec.node.value_or(0)) +
                       " is not emulated (nodes " + nodes + ")");
}

std::optional<nanoseconds> DriveEmulator::emulator_time() const {
  if (!first_sync_) return std::nullopt;
  return now_ - *first_sync_;
}

void DriveEmulator::start(nanoseconds now, FrameSink& out) {
  now_ = effective_now(now);
  // Faults without a time apply before anything is sent (a node silent from the start sends no boot-up).
  for (PendingFault& fault : faults_) {
    if (!fault.spec.at_s && !fault.done) {
      apply(fault.spec, fault.axis);
      fault.done = true;
    }
  }
  for (auto& drive : drives_) drive->start(now_, out);
}

void DriveEmulator::inject(const FaultSpec& spec) {
  const int axis = axis_of(spec);
  if (!spec.at_s) {
    apply(spec, axis);
    return;
  }
  faults_.push_back({spec, axis, false});
}

void DriveEmulator::apply_due_faults() {
  const auto elapsed = emulator_time();
  if (!elapsed) return;
  for (PendingFault& fault : faults_) {
    if (fault.done || !fault.spec.at_s) continue;
    if (std::chrono::duration<double>(*elapsed).count() + 1e-12 >= *fault.spec.at_s) {
      apply(fault.spec, fault.axis);
      fault.done = true;
    }
  }
}

void DriveEmulator::apply(const FaultSpec& spec, int axis) {
  EmulatedDrive& d = drive(axis);
  DriveAxis& a = physics_->axis(axis);
  switch (spec.kind) {
    case FaultKind::following_error:
      physics_->apply_brake(axis);
      brake_until_fault_[static_cast<std::size_t>(axis)] = true;
      break;
    case FaultKind::heartbeat_loss:
      d.set_deaf_to_heartbeat(true);
      break;
    case FaultKind::rpdo_timeout:
      d.set_deaf_to_rpdos(true);
      break;
    case FaultKind::over_current:
      a.inject_bridge_fault(physics_->ticks().current_per_period);
      break;
    case FaultKind::over_temperature: {
      const MotorModel& motor = a.motor();
      const double rise_K = motor.config().thermal.max_winding_C + kOverTemperatureMarginK - motor.winding_C();
      if (rise_K > 0.0) a.inject_winding_heat(rise_K * motor.thermal().winding_heat_capacity_J_per_K());
      break;
    }
    case FaultKind::silent:
      d.set_silent(true);
      break;
    case FaultKind::bus_off:
      d.enter_bus_off(now_, spec.duration);
      break;
    case FaultKind::host_stall:
      stall_requested_ = spec.duration;  // the runner's thread sleeps it off after this pass
      break;
    case FaultKind::plant_divergence:
      physics_->inject_non_finite_torque(axis);
      break;
  }
  if (injection_event_count_ < kInjectionEventCapacity) {
    injection_events_[injection_event_count_++] =
        EmulatorEvent{EmulatorEvent::Source::injection, axis, d.node(), {}, spec.kind, now_};
  }
}

void DriveEmulator::maybe_rebuild_physics() {
  const auto wanted = drive(0).interpolation_period();
  if (!wanted || *wanted == period_) return;
  DriveSetOptions options = options_.physics;
  options.timing.period = *wanted;
  try {
    (void)resolve_timing(options.timing);
  } catch (const std::invalid_argument&) {
    return;  // a period the loops cannot tick: keep the present one (see the header)
  }
  const plant::PlantState state = physics_->plant_state();
  auto rebuilt = std::make_unique<DriveSetPhysics>(leg_, axis_configs_, hip_, options);
  rebuilt->reset(state.q, state.qd, state.t_s);
  if (belt_mps_) rebuilt->set_treadmill_speed(*belt_mps_);
  physics_ = std::move(rebuilt);
  for (int i = 0; i < kAxisCount; ++i) drive(i).attach(&physics_->axis(i));
  period_ = *wanted;
}

void DriveEmulator::on_sync(FrameSink& out) {
  maybe_rebuild_physics();
  ++sync_count_;
  if (options_.lockstep) now_ = period_ * static_cast<std::int64_t>(sync_count_);
  for (const can::CanFrame& frame : after_step_.frames()) out.send(frame);
  after_step_.clear();
  if (!first_sync_) first_sync_ = now_;
  for (int i = 0; i < kAxisCount; ++i) {
    EmulatedDrive& d = drive(i);
    if (!d.silent() && !d.bus_off()) commands_[static_cast<std::size_t>(i)] = d.sync_begin(now_, out);
  }
  out.flush();  // the TPDOs of this SYNC go out before the physics computes the next period
  apply_due_faults();
  if (pending_clock_ && options_.hip_clock != nullptr) {
    options_.hip_clock->set(physics_->plant_state().t_s,
                            plant::WarpSample{pending_clock_->tau_s, pending_clock_->rate, pending_clock_->rate_per_s});
    pending_clock_.reset();
  }
  if (pending_bring_up_ && options_.hip_clock != nullptr) {
    const hip::BringUpSetPoint& b = *pending_bring_up_;
    options_.hip_clock->set_offset(physics_->plant_state().t_s, plant::HipOffset{b.lift_m, b.lift_mps, 0.0, b.weight_scale});
    physics_->set_treadmill_speed(b.belt_mps);
    belt_mps_ = b.belt_mps;
    pending_bring_up_.reset();
  }
  const AxisFeedbacks& feedback = physics_->step(commands_);
  if (options_.on_step) options_.on_step(physics_->plant_state(), period_ * static_cast<std::int64_t>(sync_count_));
  EmcyHolder holding_emcys(out, after_step_);
  FrameSink& after = options_.lockstep ? static_cast<FrameSink&>(holding_emcys) : out;
  for (int i = 0; i < kAxisCount; ++i) {
    drive(i).sync_end(feedback[static_cast<std::size_t>(i)], now_, after);
    auto& brake = brake_until_fault_[static_cast<std::size_t>(i)];
    if (brake && drive(i).fault_active(DriveFault::following_error)) {
      physics_->release_brake(i);  // the blocked joint is freed once the drive has tripped on it
      brake = false;
    }
  }
}

void DriveEmulator::on_frame(const can::CanFrame& frame, nanoseconds now, FrameSink& out) {
  now_ = effective_now(now);
  bool sync = false;
  for (const auto& d : drives_) sync = sync || d->is_sync(frame);
  if (sync) {
    on_sync(out);
    return;
  }
  if (options_.hip_clock_node) {
    if (const auto clock = hip::decode_scenario_clock(*options_.hip_clock_node, frame)) {
      pending_clock_ = clock;
      return;
    }
    if (const auto bring_up = hip::decode_bring_up(*options_.hip_clock_node, frame)) {
      pending_bring_up_ = bring_up;
      return;
    }
  }
  for (auto& d : drives_) d->on_frame(frame, now_, out);
}

void DriveEmulator::on_time(nanoseconds now, FrameSink& out) {
  now_ = effective_now(now);
  apply_due_faults();
  // Lockstep: an EMCY of a timer's finding (a consumer's timeout) waits for the next SYNC, as those of
  // the physics do (after_step_).
  EmcyHolder holding_emcys(out, after_step_);
  FrameSink& sink = options_.lockstep ? static_cast<FrameSink&>(holding_emcys) : out;
  for (auto& d : drives_) d->on_time(now_, sink);
}

std::optional<nanoseconds> DriveEmulator::next_deadline() const {
  std::optional<nanoseconds> next;
  for (const auto& d : drives_) {
    const auto t = d->next_deadline();
    if (t && (!next || *t < *next)) next = t;
  }
  if (first_sync_) {
    for (const PendingFault& fault : faults_) {
      if (fault.done || !fault.spec.at_s) continue;
      const nanoseconds t = *first_sync_ + std::chrono::duration_cast<nanoseconds>(std::chrono::duration<double>(*fault.spec.at_s));
      if (!next || t < *next) next = t;
    }
  }
  return next;
}

void DriveEmulator::drain_events(const std::function<void(const EmulatorEvent&)>& sink) {
  for (std::size_t k = 0; k < injection_event_count_; ++k) sink(injection_events_[k]);
  injection_event_count_ = 0;
  for (int i = 0; i < kAxisCount; ++i) {
    EmulatedDrive& d = drive(i);
    for (const DriveEvent& event : d.events()) {
      sink(EmulatorEvent{EmulatorEvent::Source::drive, i, d.node(), event, FaultKind::silent, event.at});
    }
    d.clear_events();
  }
}

}  // namespace legbench::emulator
