#include <legbench/drivers/emulator/motor_model.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace legbench::emulator {

namespace {

void require_positive(const char* what, const char* field, double value) {
  if (std::isfinite(value) && value > 0.0) return;
  std::ostringstream message;
  message << what << ": " << field << " must be a positive number (got " << value << ")";
  throw std::invalid_argument(message.str());
}

void require_non_negative(const char* what, const char* field, double value) {
  if (std::isfinite(value) && value >= 0.0) return;
  std::ostringstream message;
  message << what << ": " << field << " must be zero or positive (got " << value << ")";
  throw std::invalid_argument(message.str());
}

std::string motor_name(const plant::MotorParameters& motor) {
  return "motor '" + (motor.id.empty() ? motor.name : motor.id) + "'";
}

}  // namespace

// --- Thermal ---

ThermalConfig derive_thermal_config(const plant::MotorParameters& motor, const MotorThermalData& data) {
  const std::string name = motor_name(motor);
  require_positive(name.c_str(), "nominal_current", motor.nominal_current_A);
  require_positive(name.c_str(), "terminal_resistance", motor.terminal_resistance_ohm);
  require_positive("motor thermal data", "winding_time_constant_s", data.winding_time_constant_s);
  require_positive("motor thermal data", "motor_time_constant_s", data.motor_time_constant_s);
  require_non_negative("motor thermal data", "copper_coefficient_per_K", data.copper_coefficient_per_K);
  if (!(data.winding_share > 0.0 && data.winding_share < 1.0)) {
    std::ostringstream message;
    message << "motor thermal data: winding_share (R_th1 / (R_th1 + R_th2)) must lie between 0 and 1 (got "
            << data.winding_share << ")";
    throw std::invalid_argument(message.str());
  }
  require_positive("motor thermal data", "max_winding_C - ambient_C", data.max_winding_C - data.ambient_C);

  ThermalConfig config;
  config.ambient_C = data.ambient_C;
  config.max_winding_C = data.max_winding_C;
  config.winding_time_constant_s = data.winding_time_constant_s;
  config.motor_time_constant_s = data.motor_time_constant_s;
  config.copper_coefficient_per_K = data.copper_coefficient_per_K;
  config.reference_C = 25.0;  // maxon terminal resistance: at 25 degC
  const double hot_resistance = motor.terminal_resistance_ohm *
                                (1.0 + data.copper_coefficient_per_K * (data.max_winding_C - config.reference_C));
  const double total = (data.max_winding_C - data.ambient_C) /
                       (motor.nominal_current_A * motor.nominal_current_A * hot_resistance);
  config.winding_to_housing_K_per_W = data.winding_share * total;
  config.housing_to_ambient_K_per_W = (1.0 - data.winding_share) * total;
  return config;
}

WindingThermalModel::WindingThermalModel(const ThermalConfig& config) : config_(config) {
  const char* what = "winding thermal model";
  require_positive(what, "winding_to_housing_K_per_W (R_th1)", config.winding_to_housing_K_per_W);
  require_positive(what, "housing_to_ambient_K_per_W (R_th2)", config.housing_to_ambient_K_per_W);
  require_positive(what, "winding_time_constant_s", config.winding_time_constant_s);
  require_positive(what, "motor_time_constant_s", config.motor_time_constant_s);
  require_non_negative(what, "copper_coefficient_per_K", config.copper_coefficient_per_K);
  const double c_w = config.winding_time_constant_s / config.winding_to_housing_K_per_W;
  const double c_h = config.motor_time_constant_s / config.housing_to_ambient_K_per_W;
  a_ = 1.0 / (c_w * config.winding_to_housing_K_per_W);
  c_ = 1.0 / (c_h * config.winding_to_housing_K_per_W);
  d_ = 1.0 / (c_h * config.housing_to_ambient_K_per_W);
}

void WindingThermalModel::reset() {
  rise_winding_K_ = 0.0;
  rise_housing_K_ = 0.0;
}

// x = [T_w - T_a, T_h - T_a], x' = A x + [P / C_w, 0] with A = [[-a, a], [c, -(c + d)]]. Its eigenvalues
// are real, negative and distinct (the discriminant is (a - d)^2 + c^2 + 2 c (a + d) > 0), so
// exp(A t) = (e^(l1 t) (A - l2 I) - e^(l2 t) (A - l1 I)) / (l1 - l2) (Sylvester).
void WindingThermalModel::update_transition(double dt_s) {
  const double trace = -(a_ + c_ + d_);
  const double det = a_ * d_;
  const double root = std::sqrt(trace * trace - 4.0 * det);
  const double l1 = 0.5 * (trace + root);  // the slow mode
  const double l2 = 0.5 * (trace - root);
  const double e1 = std::exp(l1 * dt_s);
  const double e2 = std::exp(l2 * dt_s);
  const double k = 1.0 / (l1 - l2);
  e00_ = k * (e1 * (-a_ - l2) - e2 * (-a_ - l1));
  e01_ = k * (e1 - e2) * a_;
  e10_ = k * (e1 - e2) * c_;
  e11_ = k * (e1 * (-(c_ + d_) - l2) - e2 * (-(c_ + d_) - l1));
  cached_dt_s_ = dt_s;
}

void WindingThermalModel::add_winding_heat(double energy_J) {
  if (energy_J > 0.0) rise_winding_K_ += energy_J / winding_heat_capacity_J_per_K();
}

void WindingThermalModel::step(double power_W, double dt_s) {
  if (!(dt_s > 0.0)) return;
  if (dt_s != cached_dt_s_) update_transition(dt_s);
  // Steady state under the held power: the resistances in series carry all of it.
  const double ss_housing = power_W * config_.housing_to_ambient_K_per_W;
  const double ss_winding = ss_housing + power_W * config_.winding_to_housing_K_per_W;
  const double dw = rise_winding_K_ - ss_winding;
  const double dh = rise_housing_K_ - ss_housing;
  rise_winding_K_ = ss_winding + e00_ * dw + e01_ * dh;
  rise_housing_K_ = ss_housing + e10_ * dw + e11_ * dh;
}

double WindingThermalModel::steady_winding_C(double power_W) const {
  return config_.ambient_C +
         power_W * (config_.winding_to_housing_K_per_W + config_.housing_to_ambient_K_per_W);
}

// --- Motor ---

MotorConfig make_motor_config(const plant::MotorParameters& motor, const MotorThermalData& thermal,
                              double output_current_limit_A) {
  const std::string name = motor_name(motor);
  require_positive(name.c_str(), "torque_constant", motor.torque_constant_Nm_per_A);
  require_positive(name.c_str(), "terminal_resistance", motor.terminal_resistance_ohm);
  require_positive(name.c_str(), "terminal_inductance", motor.terminal_inductance_H);
  require_positive(name.c_str(), "nominal_voltage", motor.nominal_voltage_V);
  require_positive(name.c_str(), "nominal_current", motor.nominal_current_A);
  MotorConfig config;
  config.torque_constant_Nm_per_A = motor.torque_constant_Nm_per_A;
  config.resistance_ohm = motor.terminal_resistance_ohm;
  config.inductance_H = motor.terminal_inductance_H;
  config.supply_voltage_V = motor.nominal_voltage_V;
  config.continuous_current_A = motor.nominal_current_A;
  config.peak_current_A =
      output_current_limit_A > 0.0 ? output_current_limit_A : plant::factory_output_current_limit_A(motor);
  config.over_current_trip_A = 1.5 * config.peak_current_A;
  config.thermal = derive_thermal_config(motor, thermal);
  return config;
}

MotorModel::MotorModel(const MotorConfig& config)
    : config_(config), thermal_(config.thermal), peak_current_A_(config.peak_current_A) {
  const char* what = "motor model";
  require_positive(what, "torque_constant_Nm_per_A", config.torque_constant_Nm_per_A);
  require_positive(what, "resistance_ohm", config.resistance_ohm);
  require_positive(what, "inductance_H", config.inductance_H);
  require_positive(what, "supply_voltage_V", config.supply_voltage_V);
  require_positive(what, "continuous_current_A", config.continuous_current_A);
  require_non_negative(what, "derating_hysteresis_K", config.derating_hysteresis_K);
  if (!(config.continuous_current_A <= config.peak_current_A &&
        config.peak_current_A <= config.over_current_trip_A)) {
    std::ostringstream message;
    message << "motor model: the currents must be ordered continuous <= peak <= over-current trip (got "
            << config.continuous_current_A << " A, " << config.peak_current_A << " A, "
            << config.over_current_trip_A << " A)";
    throw std::invalid_argument(message.str());
  }
}

void MotorModel::set_peak_current_A(double peak_A) {
  peak_current_A_ = std::clamp(peak_A, config_.continuous_current_A, config_.over_current_trip_A / 1.5);
}

void MotorModel::reset() {
  thermal_.reset();
  current_A_ = 0.0;
  mean_current_A_ = 0.0;
  voltage_V_ = 0.0;
  derated_ = false;
  over_current_ = false;
}

double MotorModel::resistance_ohm() const {
  const ThermalConfig& t = config_.thermal;
  return config_.resistance_ohm * (1.0 + t.copper_coefficient_per_K * (thermal_.winding_C() - t.reference_C));
}

void MotorModel::step(double voltage_V, double shaft_speed_radps, double dt_s) {
  if (!(dt_s > 0.0)) return;
  voltage_V_ = std::clamp(voltage_V, -config_.supply_voltage_V, config_.supply_voltage_V);
  const double r = resistance_ohm();
  const double i0 = current_A_;
  const double steady = (voltage_V_ - back_emf_V(shaft_speed_radps)) / r;
  const double x = dt_s * r / config_.inductance_H;
  const double decay = std::exp(-x);
  current_A_ = steady + (i0 - steady) * decay;
  // Mean of the exponential over the step: steady + (i0 - steady) (1 - e^-x) / x.
  mean_current_A_ = steady + (i0 - steady) * (x > 1e-12 ? (1.0 - decay) / x : 1.0);
  if (std::abs(current_A_) > config_.over_current_trip_A) over_current_ = true;
  // Joule power: the mean of i^2 over the step, taking i linear in it (the step is short against L/R in
  // use; exact at steady state).
  heat((i0 * i0 + i0 * current_A_ + current_A_ * current_A_) / 3.0, dt_s);
}

void MotorModel::step_disabled(double dt_s) {
  if (!(dt_s > 0.0)) return;
  current_A_ = 0.0;
  mean_current_A_ = 0.0;
  voltage_V_ = 0.0;
  heat(0.0, dt_s);
}

void MotorModel::heat(double mean_square_current_A2, double dt_s) {
  thermal_.step(resistance_ohm() * mean_square_current_A2, dt_s);
  const double winding = thermal_.winding_C();
  const double limit = config_.thermal.max_winding_C;
  if (winding >= limit) {
    derated_ = true;
  } else if (winding <= limit - config_.derating_hysteresis_K) {
    derated_ = false;
  }
}

}  // namespace legbench::emulator
