#include <legbench/drivers/master/drive_control.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <legbench/drivers/cia402/objects.h>

namespace legbench::master {

using cia402::Mode;
using cia402::State;
namespace object = cia402::object;

namespace {

std::size_t required(std::optional<std::size_t> index, const char* pdo, const char* what, NodeId node) {
  if (!index) {
    throw std::invalid_argument("Cia402Drive: node " + std::to_string(node.value()) + ": " + pdo + " does not map " +
                                what);
  }
  return *index;
}

std::string_view state_name(std::optional<State> state) {
  return state ? cia402::to_string(*state) : std::string_view("unknown");
}

}  // namespace

Cia402Drive::Cia402Drive(CanopenMaster& master, NodeId node, DriveConfig config)
    : master_(master), node_(node), config_(config), units_(config.units) {
  if (!master.has_node(node)) {
    throw std::invalid_argument("Cia402Drive: node " + std::to_string(node.value()) + " is not one of the master's");
  }
  const CyclicPdoSet& pdos = master.pdos(node);
  rpdo_position_ = find_entry(pdos.rpdo1, object::kTargetPosition.address);
  rpdo_velocity_ = find_entry(pdos.rpdo1, object::kTargetVelocity.address);
  rpdo_torque_ = find_entry(pdos.rpdo1, object::kTargetTorque.address);
  rpdo_torque_offset_ = find_entry(pdos.rpdo1, object::kTorqueOffset.address);
  rpdo_max_torque_ = find_entry(pdos.rpdo1, object::kMaxTorque.address);
  rpdo_controlword_ = required(find_entry(pdos.rpdo1, object::kControlword.address), "RPDO1", "6040h controlword", node);
  switch (config.mode) {
    case Mode::cyclic_sync_position: required(rpdo_position_, "RPDO1", "607Ah target position (csp)", node); break;
    case Mode::cyclic_sync_velocity: required(rpdo_velocity_, "RPDO1", "60FFh target velocity (csv)", node); break;
    case Mode::cyclic_sync_torque: required(rpdo_torque_, "RPDO1", "6071h target torque (cst)", node); break;
    default:
      throw std::invalid_argument("Cia402Drive: node " + std::to_string(node.value()) +
                                  ": the cyclic mode must be csp, csv or cst");
  }
  tpdo_position_ = required(find_entry(pdos.tpdo1, object::kPositionActualValue.address), "TPDO1",
                            "6064h position actual value", node);
  tpdo_statusword_ = required(find_entry(pdos.tpdo1, object::kStatusword.address), "TPDO1", "6041h statusword", node);
  tpdo_torque_ = find_entry(pdos.tpdo1, object::kTorqueActualValue.address);
  tpdo2_velocity_ = find_entry(pdos.tpdo2, object::kVelocityActualValue.address);
  tpdo2_current_ = find_entry(pdos.tpdo2, cia402::epos4::kCurrentActualValue.address);
  // The torque limit that travels in RPDO1 (cst): the configured one, else no limit of ours.
  if (rpdo_max_torque_) {
    write_rpdo(rpdo_max_torque_, config.max_torque_Nm > 0.0
                                     ? cia402::torque_limit_to_drive(units_, config.max_torque_Nm).value
                                     : std::numeric_limits<std::uint16_t>::max());
  }
  write_rpdo(rpdo_controlword_, cia402::controlword::kDisableVoltage);
}

void Cia402Drive::write_rpdo(std::optional<std::size_t> index, std::int64_t value) {
  if (!index) return;
  const auto values = master_.rpdo1_values(node_);
  if (*index < values.size()) values[*index] = value;
}

std::int32_t Cia402Drive::target_position_raw() const {
  if (!rpdo_position_) return 0;
  return static_cast<std::int32_t>(master_.rpdo1_values(node_)[*rpdo_position_]);
}

bool Cia402Drive::following_error() const {
  return config_.mode == Mode::cyclic_sync_position && (statusword_ & cia402::statusword::kFollowingErrorBit) != 0;
}

// ---- configuration ---------------------------------------------------------------------------

void Cia402Drive::check_mode(Mode expected, std::uint32_t batch, bool finish_configuration) {
  master_.sdo_read(node_, object::kModesOfOperationDisplay.address,
                   [this, expected, finish_configuration](const SdoResult& result) {
                     if (!result.ok) return;
                     const auto shown = canopen::read_le<std::int8_t>(result.data);
                     const bool ok = shown && *shown == static_cast<std::int8_t>(expected);
                     if (!ok) {
                       const std::string_view want = cia402::to_string(expected);
                       master_.report(EventKind::mode_mismatch, node_.value(),
                                      static_cast<std::uint32_t>(shown.value_or(0)),
                                      "6061h shows mode %d, not %.*s (%d) as written to 6060h",
                                      static_cast<int>(shown.value_or(0)), static_cast<int>(want.size()), want.data(),
                                      static_cast<int>(expected));
                     }
                     if (finish_configuration) {
                       configured_ = ok;
                       configuration_failed_ = !ok;
                     } else {
                       homing_mode_ok_ = ok;
                     }
                   },
                   batch);
}

void Cia402Drive::set_writes(const DriveConfig& config) {
  if (config.mode != config_.mode || !(config.units == config_.units) || config.absolute_encoder != config_.absolute_encoder) {
    throw std::invalid_argument("Cia402Drive::set_writes: node " + std::to_string(node_.value()) +
                                ": the mode, units and encoder are the constructor's");
  }
  config_ = config;
}

void Cia402Drive::configure() {
  configured_ = configuration_failed_ = false;
  const std::uint32_t batch = master_.new_batch();
  const auto write = [&](const cia402::ObjectEntry& entry, auto value) {
    master_.sdo_write_value(node_, entry.address, value, {}, batch);
  };
  write(object::kModesOfOperation, static_cast<std::int8_t>(config_.mode));
  if (!config_.write_interpolation_period) {
    // the drive lacks 60C2h (its profile's optional object): its own period setting stays
  } else if (const auto period = cia402::encode_interpolation_period(master_.config().sync_period)) {
    write(object::kInterpolationTimePeriodValue, period->value);
    write(object::kInterpolationTimeIndex, period->index);
  } else {
    master_.report(EventKind::configuration_failed, node_.value(), 0,
                   "the SYNC period cannot be coded in 60C2h; interpolation period not written");
  }
  if (config_.following_error_window_rad > 0.0) {
    write(object::kFollowingErrorWindow, cia402::position_span_to_drive(units_, config_.following_error_window_rad).value);
  }
  if (config_.max_torque_Nm > 0.0) {
    write(object::kMaxTorque, cia402::torque_limit_to_drive(units_, config_.max_torque_Nm).value);
  }
  if (config_.max_speed_radps > 0.0) {
    write(object::kMaxMotorSpeed, cia402::velocity_limit_to_drive(units_, config_.max_speed_radps).value);
  }
  if (config_.output_current_limit_A > 0.0) {
    write(cia402::epos4::kMotorOutputCurrentLimit,
          static_cast<std::uint32_t>(std::lround(config_.output_current_limit_A * 1000.0)));
  }
  if (config_.write_quick_stop_option) write(object::kQuickStopOptionCode, static_cast<std::int16_t>(config_.quick_stop));
  check_mode(config_.mode, batch, true);
  master_.sdo_barrier(node_, [this](const SdoResult& result) {
    if (!result.ok) {
      configured_ = false;
      configuration_failed_ = true;
    }
    if (configured_) {
      const std::string_view mode = cia402::to_string(config_.mode);
      master_.report(EventKind::drive_configured, node_.value(), static_cast<std::uint32_t>(config_.mode),
                     "drive configured, mode %.*s", static_cast<int>(mode.size()), mode.data());
    } else {
      master_.report(EventKind::configuration_failed, node_.value(), 0, "drive profile configuration failed");
    }
  }, batch);
}

// ---- the cycle -------------------------------------------------------------------------------

void Cia402Drive::update() {
  namespace cw = cia402::controlword;
  const std::optional<State> previous_state = state_;
  // The controlword sent with the last SYNC (this one's is made below): did it hold the drive enabled?
  const bool held_enabled = target_ == cia402::TargetState::operation_enabled &&
                            (controlword_ & cw::kCommandMask) == cw::kEnableOperation;
  if (has_actual_values()) {
    const auto tpdo1 = master_.tpdo1_values(node_);
    position_raw_ = static_cast<std::int32_t>(tpdo1[tpdo_position_]);
    statusword_ = static_cast<cia402::Statusword>(tpdo1[tpdo_statusword_]);
    if (tpdo_torque_) torque_raw_ = static_cast<std::int16_t>(tpdo1[*tpdo_torque_]);
    const auto tpdo2 = master_.tpdo2_values(node_);
    if (tpdo2_velocity_) velocity_raw_ = static_cast<std::int32_t>(tpdo2[*tpdo2_velocity_]);
    if (tpdo2_current_) current_raw_mA_ = static_cast<std::int32_t>(tpdo2[*tpdo2_current_]);
    state_ = cia402::decode_state(statusword_);
  }
  if (state_ != previous_state) {
    const std::string_view from = state_name(previous_state);
    const std::string_view to = state_name(state_);
    master_.report(EventKind::drive_state, node_.value(), state_ ? static_cast<std::uint32_t>(*state_) : 0xFF,
                   "CiA 402 %.*s -> %.*s", static_cast<int>(from.size()), from.data(), static_cast<int>(to.size()),
                   to.data());
    if (state_ == State::fault_reaction_active || (state_ == State::fault && previous_state != State::fault_reaction_active)) {
      const auto& emcy = master_.status(node_).last_emcy;
      const std::uint16_t code = emcy ? emcy->error_code : 0;
      const std::string_view name = canopen::emcy_code_name(code);
      master_.report(EventKind::drive_fault, node_.value(), code, "drive fault, last EMCY 0x%04X %.*s",
                     static_cast<unsigned>(code), static_cast<int>(name.size()), name.data());
    }
    if (previous_state == State::fault && state_ != State::fault) fault_reset_requested_ = false;
    if (previous_state == State::operation_enabled && held_enabled && state_ != State::fault_reaction_active &&
        state_ != State::fault) {
      master_.report(EventKind::drive_left_enabled, node_.value(), state_ ? static_cast<std::uint32_t>(*state_) : 0xFF,
                     "CiA 402 drive left Operation enabled (now %.*s) without the master asking", static_cast<int>(to.size()),
                     to.data());
    }
  }

  step_homing();

  // The controlword of the last cycle is the one sent with the last SYNC: update() may run more than
  // once between SYNCs without turning a fault reset edge into none.
  if (master_.syncs_sent() != update_sync_) {
    update_sync_ = master_.syncs_sent();
    previous_controlword_ = controlword_;
  }
  cia402::Controlword next = cw::kDisableVoltage;
  if (voltage_off_) {
    next = cw::kDisableVoltage;
  } else if (state_) {
    const bool fault = *state_ == State::fault;
    if (fault && !fault_reset_requested_) {
      next = cw::kDisableVoltage;  // hold in Fault, bit 7 low: ready for a reset edge when asked
    } else if (homing_ == HomingPhase::starting && *state_ == State::operation_enabled) {
      // One cycle of enable operation with bit 4 low, then bit 4 high: the rising edge starts homing.
      if (previous_controlword_ == cw::kEnableOperation) {
        next = cia402::kStartHoming;
        homing_ = HomingPhase::running;
      } else {
        next = cw::kEnableOperation;
      }
    } else if (homing_ == HomingPhase::running && *state_ == State::operation_enabled) {
      next = cia402::kStartHoming;  // keep bit 4 high while homing runs
    } else {
      next = cia402::command_toward(*state_, target_, previous_controlword_);
    }
  }
  controlword_ = next;
  write_rpdo(rpdo_controlword_, controlword_);

  // Until the drive follows set-points, the set-point is where it stands: nothing jumps at enabling.
  if (!enabled() || homing_active()) {
    write_rpdo(rpdo_position_, position_raw_);
    write_rpdo(rpdo_velocity_, 0);
    write_rpdo(rpdo_torque_, 0);
    write_rpdo(rpdo_torque_offset_, 0);
  }
}

template <class T>
bool Cia402Drive::write_target_and_offset(std::optional<std::size_t> target_index, const cia402::Converted<T>& target,
                                          double torque_feedforward_Nm) {
  bool in_range = true;
  if (target_index) {
    in_range = target.ok();
    write_rpdo(target_index, target.value);
  }
  if (rpdo_torque_offset_) {
    const auto torque = cia402::torque_to_drive(units_, torque_feedforward_Nm);
    in_range = in_range && torque.ok();
    write_rpdo(rpdo_torque_offset_, torque.value);
  }
  if (!in_range) ++saturated_;
  return in_range;
}

bool Cia402Drive::set_position(double joint_angle_rad, double torque_feedforward_Nm) {
  if (!enabled() || homing_active()) return true;  // held at the actual position
  return write_target_and_offset(rpdo_position_, cia402::position_to_drive(units_, joint_angle_rad), torque_feedforward_Nm);
}

bool Cia402Drive::set_velocity(double joint_velocity_radps, double torque_feedforward_Nm) {
  if (!enabled() || homing_active()) return true;
  return write_target_and_offset(rpdo_velocity_, cia402::velocity_to_drive(units_, joint_velocity_radps),
                                 torque_feedforward_Nm);
}

bool Cia402Drive::set_torque(double joint_torque_Nm) {
  if (!enabled() || homing_active()) return true;
  const auto torque = cia402::torque_to_drive(units_, joint_torque_Nm);
  write_rpdo(rpdo_torque_, torque.value);
  if (!torque.ok()) ++saturated_;
  return torque.ok();
}

// ---- homing ----------------------------------------------------------------------------------

bool Cia402Drive::home_here(double joint_angle_rad) {
  if (!has_actual_values()) return false;
  const auto homed = cia402::homed(units_, position_raw_, joint_angle_rad);
  if (!homed.ok()) return false;
  units_ = homed.value;
  homed_here_ = true;
  return true;
}

void Cia402Drive::home_by_method_37(double joint_angle_rad) {
  const auto home = cia402::home_position_for(units_, joint_angle_rad);
  home_position_ = home.value;
  homing_mode_ok_ = homing_sdo_done_ = homing_sdo_failed_ = false;
  homing_ = HomingPhase::configuring;
  const std::uint32_t batch = master_.new_batch();
  master_.sdo_write_value(node_, cia402::epos4::kHomePosition.address, home_position_, {}, batch);
  master_.sdo_write_value(node_, object::kHomingMethod.address, cia402::kHomingOnCurrentPosition, {}, batch);
  master_.sdo_write_value(node_, object::kModesOfOperation.address, static_cast<std::int8_t>(Mode::homing), {}, batch);
  check_mode(Mode::homing, batch, false);
  master_.sdo_barrier(node_, [this](const SdoResult& result) {
    homing_sdo_done_ = true;
    homing_sdo_failed_ = !result.ok;
  }, batch);
}

void Cia402Drive::step_homing() {
  switch (homing_) {
    case HomingPhase::idle:
    case HomingPhase::done:
    case HomingPhase::failed:
      return;
    case HomingPhase::configuring:
      if (!homing_sdo_done_) return;
      if (homing_sdo_failed_ || !homing_mode_ok_) {
        homing_ = HomingPhase::failed;
        master_.report(EventKind::homing_failed, node_.value(), 0, "homing: the drive refused the homing set-up");
        return;
      }
      target_ = cia402::TargetState::operation_enabled;
      homing_ = HomingPhase::enabling;
      return;
    case HomingPhase::enabling:
      if (enabled()) homing_ = HomingPhase::starting;
      return;
    case HomingPhase::starting:
      return;  // the edge is made in update()
    case HomingPhase::running: {
      const cia402::HomingStatus status = cia402::decode_homing_status(statusword_);
      if (status == cia402::HomingStatus::completed) {
        homing_sdo_done_ = homing_sdo_failed_ = false;
        homing_ = HomingPhase::restoring;
        const std::uint32_t batch = master_.new_batch();
        master_.sdo_write_value(node_, object::kModesOfOperation.address, static_cast<std::int8_t>(config_.mode), {},
                                batch);
        check_mode(config_.mode, batch, false);
        master_.sdo_barrier(node_, [this](const SdoResult& result) {
          homing_sdo_done_ = true;
          homing_sdo_failed_ = !result.ok;
        }, batch);
      } else if (status == cia402::HomingStatus::error_velocity_not_zero ||
                 status == cia402::HomingStatus::error_velocity_zero || in_fault()) {
        homing_ = HomingPhase::failed;
        master_.report(EventKind::homing_failed, node_.value(), statusword_, "homing error, statusword 0x%04X",
                       static_cast<unsigned>(statusword_));
      }
      return;
    }
    case HomingPhase::restoring:
      if (!homing_sdo_done_) return;
      if (homing_sdo_failed_ || !homing_mode_ok_) {
        homing_ = HomingPhase::failed;
        master_.report(EventKind::homing_failed, node_.value(), 0, "homing: the mode was not restored");
        return;
      }
      homing_ = HomingPhase::done;
      master_.report(EventKind::homing_done, node_.value(), static_cast<std::uint32_t>(home_position_),
                     "homed by method 37: position actual value %d at the home position",
                     static_cast<int>(home_position_));
      return;
  }
}

}  // namespace legbench::master
