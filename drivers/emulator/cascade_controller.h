#pragma once
// The drive's own control loops in the cyclic synchronous modes, cascaded as the EPOS4 runs them:
//
//   csp:  position demand (607Ah, interpolated) --P--> velocity demand (+ 60B1h) --PI--> current demand
//         (+ 60B2h) --PI--> terminal voltage
//   csv:  velocity demand 60FFh + 60B1h --PI--> current demand (+ 60B2h) --PI--> voltage
//   cst:  current demand from 6071h + 60B2h (per mille of the rated torque, / k_M) --PI--> voltage
//
// The current loop adds the back-EMF k_M omega to its PI output (feed-forward; EPOS4: verify). Without
// it, enabling on a turning motor starts with the PI at 0 V, a short circuit of the winding: at the
// knee's 2.2 rad/s (7.7 V of back-EMF) -22 A for the first ticks, past the over-current trip.
//
// The position loop works on increments (its error is the following error, 60F4h, an integer), the
// velocity loop on the motor speed, the current loop on amperes; the gains are in SI at the motor shaft
// (CascadeGains). The current demand is clamped to the motor's present limit (peak, or continuous while
// derated, motor_model.h) and the velocity demand to the max. motor speed (6080h); both PI loops stop
// integrating while their output is clamped by an error of the same sign (conditional integration).
//
// Rates: the current loop ticks at LoopTiming::current_loop_hz, the position and velocity loops every
// velocity_loop_divider-th current tick, both a whole number of times per interpolation period (60C2h).
// The EPOS4 runs 25 kHz / 2.5 kHz; the defaults here, 10 kHz / 2 kHz, hold whole ticks in 1 ms and 2 ms
// periods (2.5 kHz does not divide 1 ms) at a cost the lockstep runs can carry.
//
// In csp the position demand ramps linearly over the period from the previous target to the new one
// (the demand at the period's k-th velocity tick is prev + (target - prev) k / n), so a trajectory
// sampled at the SYNC instants is followed without steps, or with second_order_interpolation along the
// parabola of the last three targets (CascadeConfig); interpolate_position = false holds the new target
// for the whole period instead. EPOS4: verify its interpolation in csp. The following error is
// checked at every velocity tick against the window 6065h for the time-out 6066h: the fault is set once
// |error| > window has held for timeout (0xFFFFFFFF switches the check off, CiA 402).
//
// Pure: no allocation, no I/O; one instance per axis.

#include <chrono>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>

#include <legbench/drivers/cia402/drive_units.h>
#include <legbench/drivers/cia402/modes.h>
#include <legbench/drivers/emulator/motor_model.h>

namespace legbench::emulator {

// --- Timing ---

struct LoopTiming {
  std::chrono::nanoseconds period{std::chrono::milliseconds{2}};  // interpolation period = SYNC period
  int current_loop_hz = 10000;
  int velocity_loop_divider = 5;  // position and velocity loops at current_loop_hz / divider
  // How often per period the axis is given a fresh joint state (the plant steps this often). It must
  // divide the velocity ticks per period; 0 = once per velocity tick, so the position and velocity loops
  // see the leg move at their own rate, as on the real drive (see drive_set_physics.h).
  int plant_steps_per_period = 0;
};

// The tick counts that LoopTiming implies.
struct TickCounts {
  int current_per_period = 0;
  int velocity_per_period = 0;
  int current_per_velocity = 0;
  int plant_steps_per_period = 0;
  int current_per_plant_step = 0;
  double period_s = 0.0;
  double current_dt_s = 0.0;
  double velocity_dt_s = 0.0;
  double plant_dt_s = 0.0;
};

// Throws std::invalid_argument naming the values and the fix when the ticks do not divide evenly.
TickCounts resolve_timing(const LoopTiming& timing);

// --- Gains ---

struct CascadeGains {
  double position_p_per_s = 0.0;       // velocity demand (rad/s) per position error (rad), at the motor
  double velocity_p_As_per_rad = 0.0;  // current demand (A) per velocity error (rad/s)
  double velocity_i_A_per_rad = 0.0;   // current demand (A) per integrated velocity error (rad)
  double current_p_V_per_A = 0.0;
  double current_i_V_per_As = 0.0;
};

// The design targets of design_gains. The defaults, tuned in tests/drivers/emulator (step response,
// sine tracking on each joint's inertia and on the leg):
struct LoopBandwidths {
  double current_radps = 2.0 * std::numbers::pi * 800.0;  // 800 Hz on the 10 kHz current loop
  double velocity_radps = 2.0 * std::numbers::pi * 100.0;  // 1/20 of the 2 kHz velocity loop's rate
  double velocity_integral_ratio = 0.25;                   // PI zero at this fraction of the velocity bandwidth
  double position_radps = 2.0 * std::numbers::pi * 20.0;   // 1/5 of the velocity bandwidth
};

// Gains for a motor driving an inertia J (at the motor: rotor + gearhead + load / N^2):
//   current loop  Kp = L w_c, Ki = R w_c (zero on the winding's pole: the loop is w_c / s);
//   velocity loop Kp = w_v J / k_M (crossover w_v on the rigid inertia), Ki = Kp r w_v;
//   position loop Kp = w_p (the velocity loop as fast as w_v >> w_p seen from outside).
CascadeGains design_gains(const MotorConfig& motor, double motor_side_inertia_kgm2,
                          const LoopBandwidths& bandwidths = {});

// --- Supervision ---

struct FollowingErrorLimits {
  std::uint32_t window_increments = 2000;  // 6065h. recalled: the EPOS4 factory default, verify
  std::uint16_t timeout_ms = 10;           // 6066h. chosen (EPOS4: verify that it has the object)
};
inline constexpr std::uint32_t kFollowingErrorCheckOff = std::numeric_limits<std::uint32_t>::max();

// --- Set-points ---

// The set-points of one interpolation period, in drive units (objects as in cia402/modes.h). Only the
// cyclic synchronous modes move the motor; any other mode (profile, homing: not modelled) demands zero
// current with the power stage on.
struct SetPoints {
  cia402::Mode mode = cia402::Mode::no_mode;
  std::int32_t target_position = 0;  // 607Ah, increments
  std::int32_t target_velocity = 0;  // 60FFh, velocity units
  std::int16_t target_torque = 0;    // 6071h, per mille of the rated torque
  std::int32_t velocity_offset = 0;  // 60B1h, velocity units
  std::int16_t torque_offset = 0;    // 60B2h, per mille of the rated torque
};

struct CascadeConfig {
  cia402::DriveUnits units;  // increments per turn, rated torque, velocity unit (make_drive_units)
  double torque_constant_Nm_per_A = 0.0;
  double max_motor_speed_radps = 0.0;  // velocity demand limit (6080h); plant::drive_speed_limit_radps
  CascadeGains gains;
  FollowingErrorLimits following_error;
  bool interpolate_position = true;
  // csp, with interpolate_position: second-order interpolation. The linear ramp's slope is constant over
  // each period and steps at every SYNC, so a motion that accelerates leaves the velocity loop a sawtooth
  // error of +-(acceleration x period / 2) at the motor, which its P gain turns into a current ripple of
  // several amperes at the knee of a natural gait (and the train's efficiency, applied by the direction
  // of each tick's torque, into a friction-like loss). Second order: the demand passes through the
  // previous and the new target with the curvature of the last two steps, p(u) = p0 + s u + b (u^2 - u) / 2
  // (u in [0, 1] over the period, s the new step, b = s - the previous step), and its slope
  // (s + b (u - 1/2)) / period goes on smoothly across the SYNC for a constant acceleration. The emulated
  // EPOS4 turns it on (AxisConfig); CiA 402 leaves the choice to the drive (60C0h). EPOS4: verify.
  bool second_order_interpolation = false;
  // csv: the velocity demand ramps linearly over the period from the previous 60FFh to the new one, as
  // the position demand does in csp (a target that steps at every SYNC leaves the velocity loop the
  // same sawtooth). Off: the new target is held for the whole period. The emulated EPOS4 turns it on
  // (AxisConfig). EPOS4: verify.
  bool interpolate_velocity = false;
  bool back_emf_feedforward = true;
  // csp: the velocity demand gets the slope of the position demand, (607Ah - previous 607Ah) / period,
  // times this factor, as the EPOS4's position controller adds its "feed-forward velocity" (30A1h:04,
  // EPOS4: verify the object) to what the position error asks for. 0 (the default here) = position
  // error and 60B1h only; then a trajectory without 60B1h is followed at a lag of speed / Kp, e.g. 0.1
  // rad at the knee's 5 rad/s. The emulated EPOS4 (drive_emulator.h) turns it on: legbench's RPDO1 has
  // no room for 60B1h. A master that sends both gets both.
  double demand_velocity_feedforward = 0.0;
};

// PI with output clamp and conditional integration (a helper of the cascade, public for its tests).
class PiController {
 public:
  // output = kp e + integral + feed_forward, clamped to +-limit.
  double update(double error, double feed_forward, double limit, double kp, double ki, double dt_s) {
    const double increment = ki * error * dt_s;
    const double unclamped = kp * error + integral_ + increment + feed_forward;
    if (unclamped > limit) {
      if (error < 0.0) integral_ += increment;
      return limit;
    }
    if (unclamped < -limit) {
      if (error > 0.0) integral_ += increment;
      return -limit;
    }
    integral_ += increment;
    return unclamped;
  }
  void reset() { integral_ = 0.0; }
  double integral() const { return integral_; }

 private:
  double integral_ = 0.0;
};

class CascadeController {
 public:
  // Throws std::invalid_argument when a gain is negative or a unit factor / limit is not positive.
  CascadeController(const CascadeConfig& config, const TickCounts& ticks);

  // Inactive (power stage off): integrators cleared; the next active period starts its position demand
  // at position_actual, so enabling does not jump. The following-error fault stays latched.
  void reset(std::int32_t position_actual);

  // At the SYNC: latch the period's set-points.
  void begin_period(const SetPoints& set_points, std::int32_t position_actual);

  // The position and velocity loops at the next velocity tick of the period: the current demand (A),
  // within +-current_limit_A. motor_speed_radps is the shaft speed (the drive's velocity observer).
  double update_motion_loops(std::int32_t position_actual, double motor_speed_radps, double current_limit_A);

  // The current loop: the terminal voltage, within +-voltage_limit_V; back_emf_V is its feed-forward.
  double update_current_loop(double current_demand_A, double current_A, double back_emf_V, double voltage_limit_V);

  // 60F4h at the end of the period: target - actual in csp (the ramp has reached the target), else 0.
  std::int32_t following_error_at_period_end(std::int32_t position_actual) const;
  std::int32_t following_error() const { return following_error_; }  // at the latest velocity tick
  bool following_error_fault() const { return following_error_fault_; }
  void clear_faults();
  // The window and time-out the drive's object dictionary holds now (6065h, 6066h, written by SDO):
  // from the next velocity tick on. An exceedance already counting keeps its count.
  void set_following_error_limits(const FollowingErrorLimits& limits);

  double position_demand_increments() const { return position_demand_; }
  double velocity_demand_radps() const { return velocity_demand_radps_; }
  double current_demand_A() const { return current_demand_A_; }
  const SetPoints& set_points() const { return set_points_; }
  const CascadeConfig& config() const { return config_; }

 private:
  void check_following_error(std::int64_t error);

  CascadeConfig config_;
  TickCounts ticks_;
  double rad_per_increment_ = 0.0;         // at the motor
  double radps_per_velocity_unit_ = 0.0;   // at the motor
  double amperes_per_permille_ = 0.0;
  std::int64_t timeout_ticks_ = 0;         // velocity ticks the window may be exceeded before the fault

  SetPoints set_points_;
  bool active_ = false;
  std::int64_t previous_target_ = 0;
  std::optional<double> previous_step_;  // csp: the last period's target step (increments), once there is one
  std::int32_t previous_target_velocity_ = 0;  // csv: the last period's 60FFh
  int velocity_tick_ = 0;
  PiController velocity_pi_;
  PiController current_pi_;
  double position_demand_ = 0.0;
  double velocity_demand_radps_ = 0.0;
  double current_demand_A_ = 0.0;
  std::int32_t following_error_ = 0;
  std::int64_t exceeded_ticks_ = -1;  // -1: within the window
  bool following_error_fault_ = false;
};

}  // namespace legbench::emulator
