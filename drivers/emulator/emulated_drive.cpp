// EmulatedDrive (emulated_drive.h): the CiA 301 slave's NMT, frames, SYNC and timers, and the CiA 402
// drive. Its object dictionary and the PDO rules are in emulated_drive_dictionary.cpp.

#include <legbench/drivers/emulator/emulated_drive.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <legbench/drivers/canopen/emcy.h>
#include <legbench/drivers/canopen/sync.h>
#include <legbench/drivers/cia402/homing.h>
#include <legbench/drivers/cia402/objects.h>

namespace legbench::emulator {

using canopen::AbortCode;
using canopen::fail;
using canopen::NmtState;
using canopen::PdoDirection;
using canopen::Result;
using std::chrono::nanoseconds;
namespace object = cia402::object;
namespace epos4 = cia402::epos4;
namespace od = canopen::od;

std::string_view to_string(DriveFault fault) {
  switch (fault) {
    case DriveFault::following_error: return "following error";
    case DriveFault::over_current: return "over-current";
    case DriveFault::over_temperature: return "over-temperature";
    case DriveFault::heartbeat: return "heartbeat error";
    case DriveFault::rpdo_timeout: return "RPDO timeout";
    case DriveFault::bus_off: return "CAN bus-off";
    case DriveFault::position_sensor: return "position sensor error";
  }
  return "fault";
}

std::uint16_t emcy_code(DriveFault fault) {
  switch (fault) {
    case DriveFault::following_error: return canopen::emcy_code::kFollowingError;
    case DriveFault::over_current: return canopen::emcy_code::kContinuousOverCurrent;
    case DriveFault::over_temperature: return canopen::emcy_code::kExcessTemperatureDevice;
    case DriveFault::heartbeat: return canopen::emcy_code::kLifeGuardOrHeartbeat;
    case DriveFault::rpdo_timeout: return canopen::emcy_code::kRpdoTimeout;
    case DriveFault::bus_off: return canopen::emcy_code::kCanBusOff;
    case DriveFault::position_sensor: return canopen::emcy_code::kPositionSensor;
  }
  return canopen::emcy_code::kGenericError;
}

std::uint8_t error_register_bit(DriveFault fault) {
  switch (fault) {
    case DriveFault::following_error: return canopen::kErrorRegisterDeviceProfile;
    case DriveFault::over_current: return canopen::kErrorRegisterCurrent;
    case DriveFault::over_temperature: return canopen::kErrorRegisterTemperature;
    case DriveFault::heartbeat:
    case DriveFault::rpdo_timeout:
    case DriveFault::bus_off: return canopen::kErrorRegisterCommunication;
    case DriveFault::position_sensor: return canopen::kErrorRegisterDeviceProfile;
  }
  return 0;
}

namespace {

constexpr std::uint16_t kCommunicationFirst = 0x1000;  // a communication reset restores 1000h-1FFFh
constexpr std::uint16_t kCommunicationLast = 0x1FFF;

}  // namespace

// degC -> 3201h's INTEGER16 in 0.1 degC, rounded, saturated.
std::int64_t EmulatedDrive::temperature_to_drive(double celsius) {
  const double tenths = std::round(celsius / epos4::kTemperatureUnit_C);
  return static_cast<std::int64_t>(std::clamp(tenths, -32768.0, 32767.0));
}

EmulatedDrive::EmulatedDrive(const EmulatedDriveConfig& config, DriveAxis* axis)
    : config_(config),
      axis_(axis),
      sdo_(config.node, store_),
      producer_(config.node, nanoseconds::zero(), NmtState::pre_operational) {
  build_object_dictionary();
  install_hooks();
  const ObjectStore& s = store_;
  slots_ = Slots{s.slot(object::kControlword.address),
                 s.slot(object::kStatusword.address),
                 s.slot(object::kModesOfOperation.address),
                 s.slot(object::kModesOfOperationDisplay.address),
                 s.slot(object::kPositionActualValue.address),
                 s.slot(object::kVelocityActualValue.address),
                 s.slot(object::kTorqueActualValue.address),
                 s.slot(object::kCurrentActualValue.address),
                 s.slot(object::kFollowingErrorActualValue.address),
                 s.slot(epos4::kCurrentActualAverageValue.address),
                 s.slot(epos4::kCurrentActualValue.address),
                 s.slot(object::kErrorCode.address),
                 s.slot(drive_object::kErrorRegister),
                 s.slot(object::kQuickStopOptionCode.address),
                 s.slot(object::kTargetPosition.address),
                 s.slot(object::kTargetVelocity.address),
                 s.slot(object::kTargetTorque.address),
                 s.slot(object::kVelocityOffset.address),
                 s.slot(object::kTorqueOffset.address),
                 s.slot(epos4::kHomePosition.address),
                 s.slot(object::kHomingMethod.address),
                 s.slot(drive_object::kProducerHeartbeat),
                 s.slot(drive_object::kCobIdSync),
                 s.slot(drive_object::kCobIdEmcy),
                 s.slot(epos4::kMotorTemperature.address),
                 s.slot(epos4::kMotorOutputCurrentLimit.address),
                 s.slot(object::kFollowingErrorWindow.address),
                 s.slot(object::kFollowingErrorTimeOut.address),
                 s.slot(object::kMaxTorque.address)};
}

// ------------------------------------------------------------------------------------------- NMT

void EmulatedDrive::push_event(DriveEvent event) {
  event.at = now_;
  if (event_count_ < kEventCapacity) {
    events_[event_count_++] = event;
  } else {
    ++events_lost_;
  }
}

void EmulatedDrive::send(const can::CanFrame& frame) {
  if (on_bus() && out_ != nullptr) out_->send(frame);
}

void EmulatedDrive::set_nmt(NmtState state) {
  if (state == nmt_) return;
  nmt_ = state;
  producer_.set_state(state);
  if (state == NmtState::operational) {
    for (TpdoRuntime& t : tpdos_) {
      t.sync_counter = 0;
      t.sent_once = false;
    }
  }
  rpdo1_deadline_.reset();
  for (RpdoRuntime& r : rpdos_) r.pending = false;
  push_event({.kind = DriveEvent::Kind::nmt_state, .nmt = state});
}

void EmulatedDrive::reset_communication() {
  store_.restore_defaults(kCommunicationFirst, kCommunicationLast);
  producer_.set_period(nanoseconds::zero());
  consumer_.reset();
  pdos_dirty_ = true;
  rpdo1_deadline_.reset();
}

void EmulatedDrive::reset_application() {
  store_.restore_defaults(0x0000, 0xFFFF);
  reset_communication();
  fsm_ = cia402::DriveStateMachine{};
  faults_ = 0;
  reported_axis_faults_ = {};
  home_shift_ = 0;
  homing_done_ = false;
  homing_error_ = false;
  if (axis_ != nullptr) axis_->clear_faults();
}

void EmulatedDrive::boot(nanoseconds now) {
  now_ = now;
  nmt_ = NmtState::boot_up;
  send(canopen::encode_boot_up(config_.node));
  push_event({.kind = DriveEvent::Kind::boot_up, .nmt = NmtState::boot_up});
  set_nmt(canopen::after_boot_up());
  evaluate_fsa();  // transition 1: initialisation is instant
}

void EmulatedDrive::start(nanoseconds now, FrameSink& out) {
  out_ = &out;
  now_ = now;
  reset_application();
  boot(now);
  out_ = nullptr;
}

bool EmulatedDrive::is_sync(const can::CanFrame& frame) const {
  const auto cob = static_cast<std::uint32_t>(store_.get(slots_.cob_id_sync));
  return on_bus() && canopen::decode_sync(frame, cob & can::kStandardIdMask).has_value();
}

void EmulatedDrive::on_frame(const can::CanFrame& frame, nanoseconds now, FrameSink& out) {
  if (!on_bus()) return;  // off the bus: hears nothing
  if (!canopen::is_classic_standard_data(frame) && !frame.is_remote()) return;
  out_ = &out;
  now_ = now;
  const std::uint32_t id = frame.id();
  if (id == canopen::kCobIdNmt) {
    if (const auto request = canopen::decode_nmt(frame); request && request->addresses(config_.node)) {
      switch (request->command) {
        case canopen::NmtCommand::reset_node:
          reset_application();
          boot(now);
          break;
        case canopen::NmtCommand::reset_communication:
          reset_communication();
          boot(now);
          break;
        default:
          if (nmt_ != NmtState::boot_up) set_nmt(canopen::apply(request->command, nmt_));
          break;
      }
    }
  } else if (id == sdo_.request_cob_id()) {
    if (nmt_ == NmtState::pre_operational || nmt_ == NmtState::operational) {
      if (auto response = sdo_.on_frame(frame, now)) send(*response);
    }
  } else if (consumer_ && id == canopen::kCobIdNmtErrorControlBase + consumer_->producer().value()) {
    if (!deaf_to_heartbeat_) (void)consumer_->feed(frame, now);  // resumed: the fault waits for a reset
  } else if (nmt_ == NmtState::operational && !deaf_to_rpdos_ && !frame.is_remote()) {
    if (pdos_dirty_) rebuild_pdos();
    for (unsigned n = 0; n < kPdoCount; ++n) {
      RpdoRuntime& r = rpdos_[n];
      if (!r.valid || r.can_id != id) continue;
      if (frame.length() < r.mapping.byte_length()) {
        // CiA 301: PDO not processed due to a length error. Reported, no fault.
        const canopen::EmcyMessage emcy{config_.node, canopen::emcy_code::kPdoLengthError,
                                        static_cast<std::uint8_t>(error_register() | canopen::kErrorRegisterGeneric |
                                                                  canopen::kErrorRegisterCommunication),
                                        {}};
        const auto cob = static_cast<std::uint32_t>(store_.get(slots_.cob_id_emcy));
        if ((cob & canopen::kEmcyCobIdInvalidBit) == 0) send(canopen::encode_emcy(emcy));
        break;
      }
      if (n == 0) {
        const auto timer_ms = store_.get(ObjectAddress{od::kRpdoCommunicationBase, canopen::kPdoEventTimerSub});
        if (timer_ms > 0) rpdo1_deadline_ = now + std::chrono::milliseconds(timer_ms);
      }
      if (canopen::is_synchronous(r.transmission_type)) {
        std::copy_n(frame.payload().begin(), r.mapping.byte_length(), r.data.begin());
        r.pending = true;
      } else {
        apply_rpdo(r, frame.payload());
      }
      break;
    }
  }
  out_ = nullptr;
}

void EmulatedDrive::apply_rpdo(RpdoRuntime& rpdo, std::span<const std::uint8_t> data) {
  const auto values = rpdo.mapping.unpack(data);
  if (!values) return;
  for (std::size_t k = 0; k < values->size(); ++k) {
    // A value the object refuses (an unsupported mode) is dropped, as the EPOS4 ignores it.
    (void)store_.write_value(rpdo.mapping.entries()[k].object, (*values)[k]);
  }
}

void EmulatedDrive::send_tpdo(TpdoRuntime& tpdo) {
  std::array<std::int64_t, canopen::kPdoMaxEntries> values{};
  for (std::size_t k = 0; k < tpdo.mapping.size(); ++k) values[k] = store_.get(tpdo.slots[k]);
  const auto payload = tpdo.mapping.pack(std::span<const std::int64_t>(values.data(), tpdo.mapping.size()));
  if (!payload) return;
  tpdo.last = *payload;
  tpdo.sent_once = true;
  send(can::CanFrame::data(tpdo.can_id, can::IdFormat::standard, payload->span()));
}

// ------------------------------------------------------------------------------------------ SYNC

AxisCommand EmulatedDrive::sync_begin(nanoseconds now, FrameSink& out) {
  out_ = &out;
  now_ = now;
  if (pdos_dirty_) rebuild_pdos();
  if (nmt_ == NmtState::operational && on_bus()) {
    for (RpdoRuntime& r : rpdos_) {
      if (r.valid && r.pending) {
        r.pending = false;
        apply_rpdo(r, std::span<const std::uint8_t>(r.data.data(), r.mapping.byte_length()));
      }
    }
    evaluate_fsa();
    for (TpdoRuntime& t : tpdos_) {
      if (!t.valid) continue;
      const std::uint8_t type = t.transmission_type;
      if (type >= canopen::kPdoSynchronousCyclicMin && type <= canopen::kPdoSynchronousCyclicMax) {
        if (++t.sync_counter >= type) {
          t.sync_counter = 0;
          send_tpdo(t);
        }
      } else if (type == canopen::kPdoSynchronousAcyclic) {
        std::array<std::int64_t, canopen::kPdoMaxEntries> values{};
        for (std::size_t k = 0; k < t.mapping.size(); ++k) values[k] = store_.get(t.slots[k]);
        const auto payload = t.mapping.pack(std::span<const std::int64_t>(values.data(), t.mapping.size()));
        if (payload && (!t.sent_once || !(*payload == t.last))) send_tpdo(t);
      }
    }
  } else {
    evaluate_fsa();
  }
  AxisCommand command;
  command.output_current_limit_A = static_cast<double>(store_.get(slots_.output_current_limit)) * 1e-3;
  command.following_error = FollowingErrorLimits{static_cast<std::uint32_t>(store_.get(slots_.following_error_window)),
                                                 static_cast<std::uint16_t>(store_.get(slots_.following_error_timeout))};
  command.max_torque_permille = static_cast<std::uint16_t>(store_.get(slots_.max_torque));
  const cia402::State state = fsm_.state;
  const auto mode = cia402::mode_from_raw(static_cast<std::int8_t>(store_.get(slots_.mode_display)))
                        .value_or(cia402::Mode::no_mode);
  if (state == cia402::State::operation_enabled) {
    command.enabled = true;
    command.set_points.mode = mode;
    command.set_points.target_position =
        static_cast<std::int32_t>(store_.get(slots_.target_position) - std::int64_t{home_shift_});
    command.set_points.target_velocity = static_cast<std::int32_t>(store_.get(slots_.target_velocity));
    command.set_points.target_torque = static_cast<std::int16_t>(store_.get(slots_.target_torque));
    command.set_points.velocity_offset = static_cast<std::int32_t>(store_.get(slots_.velocity_offset));
    command.set_points.torque_offset = static_cast<std::int16_t>(store_.get(slots_.torque_offset));
  } else if (state == cia402::State::quick_stop_active &&
             store_.get(slots_.quick_stop_option) != static_cast<std::int64_t>(cia402::QuickStopOption::disable_drive_function)) {
    command.enabled = true;  // braking to standstill in csv (see the header)
    command.set_points.mode = cia402::Mode::cyclic_sync_velocity;
  }
  out_ = nullptr;
  return command;
}

void EmulatedDrive::sync_end(const AxisFeedback& feedback, nanoseconds now, FrameSink& out) {
  out_ = &out;
  now_ = now;
  raw_position_ = feedback.position_actual;
  store_.set(slots_.position_actual, std::int64_t{feedback.position_actual} + home_shift_);
  store_.set(slots_.velocity_actual, feedback.velocity_actual);
  store_.set(slots_.torque_actual, feedback.torque_actual);
  const double permille =
      config_.rated_current_mA > 0 ? 1000.0 * feedback.current_actual_mA / static_cast<double>(config_.rated_current_mA) : 0.0;
  store_.set(slots_.current_actual_permille, static_cast<std::int64_t>(permille));
  store_.set(slots_.following_error, feedback.following_error);
  store_.set(slots_.current_average, feedback.current_actual_mA);
  store_.set(slots_.current_instant, feedback.current_instant_mA);
  store_.set(slots_.motor_temperature, temperature_to_drive(feedback.winding_C));
  const AxisFaults& f = feedback.faults;
  if (f.following_error && !reported_axis_faults_.following_error) raise(DriveFault::following_error);
  if (f.over_current && !reported_axis_faults_.over_current) raise(DriveFault::over_current);
  if (f.over_temperature && !reported_axis_faults_.over_temperature) raise(DriveFault::over_temperature);
  if (f.position_sensor && !reported_axis_faults_.position_sensor) raise(DriveFault::position_sensor);
  reported_axis_faults_ = f;
  evaluate_fsa();
  if (nmt_ == NmtState::operational && on_bus()) {
    for (TpdoRuntime& t : tpdos_) {
      if (!t.valid || !canopen::is_event_driven(t.transmission_type)) continue;
      std::array<std::int64_t, canopen::kPdoMaxEntries> values{};
      for (std::size_t k = 0; k < t.mapping.size(); ++k) values[k] = store_.get(t.slots[k]);
      const auto payload = t.mapping.pack(std::span<const std::int64_t>(values.data(), t.mapping.size()));
      if (payload && (!t.sent_once || !(*payload == t.last))) send_tpdo(t);
    }
  }
  out_ = nullptr;
}

// ------------------------------------------------------------------------------------------ time

void EmulatedDrive::enter_bus_off(nanoseconds now, nanoseconds duration) {
  bus_off_until_ = now + duration;
}

void EmulatedDrive::on_time(nanoseconds now, FrameSink& out) {
  out_ = &out;
  now_ = now;
  if (bus_off_until_ && now >= *bus_off_until_) {
    bus_off_until_.reset();  // recovered: reports it (EMCY 81FDh) and faults
    // What it missed meanwhile is the bus-off's doing, not a second fault: the deadlines start afresh.
    rpdo1_deadline_.reset();
    if (consumer_) consumer_.emplace(consumer_->producer(), consumer_->consumer_time());
    raise(DriveFault::bus_off);
  }
  if (on_bus()) {
    if (nmt_ != NmtState::boot_up) {
      if (auto heartbeat = producer_.due(now)) send(*heartbeat);
    }
    if (consumer_) {
      if (const auto event = consumer_->check(now); event && event->kind == canopen::HeartbeatEvent::Kind::timeout) {
        raise(DriveFault::heartbeat);
      }
    }
    if (rpdo1_deadline_ && nmt_ == NmtState::operational && now > *rpdo1_deadline_) {
      rpdo1_deadline_.reset();
      raise(DriveFault::rpdo_timeout);
    }
    if (auto abort = sdo_.check_timeout(now)) send(*abort);
    evaluate_fsa();
  }
  out_ = nullptr;
}

std::optional<nanoseconds> EmulatedDrive::next_deadline() const {
  std::optional<nanoseconds> next;
  const auto consider = [&next](std::optional<nanoseconds> t) {
    if (t && (!next || *t < *next)) next = t;
  };
  consider(bus_off_until_);
  if (on_bus()) {
    if (nmt_ != NmtState::boot_up) consider(producer_.next_due());
    if (consumer_) {
      // The check fires once `now` is past the deadline.
      if (const auto d = consumer_->deadline(); d && !consumer_->timed_out()) consider(*d + nanoseconds(1));
    }
    if (rpdo1_deadline_ && nmt_ == NmtState::operational) consider(*rpdo1_deadline_ + nanoseconds(1));
    consider(sdo_.deadline());
  }
  return next;
}

// ---------------------------------------------------------------------------------------- CiA 402

cia402::DriveEvents EmulatedDrive::drive_events() const {
  cia402::DriveEvents events;
  events.fault = faults_ != 0;
  events.fault_reaction_running = false;  // 605Eh = 0: the power stage is off at once
  const auto option = cia402::quick_stop_option_from_raw(static_cast<std::int16_t>(store_.get(slots_.quick_stop_option)));
  events.quick_stop_option = option.value_or(cia402::kEpos4DefaultQuickStopOption);
  events.quick_stop_ramp_running = std::abs(store_.get(slots_.velocity_actual)) > kVelocityReachedWindow;
  return events;
}

void EmulatedDrive::evaluate_fsa() {
  const cia402::State before = fsm_.state;
  const auto controlword = static_cast<cia402::Controlword>(store_.get(slots_.controlword));
  const cia402::Step step = fsm_.step(controlword, drive_events());
  if (step.changed()) {
    push_event({.kind = DriveEvent::Kind::cia402_state, .nmt = nmt_, .state = step.state});
    if (before == cia402::State::fault && step.state == cia402::State::switch_on_disabled) {
      store_.set(slots_.error_code, canopen::emcy_code::kNoError);
      store_.set(slots_.error_register, 0);
      const canopen::EmcyMessage emcy{config_.node, canopen::emcy_code::kNoError, 0, {}};
      const auto cob = static_cast<std::uint32_t>(store_.get(slots_.cob_id_emcy));
      if ((cob & canopen::kEmcyCobIdInvalidBit) == 0) send(canopen::encode_emcy(emcy));
      push_event({.kind = DriveEvent::Kind::fault_reset, .nmt = nmt_, .state = step.state});
    }
  }
  update_statusword();
}

Result<void, AbortCode> EmulatedDrive::on_controlword(std::uint16_t controlword) {
  const auto previous = static_cast<cia402::Controlword>(store_.get(slots_.controlword));
  // Fault reset: clear what is gone before the state machine looks for a fault still present.
  if (fsm_.state == cia402::State::fault && cia402::is_fault_reset_edge(fsm_.last_controlword, controlword)) {
    std::uint8_t remaining = 0;
    if (axis_ != nullptr) {
      axis_->clear_faults();
      const AxisFaults& f = axis_->feedback().faults;
      if (f.following_error) remaining |= bit(DriveFault::following_error);
      if (f.over_current) remaining |= bit(DriveFault::over_current);
      if (f.over_temperature) remaining |= bit(DriveFault::over_temperature);
      reported_axis_faults_ = f;
    }
    if (consumer_ && consumer_->timed_out()) remaining |= bit(DriveFault::heartbeat);
    faults_ = remaining;
  }
  // Homing on the current position: the rising edge of bit 4 in Operation enabled, mode homing.
  const bool homing_mode = store_.get(slots_.mode_display) == static_cast<std::int64_t>(cia402::Mode::homing);
  const bool start_edge = (previous & cia402::controlword::kHomingOperationStartBit) == 0 &&
                          (controlword & cia402::controlword::kHomingOperationStartBit) != 0;
  if (homing_mode && start_edge && fsm_.state == cia402::State::operation_enabled) {
    const auto method = static_cast<std::int8_t>(store_.get(slots_.homing_method));
    if (method == cia402::kHomingOnCurrentPosition || method == cia402::kHomingOnCurrentPositionLegacy) {
      home_shift_ = static_cast<std::int32_t>(store_.get(slots_.home_position) - std::int64_t{raw_position_});
      store_.set(slots_.position_actual, std::int64_t{raw_position_} + home_shift_);
      homing_done_ = true;
      homing_error_ = false;
    } else {
      homing_done_ = false;
      homing_error_ = true;
    }
  }
  store_.set(slots_.controlword, controlword);  // the state machine reads it from the OD
  evaluate_fsa();
  return {};
}

void EmulatedDrive::raise(DriveFault fault) {
  const bool was_active = fault_active(fault);
  faults_ |= bit(fault);
  if (fault == DriveFault::following_error) reported_axis_faults_.following_error = true;
  if (fault == DriveFault::over_current) reported_axis_faults_.over_current = true;
  if (fault == DriveFault::over_temperature) reported_axis_faults_.over_temperature = true;
  if (fault == DriveFault::position_sensor) reported_axis_faults_.position_sensor = true;
  if (was_active) return;
  std::uint8_t reg = canopen::kErrorRegisterGeneric;
  for (std::size_t k = 0; k < kDriveFaultCount; ++k) {
    const auto f = static_cast<DriveFault>(k);
    if (fault_active(f)) reg |= error_register_bit(f);
  }
  store_.set(slots_.error_code, emcy_code(fault));
  store_.set(slots_.error_register, reg);
  evaluate_fsa();  // transition 13 (the statusword then carries the fault reaction)
  const cia402::Statusword sw = statusword();
  canopen::EmcyMessage emcy{config_.node, emcy_code(fault), reg, {}};
  emcy.manufacturer[0] = static_cast<std::uint8_t>(sw & 0xFFu);
  emcy.manufacturer[1] = static_cast<std::uint8_t>(sw >> 8);
  const auto cob = static_cast<std::uint32_t>(store_.get(slots_.cob_id_emcy));
  if ((cob & canopen::kEmcyCobIdInvalidBit) == 0) {
    send(canopen::encode_emcy(emcy));
  }
  push_event({.kind = DriveEvent::Kind::fault, .nmt = nmt_, .state = fsm_.state, .code = emcy_code(fault)});
}

void EmulatedDrive::update_statusword() {
  namespace sw = cia402::statusword;
  cia402::Statusword other = sw::kVoltageEnabledBit | sw::kRemoteBit;
  const cia402::State state = fsm_.state;
  const auto mode = cia402::mode_from_raw(static_cast<std::int8_t>(store_.get(slots_.mode_display)))
                        .value_or(cia402::Mode::no_mode);
  if (state == cia402::State::operation_enabled) {
    switch (mode) {
      case cia402::Mode::cyclic_sync_position: {
        other |= sw::kDriveFollowsCommandBit;
        const std::int64_t error = store_.get(slots_.target_position) - store_.get(slots_.position_actual);
        if (std::abs(error) <= kTargetReachedWindow) other |= sw::kTargetReachedBit;
        break;
      }
      case cia402::Mode::cyclic_sync_velocity:
        other |= sw::kDriveFollowsCommandBit;
        if (std::abs(store_.get(slots_.target_velocity) - store_.get(slots_.velocity_actual)) <= kVelocityReachedWindow) {
          other |= sw::kTargetReachedBit;
        }
        break;
      case cia402::Mode::cyclic_sync_torque:
        other |= sw::kDriveFollowsCommandBit | sw::kTargetReachedBit;
        break;
      case cia402::Mode::homing:
        if (homing_done_) other |= sw::kHomingAttainedBit | sw::kTargetReachedBit;
        if (homing_error_) other |= sw::kHomingErrorBit;
        break;
      default:
        break;
    }
  }
  if (state == cia402::State::quick_stop_active && std::abs(store_.get(slots_.velocity_actual)) <= kVelocityReachedWindow) {
    other |= sw::kTargetReachedBit;
  }
  if (mode == cia402::Mode::cyclic_sync_position && fault_active(DriveFault::following_error)) {
    other |= sw::kFollowingErrorBit;
  }
  store_.set(slots_.statusword, fsm_.statusword(other));
}

cia402::Statusword EmulatedDrive::statusword() const {
  return static_cast<cia402::Statusword>(store_.get(slots_.statusword));
}
std::uint16_t EmulatedDrive::error_code() const { return static_cast<std::uint16_t>(store_.get(slots_.error_code)); }
std::uint8_t EmulatedDrive::error_register() const {
  return static_cast<std::uint8_t>(store_.get(slots_.error_register));
}
cia402::Mode EmulatedDrive::mode_display() const {
  return cia402::mode_from_raw(static_cast<std::int8_t>(store_.get(slots_.mode_display))).value_or(cia402::Mode::no_mode);
}

std::optional<nanoseconds> EmulatedDrive::interpolation_period() const {
  const cia402::InterpolationPeriod coded{
      static_cast<std::uint8_t>(store_.get(object::kInterpolationTimePeriodValue.address)),
      static_cast<std::int8_t>(store_.get(object::kInterpolationTimeIndex.address))};
  return cia402::decode_interpolation_period(coded);
}

}  // namespace legbench::emulator
