#pragma once
// One emulated drive axis: motor (motor_model.h) + drive train (gear_model.h) + the drive's cascaded
// loops (cascade_controller.h) + the motor encoder. It turns the set-points of an interpolation period,
// in drive units, and the joint state of the plant into the torque on the joint, and answers with the
// actual values a real drive reports, in the same units (cia402/drive_units.h).
//
// Per interpolation period:
//   begin_period(command)         latch the set-points (the SYNC)
//   advance(joint) x plant steps  run the loops for one plant step against the joint state given (held
//                                 for the step); returns the mean joint torque to apply over the step
//   end_period(joint)             read the encoder at the new state; the actual values of the period
//
// Feedback, as the EPOS4 reports it:
//   position actual (6064h)  the encoder count: the motor angle (joint angle + backlash gap, times
//                            N c / 2 pi, plus the home offset), rounded as position_to_drive rounds (an
//                            encoder whose edges sit half a count off the zero)
//   velocity actual (606Ch)  the mean motor speed over the period (encoder angle difference / period,
//                            unquantised: the drive's velocity observer), in velocity units
//   torque actual (6077h)    k_M x the period's mean current, per mille of the rated torque
//   current actual (30D1h)   the period's mean current (sub-index 1) and the latest (sub-index 2), mA
//   following error (60F4h)  csp: target - position actual at the period's end; 0 in other modes
// The velocity loop sees the exact shaft speed (an ideal observer); the position loop the count.
//
// Disabled (power stage off): no current, no torque; the motor turns with the joint, loaded only by
// the plant's joint friction and its own inertia (the armature); back-EMF drives no current through the
// open bridge (braking through the diodes would need > 24 V of back-EMF, ~7800 rpm: neglected). The
// loops are reset so that enabling starts from the actual position. The winding cools.
//
// Faults are latched until clear_faults(): following error (csp), over-current, over-temperature. The
// axis only reports them: the reaction (CiA 402 Fault reaction active, then disable) belongs to the
// drive's state machine, which commands `enabled`. While the winding is at its limit the current is
// derated to the continuous limit (I^2 t), as the EPOS4 does.
//
// No allocation after construction.

#include <cstdint>
#include <optional>

#include <legbench/drivers/cia402/drive_units.h>
#include <legbench/drivers/cia402/modes.h>
#include <legbench/drivers/emulator/cascade_controller.h>
#include <legbench/drivers/emulator/gear_model.h>
#include <legbench/drivers/emulator/motor_model.h>
#include <legbench/plant/drive_parameters.h>

namespace legbench::emulator {

struct AxisConfig {
  cia402::DriveUnits units;
  MotorConfig motor;
  GearTrainConfig gear;
  CascadeGains gains;
  FollowingErrorLimits following_error;
  double max_motor_speed_radps = 0.0;
  bool interpolate_position = true;   // CascadeConfig::interpolate_position
  bool second_order_interpolation = true;  // CascadeConfig::second_order_interpolation (the emulated EPOS4's)
  bool interpolate_velocity = true;        // CascadeConfig::interpolate_velocity (the emulated EPOS4's)
  bool back_emf_feedforward = true;   // CascadeConfig::back_emf_feedforward
  double demand_velocity_feedforward = 0.0;  // CascadeConfig::demand_velocity_feedforward
};

// An axis for a drive from drives.yaml acting on a joint whose own inertia (the leg's, without the
// drive's) is joint_load_inertia_kgm2: units by make_drive_units, the motor by make_motor_config, the
// train by make_gear_train_config, the max. speed by plant::drive_speed_limit_radps, and gains by
// design_gains for (J_r + J_load) / N^2 at the motor. Throws std::invalid_argument naming the value.
AxisConfig make_axis_config(const plant::DriveParameters& drive, double joint_load_inertia_kgm2,
                            const LoopBandwidths& bandwidths = {}, const MotorThermalData& thermal = {});

struct AxisCommand {
  bool enabled = false;  // power stage on (CiA 402 Operation enabled)
  SetPoints set_points;
  double output_current_limit_A = 0.0;  // 3001h:02 as the object dictionary holds it; 0 = the motor config's
  // 6065h / 6066h as the object dictionary holds them; none = the axis config's (AxisConfig::following_error).
  std::optional<FollowingErrorLimits> following_error;
  // 6072h, per mille of the rated torque (6076h): the motor torque, so the current, in every mode is
  // held within it. none = no limit but the current limits.
  std::optional<std::uint16_t> max_torque_permille;
};

struct AxisFaults {
  bool following_error = false;
  bool over_current = false;
  bool over_temperature = false;
  // No valid position to read: in the emulator, the plant's state stopped being finite (the physics
  // failed, drive_set_physics.h), so the drives trip as on a broken encoder instead of the process aborting.
  bool position_sensor = false;
  bool any() const { return following_error || over_current || over_temperature || position_sensor; }
  friend bool operator==(const AxisFaults&, const AxisFaults&) = default;
};

struct AxisFeedback {
  std::int32_t position_actual = 0;          // 6064h, increments
  std::int32_t velocity_actual = 0;          // 606Ch, velocity units (mean over the period)
  std::int16_t torque_actual = 0;            // 6077h, per mille of the rated torque (mean)
  std::int32_t current_actual_mA = 0;        // 30D1h:01, mean over the period
  std::int32_t current_instant_mA = 0;       // 30D1h:02, at the period's end
  std::int32_t following_error = 0;          // 60F4h, increments
  double winding_C = 0.0;
  double housing_C = 0.0;
  bool derated = false;  // current limited to the continuous limit (I^2 t)
  AxisFaults faults;
};

// The plant's joint, as the axis sees it for one plant step.
struct JointSample {
  double q_rad = 0.0;
  double qd_radps = 0.0;
  double qdd_radps2 = 0.0;  // used by the backlash only
};

class DriveAxis {
 public:
  // Throws std::invalid_argument (from the parts) when the configuration or timing is unusable.
  DriveAxis(const AxisConfig& config, const LoopTiming& timing);

  // Disabled, no current, winding at ambient, no faults, the play closed on side `backlash_side`
  // (+1/-1; 0 = the rotor in the middle of the play); the encoder reads the joint.
  void reset(const JointSample& joint, int backlash_side = 0);

  void begin_period(const AxisCommand& command);
  // One plant step: TickCounts::current_per_plant_step current-loop ticks. Returns the mean joint torque.
  double advance(const JointSample& joint);
  const AxisFeedback& end_period(const JointSample& joint);

  void clear_faults();

  // Fault injection through the physics (drive_emulator.h, fault_spec.h):
  //   inject_winding_heat   heat put into the winding at once: the over-temperature check of the next
  //                         plant step trips on it, and the winding cools as it would;
  //   inject_bridge_fault   for the next `current_ticks` current-loop ticks with the power stage on, the
  //                         bridge applies the full supply voltage whatever the current loop asks (a
  //                         failed gate driver): the current rises through the over-current trip.
  void inject_winding_heat(double energy_J) { motor_.add_winding_heat(energy_J); }
  void inject_bridge_fault(int current_ticks) { bridge_fault_ticks_ = current_ticks > 0 ? current_ticks : 0; }
  bool bridge_fault_pending() const { return bridge_fault_ticks_ > 0; }

  const AxisFeedback& feedback() const { return feedback_; }
  const AxisConfig& config() const { return config_; }
  const TickCounts& ticks() const { return ticks_; }
  const MotorModel& motor() const { return motor_; }
  const CascadeController& controller() const { return controller_; }
  const Backlash& backlash() const { return backlash_; }
  // The encoder count of a joint angle (with the present backlash gap).
  std::int32_t encoder_count(double joint_angle_rad) const;
  double motor_speed_radps(double joint_speed_radps) const {
    return config_.gear.ratio * (joint_speed_radps + backlash_.gap_rate_radps());
  }

 private:
  // The current the loops may ask for: the motor's limit (3001h:02, I^2 t derating), within 6072h.
  double current_limit_A() const;
  AxisConfig config_;
  TickCounts ticks_;
  MotorModel motor_;
  CascadeController controller_;
  Backlash backlash_;
  AxisCommand command_;
  AxisFeedback feedback_;
  int tick_in_period_ = 0;
  double period_start_angle_rad_ = 0.0;  // joint + gap at the period's start
  double current_sum_A_ = 0.0;
  bool over_temperature_ = false;
  int bridge_fault_ticks_ = 0;
};

}  // namespace legbench::emulator
