#include <legbench/drivers/emulator/cascade_controller.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace legbench::emulator {

namespace {

constexpr std::int64_t kNanosecondsPerSecond = 1'000'000'000;

[[noreturn]] void throw_timing(const std::string& message) {
  throw std::invalid_argument("emulator loop timing: " + message);
}

void require_positive(const char* field, double value) {
  if (std::isfinite(value) && value > 0.0) return;
  std::ostringstream message;
  message << "cascade controller: " << field << " must be a positive number (got " << value << ")";
  throw std::invalid_argument(message.str());
}

void require_non_negative(const char* field, double value) {
  if (std::isfinite(value) && value >= 0.0) return;
  std::ostringstream message;
  message << "cascade controller: gain " << field << " must be zero or positive (got " << value << ")";
  throw std::invalid_argument(message.str());
}

std::int32_t saturate_to_int32(std::int64_t value) {
  return static_cast<std::int32_t>(std::clamp<std::int64_t>(value, std::numeric_limits<std::int32_t>::min(),
                                                            std::numeric_limits<std::int32_t>::max()));
}

}  // namespace

TickCounts resolve_timing(const LoopTiming& timing) {
  const std::int64_t period_ns = timing.period.count();
  std::ostringstream message;
  if (period_ns <= 0) {
    message << "the interpolation period must be positive (got " << period_ns << " ns)";
    throw_timing(message.str());
  }
  if (timing.current_loop_hz <= 0 || timing.velocity_loop_divider <= 0 || timing.plant_steps_per_period < 0) {
    message << "current_loop_hz (" << timing.current_loop_hz << ") and velocity_loop_divider ("
            << timing.velocity_loop_divider << ") must be positive, plant_steps_per_period ("
            << timing.plant_steps_per_period << ") zero or positive";
    throw_timing(message.str());
  }
  const std::int64_t cycles = period_ns * timing.current_loop_hz;  // < 2^63 for any sane period and rate
  if (cycles % kNanosecondsPerSecond != 0) {
    message << "the interpolation period " << period_ns << " ns is not a whole number of current-loop ticks at "
            << timing.current_loop_hz << " Hz; use a multiple of " << kNanosecondsPerSecond / timing.current_loop_hz
            << " ns or another current_loop_hz";
    throw_timing(message.str());
  }
  TickCounts t;
  t.current_per_period = static_cast<int>(cycles / kNanosecondsPerSecond);
  t.current_per_velocity = timing.velocity_loop_divider;
  if (t.current_per_period % t.current_per_velocity != 0) {
    message << "the interpolation period " << period_ns << " ns holds " << t.current_per_period
            << " current-loop ticks at " << timing.current_loop_hz
            << " Hz, not a multiple of velocity_loop_divider " << t.current_per_velocity
            << " (the position and velocity loops need whole ticks per period); use a period that is a multiple of "
            << static_cast<std::int64_t>(t.current_per_velocity) * kNanosecondsPerSecond / timing.current_loop_hz
            << " ns, or another divider";
    throw_timing(message.str());
  }
  t.velocity_per_period = t.current_per_period / t.current_per_velocity;
  t.plant_steps_per_period = timing.plant_steps_per_period == 0 ? t.velocity_per_period : timing.plant_steps_per_period;
  if (t.velocity_per_period % t.plant_steps_per_period != 0) {
    message << "plant_steps_per_period " << t.plant_steps_per_period << " does not divide the "
            << t.velocity_per_period << " velocity-loop ticks of the period; use a divisor of it (or 0 for one plant "
            << "step per velocity tick)";
    throw_timing(message.str());
  }
  t.current_per_plant_step = t.current_per_period / t.plant_steps_per_period;
  t.period_s = static_cast<double>(period_ns) / static_cast<double>(kNanosecondsPerSecond);
  t.current_dt_s = t.period_s / t.current_per_period;
  t.velocity_dt_s = t.period_s / t.velocity_per_period;
  t.plant_dt_s = t.period_s / t.plant_steps_per_period;
  return t;
}

CascadeGains design_gains(const MotorConfig& motor, double motor_side_inertia_kgm2, const LoopBandwidths& b) {
  require_positive("motor-side inertia (kg m^2)", motor_side_inertia_kgm2);
  require_positive("torque_constant_Nm_per_A", motor.torque_constant_Nm_per_A);
  CascadeGains g;
  g.current_p_V_per_A = motor.inductance_H * b.current_radps;
  g.current_i_V_per_As = motor.resistance_ohm * b.current_radps;
  g.velocity_p_As_per_rad = b.velocity_radps * motor_side_inertia_kgm2 / motor.torque_constant_Nm_per_A;
  g.velocity_i_A_per_rad = g.velocity_p_As_per_rad * b.velocity_integral_ratio * b.velocity_radps;
  g.position_p_per_s = b.position_radps;
  return g;
}

CascadeController::CascadeController(const CascadeConfig& config, const TickCounts& ticks)
    : config_(config), ticks_(ticks) {
  require_positive("units.increments_per_motor_turn", config.units.increments_per_motor_turn);
  require_positive("units.rated_torque_Nm", config.units.rated_torque_Nm);
  require_positive("units.velocity_unit_rpm", config.units.velocity_unit_rpm);
  require_positive("torque_constant_Nm_per_A", config.torque_constant_Nm_per_A);
  require_positive("max_motor_speed_radps", config.max_motor_speed_radps);
  require_positive("ticks.velocity_dt_s", ticks.velocity_dt_s);
  require_positive("ticks.current_dt_s", ticks.current_dt_s);
  require_non_negative("position_p_per_s", config.gains.position_p_per_s);
  require_non_negative("velocity_p_As_per_rad", config.gains.velocity_p_As_per_rad);
  require_non_negative("velocity_i_A_per_rad", config.gains.velocity_i_A_per_rad);
  require_non_negative("current_p_V_per_A", config.gains.current_p_V_per_A);
  require_non_negative("current_i_V_per_As", config.gains.current_i_V_per_As);
  rad_per_increment_ = cia402::kTwoPi / config.units.increments_per_motor_turn;
  radps_per_velocity_unit_ = config.units.velocity_unit_rpm * cia402::kTwoPi / cia402::kSecondsPerMinute;
  amperes_per_permille_ = config.units.rated_torque_Nm / cia402::kPerMille / config.torque_constant_Nm_per_A;
  set_following_error_limits(config.following_error);
}

void CascadeController::set_following_error_limits(const FollowingErrorLimits& limits) {
  config_.following_error = limits;
  // The fault comes at the first tick at which the window has been exceeded for >= the time-out.
  const double timeout_s = limits.timeout_ms * 1e-3;
  timeout_ticks_ = static_cast<std::int64_t>(std::ceil(timeout_s / ticks_.velocity_dt_s - 1e-9));
}

void CascadeController::reset(std::int32_t position_actual) {
  active_ = false;
  previous_target_ = position_actual;
  position_demand_ = position_actual;
  velocity_tick_ = 0;
  velocity_pi_.reset();
  current_pi_.reset();
  velocity_demand_radps_ = 0.0;
  current_demand_A_ = 0.0;
  following_error_ = 0;
  exceeded_ticks_ = -1;
}

void CascadeController::begin_period(const SetPoints& set_points, std::int32_t position_actual) {
  const bool was_csp = active_ && set_points_.mode == cia402::Mode::cyclic_sync_position;
  const bool is_csp = set_points.mode == cia402::Mode::cyclic_sync_position;
  const bool uses_velocity_loop = is_csp || set_points.mode == cia402::Mode::cyclic_sync_velocity;
  if (is_csp) {
    // Entering csp the ramp starts where the motor is; in csp it starts at the last target.
    const std::int64_t previous = was_csp ? static_cast<std::int64_t>(set_points_.target_position) : position_actual;
    // The bend needs the step before: none in the first period in csp (the ramp is linear there).
    previous_step_ = was_csp ? std::optional<double>(static_cast<double>(previous - previous_target_)) : std::nullopt;
    previous_target_ = previous;
  }
  const bool was_csv = active_ && set_points_.mode == cia402::Mode::cyclic_sync_velocity;
  if (set_points.mode == cia402::Mode::cyclic_sync_velocity) {
    // In csv the ramp starts at the last target; entering csv there is none: the new one at once.
    previous_target_velocity_ = was_csv ? set_points_.target_velocity : set_points.target_velocity;
  }
  if (!uses_velocity_loop) velocity_pi_.reset();
  if (!is_csp) exceeded_ticks_ = -1;
  set_points_ = set_points;
  active_ = true;
  velocity_tick_ = 0;
}

void CascadeController::check_following_error(std::int64_t error) {
  following_error_ = saturate_to_int32(error);
  const std::uint32_t window = config_.following_error.window_increments;
  if (window == kFollowingErrorCheckOff) {
    exceeded_ticks_ = -1;  // switched on again later, it counts from there
    return;
  }
  const std::int64_t magnitude = error < 0 ? -error : error;
  if (magnitude <= static_cast<std::int64_t>(window)) {
    exceeded_ticks_ = -1;
    return;
  }
  ++exceeded_ticks_;  // 0 at the first tick outside the window
  if (exceeded_ticks_ >= timeout_ticks_) following_error_fault_ = true;
}

double CascadeController::update_motion_loops(std::int32_t position_actual, double motor_speed_radps,
                                              double current_limit_A) {
  const CascadeGains& g = config_.gains;
  const double dt = ticks_.velocity_dt_s;
  const double torque_ff_A = set_points_.torque_offset * amperes_per_permille_;
  double current = 0.0;
  switch (set_points_.mode) {
    case cia402::Mode::cyclic_sync_position: {
      const std::int64_t target = set_points_.target_position;
      const double step = static_cast<double>(target - previous_target_);
      const double u = static_cast<double>(velocity_tick_) / ticks_.velocity_per_period;
      // acceleration x period^2; nothing to bend when the target is held or there is one step only
      const double bend = config_.interpolate_position && config_.second_order_interpolation && previous_step_
                              ? step - *previous_step_
                              : 0.0;
      position_demand_ = config_.interpolate_position
                             ? static_cast<double>(previous_target_) + step * u + 0.5 * bend * (u * u - u)
                             : static_cast<double>(target);
      const std::int64_t error = std::llround(position_demand_) - static_cast<std::int64_t>(position_actual);
      check_following_error(error);
      const double demand_slope_radps =
          (step + bend * (u - 0.5)) * rad_per_increment_ / ticks_.period_s;
      velocity_demand_radps_ = std::clamp(
          g.position_p_per_s * static_cast<double>(error) * rad_per_increment_ +
              config_.demand_velocity_feedforward * demand_slope_radps +
              set_points_.velocity_offset * radps_per_velocity_unit_,
          -config_.max_motor_speed_radps, config_.max_motor_speed_radps);
      current = velocity_pi_.update(velocity_demand_radps_ - motor_speed_radps, torque_ff_A, current_limit_A,
                                    g.velocity_p_As_per_rad, g.velocity_i_A_per_rad, dt);
      break;
    }
    case cia402::Mode::cyclic_sync_velocity: {
      const double u = static_cast<double>(velocity_tick_) / ticks_.velocity_per_period;
      const double previous = static_cast<double>(previous_target_velocity_);
      const double target = static_cast<double>(set_points_.target_velocity);
      const double demand = config_.interpolate_velocity ? previous + (target - previous) * u : target;
      velocity_demand_radps_ = std::clamp((demand + set_points_.velocity_offset) * radps_per_velocity_unit_,
                                          -config_.max_motor_speed_radps, config_.max_motor_speed_radps);
      current = velocity_pi_.update(velocity_demand_radps_ - motor_speed_radps, torque_ff_A, current_limit_A,
                                    g.velocity_p_As_per_rad, g.velocity_i_A_per_rad, dt);
      break;
    }
    case cia402::Mode::cyclic_sync_torque:
      velocity_demand_radps_ = 0.0;
      current = std::clamp((set_points_.target_torque + set_points_.torque_offset) * amperes_per_permille_,
                           -current_limit_A, current_limit_A);
      break;
    default:
      velocity_demand_radps_ = 0.0;
      current = 0.0;
      break;
  }
  ++velocity_tick_;
  current_demand_A_ = current;
  return current;
}

double CascadeController::update_current_loop(double current_demand_A, double current_A, double back_emf_V,
                                              double voltage_limit_V) {
  const CascadeGains& g = config_.gains;
  const double feed_forward = config_.back_emf_feedforward ? back_emf_V : 0.0;
  return current_pi_.update(current_demand_A - current_A, feed_forward, voltage_limit_V, g.current_p_V_per_A,
                            g.current_i_V_per_As, ticks_.current_dt_s);
}

std::int32_t CascadeController::following_error_at_period_end(std::int32_t position_actual) const {
  if (!active_ || set_points_.mode != cia402::Mode::cyclic_sync_position) return 0;
  return saturate_to_int32(static_cast<std::int64_t>(set_points_.target_position) - position_actual);
}

void CascadeController::clear_faults() {
  following_error_fault_ = false;
  exceeded_ticks_ = -1;
}

}  // namespace legbench::emulator
