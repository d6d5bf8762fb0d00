#pragma once
// Cia402Drive: one CiA 402 drive run through the CanopenMaster's cyclic PDOs and SDO queue. The loop
// owns one per joint and, each period:
//     drive.update();                  // TPDO1/TPDO2 -> state, actual values; the next controlword
//     drive.set_position(q, tau_ff);   // set-points in SI, converted by cia402::DriveUnits into RPDO1
//     master.cycle();                  // (or lockstep_cycle)
//
//   enable()       walks the drive to Operation enabled with cia402::command_toward, one state per
//                  cycle. Until it is there the position set-point IS the actual position (and the
//                  velocity / torque set-points zero), so nothing jumps when the power stage comes on.
//   disable()      walks it down (5, 6, 7: the motor is stopped before the power stage goes off).
//   quick_stop()   quick stop (transition 11; 605Ah says how the drive stops).
//   reset_fault()  a fault is NOT reset on its own: this sends the rising edges of bit 7 (0x80, 0x00,
//                  ...) until the drive leaves Fault, then the walk toward the target goes on.
//   configure()    SDO: 6060h mode, 60C2h from the master's SYNC period, 6065h following-error
//                  window, 6072h max torque, 6080h max motor speed, 605Ah quick stop option, then
//                  6061h read back and compared (mode_mismatch event otherwise).
//   homing         (a) home_here(angle): offset in the master only (cia402::homed) — no SDO;
//                  (b) home_by_method_37(angle): 30B0h := home_position_for(angle), 6098h := 37,
//                  6060h := homing, check 6061h, enable, rising edge of bit 4, wait for "homing
//                  completed" in the statusword, then 6060h := the configured mode again.
//   modes          csp: 607Ah + 60B2h torque feed-forward; csv: 60FFh (+ 60B2h); cst: 6071h (+ 60B2h,
//                  6072h). The RPDO1 mapping must be the mode's (cyclic_pdos_for(mode) in the
//                  master's NodeConfig); the constructor checks that the mode's target is mapped.
// Drive faults (Fault reaction active / Fault) are reported as drive_fault events with the node's last
// EMCY code; state changes as drive_state events; a drive that leaves Operation enabled while the last
// controlword sent held it there (not for a fault: that is drive_fault) as drive_left_enabled: someone
// else told it to (another master), or it stopped on its own. update() and the set-point calls allocate nothing.
// The drive must outlive the SDO transfers it queued (their callbacks point at it).

#include <cstdint>
#include <optional>

#include <legbench/drivers/cia402/drive_units.h>
#include <legbench/drivers/cia402/homing.h>
#include <legbench/drivers/cia402/modes.h>
#include <legbench/drivers/cia402/state_machine.h>
#include <legbench/drivers/master/canopen_master.h>

namespace legbench::master {

struct DriveConfig {
  cia402::DriveUnits units{};
  cia402::Mode mode = cia402::Mode::cyclic_sync_position;
  double following_error_window_rad = 0.05;  // 6065h; 0 = not written
  double max_torque_Nm = 0.0;                // joint side, 6072h (and RPDO1 in cst); 0 = not written
  double max_speed_radps = 0.0;              // joint side, 6080h; 0 = not written
  double output_current_limit_A = 0.0;       // EPOS4 3001h:02 (mA on the bus); 0 = not written
  cia402::QuickStopOption quick_stop = cia402::kEpos4DefaultQuickStopOption;  // 605Ah
  bool write_quick_stop_option = true;       // false: a drive without 605Ah keeps its own reaction
  bool write_interpolation_period = true;    // false: a drive without 60C2h keeps its own
  // The encoder keeps its count through power-off and units.home_offset_increments is the bench's
  // stored offset: the position is a joint angle from the first TPDO1 on, no homing.
  bool absolute_encoder = false;
};

enum class HomingPhase : std::uint8_t {
  idle,
  configuring,  // SDO 30B0h, 6098h, 6060h, 6061h
  enabling,     // walking to Operation enabled in homing mode
  starting,     // bit 4 low for one cycle, then high (the rising edge starts homing)
  running,      // waiting for "homing completed"
  restoring,    // SDO 6060h back to the configured mode
  done,
  failed,
};

class Cia402Drive {
 public:
  // std::invalid_argument when the node is not the master's or its RPDO1 lacks the mode's target or
  // the controlword, or TPDO1 lacks the position or statusword.
  Cia402Drive(CanopenMaster& master, NodeId node, DriveConfig config);

  void configure();
  // What configure() writes, changed before it runs (a feature the drive lacks turned off); the mode,
  // the units and the encoder must stay the constructor's: the PDO indices were found for them.
  void set_writes(const DriveConfig& config);
  bool configured() const { return configured_; }
  bool configuration_failed() const { return configuration_failed_; }

  void update();

  void enable() {
    target_ = cia402::TargetState::operation_enabled;
    voltage_off_ = false;
  }
  void disable() { target_ = cia402::TargetState::switch_on_disabled; }
  void quick_stop() { target_ = cia402::TargetState::quick_stop; }
  // Disable voltage (0x0000) from now on, whatever state the drive was last heard in: transition 7, 9,
  // 10 or 12, the power stage opens at once. The safe stop's second step. disable() instead walks down
  // from the state last reported, which for a drive that fell silent in Operation enabled would be
  // Disable operation (0x0007) for ever, leaving a drive that still listens powered.
  void disable_voltage() {
    target_ = cia402::TargetState::switch_on_disabled;
    voltage_off_ = true;
  }
  void reset_fault() { fault_reset_requested_ = true; }
  cia402::TargetState target() const { return target_; }
  bool enabled() const { return state_ == cia402::State::operation_enabled; }
  bool in_fault() const {
    return state_ == cia402::State::fault || state_ == cia402::State::fault_reaction_active;
  }

  // Set-points in SI; false when the value saturated the drive's integer (sent clamped).
  bool set_position(double joint_angle_rad, double torque_feedforward_Nm = 0.0);
  bool set_velocity(double joint_velocity_radps, double torque_feedforward_Nm = 0.0);
  bool set_torque(double joint_torque_Nm);
  std::uint64_t saturated_set_points() const { return saturated_; }

  // Homing (a): the joint stands at `joint_angle_rad` now. False before the first TPDO1 or when the
  // offset does not fit.
  bool home_here(double joint_angle_rad);
  // Homing (b), method 37 in the drive. Runs through update(); watch homing_phase().
  void home_by_method_37(double joint_angle_rad);
  HomingPhase homing_phase() const { return homing_; }
  // The position means a joint angle: homed here or by method 37. Before, it is a raw count of an
  // encoder that may not have been power-cycled at the home pose.
  bool position_homed() const {
    return homed_here_ || homing_ == HomingPhase::done || (config_.absolute_encoder && has_actual_values());
  }
  bool homing_active() const {
    return homing_ != HomingPhase::idle && homing_ != HomingPhase::done && homing_ != HomingPhase::failed;
  }

  // ---- actual values --------------------------------------------------------------------------
  bool has_actual_values() const { return master_.status(node_).tpdo1_received > 0; }
  std::optional<cia402::State> state() const { return state_; }
  cia402::Statusword statusword() const { return statusword_; }
  cia402::Controlword controlword() const { return controlword_; }
  bool following_error() const;  // statusword bit 13 in csp
  std::int32_t position_raw() const { return position_raw_; }    // increments
  std::int16_t torque_raw() const { return torque_raw_; }        // per mille
  std::int32_t velocity_raw() const { return velocity_raw_; }    // velocity units
  std::int32_t current_raw_mA() const { return current_raw_mA_; }
  double position_rad() const { return cia402::position_from_drive(units_, position_raw_); }
  double torque_Nm() const { return cia402::torque_from_drive(units_, torque_raw_); }
  double velocity_radps() const { return cia402::velocity_from_drive(units_, velocity_raw_); }
  double current_A() const { return cia402::current_from_drive(current_raw_mA_); }
  std::int32_t target_position_raw() const;

  NodeId node() const { return node_; }
  const cia402::DriveUnits& units() const { return units_; }
  const DriveConfig& config() const { return config_; }

 private:
  void write_rpdo(std::optional<std::size_t> index, std::int64_t value);
  // The mode's target (when mapped) and the torque offset; false (and counted) when either saturated.
  template <class T>
  bool write_target_and_offset(std::optional<std::size_t> target_index, const cia402::Converted<T>& target,
                               double torque_feedforward_Nm);
  void step_homing();
  void check_mode(cia402::Mode expected, std::uint32_t batch, bool finish_configuration);

  CanopenMaster& master_;
  NodeId node_;
  DriveConfig config_;
  cia402::DriveUnits units_;
  // Positions in the PDO mappings.
  std::optional<std::size_t> rpdo_position_, rpdo_velocity_, rpdo_torque_, rpdo_torque_offset_, rpdo_max_torque_;
  std::size_t rpdo_controlword_ = 0;
  std::size_t tpdo_position_ = 0, tpdo_statusword_ = 0;
  std::optional<std::size_t> tpdo_torque_, tpdo2_velocity_, tpdo2_current_;

  cia402::TargetState target_ = cia402::TargetState::switch_on_disabled;
  std::optional<cia402::State> state_{};
  cia402::Statusword statusword_ = 0;
  cia402::Controlword controlword_ = 0;           // computed by the last update()
  cia402::Controlword previous_controlword_ = 0;  // sent with the last SYNC
  std::uint64_t update_sync_ = 0;
  bool fault_reset_requested_ = false;
  bool voltage_off_ = false;  // disable_voltage(): 0x0000 whatever the state
  bool configured_ = false;
  bool configuration_failed_ = false;
  std::int32_t position_raw_ = 0;
  std::int16_t torque_raw_ = 0;
  std::int32_t velocity_raw_ = 0;
  std::int32_t current_raw_mA_ = 0;
  std::uint64_t saturated_ = 0;

  HomingPhase homing_ = HomingPhase::idle;
  std::int32_t home_position_ = 0;
  bool homed_here_ = false;
  bool homing_mode_ok_ = false;
  bool homing_sdo_done_ = false;
  bool homing_sdo_failed_ = false;
};

}  // namespace legbench::master
