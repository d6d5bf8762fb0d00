#pragma once
// The brushed DC motor of one emulated drive: the winding current under a terminal voltage (an R-L
// circuit with back-EMF), the torque k_M i, the winding temperature (two-mass thermal model), and the
// drive's current limits and flags (over-current, over-temperature, I^2 t derating).
//
//   electrical   L di/dt = u - R(T_w) i - k_M omega          (k_M = back-EMF constant in SI, V s/rad)
//   torque       tau = k_M i                                  (no-load friction of the motor neglected)
//   thermal      C_w dT_w/dt = R(T_w) i^2 - (T_w - T_h) / R_th1      winding
//                C_h dT_h/dt = (T_w - T_h) / R_th1 - (T_h - T_a) / R_th2   housing (stator)
//                R(T) = R_ref (1 + alpha (T - T_ref))                copper
//
// Each step holds the voltage and the shaft speed and integrates the current EXACTLY (zero-order hold:
// i -> i_ss + (i - i_ss) e^(-R dt / L)); the thermal network is integrated exactly too, with the mean
// Joule power of the step held. The current limits are the drive's, applied by the current controller
// to its demand (cascade_controller.h): the peak limit at all times, the continuous one while the winding
// is at its temperature limit (see current_limit_A). Pure: no allocation, no I/O.

#include <legbench/plant/drive_parameters.h>

namespace legbench::emulator {

// --- Thermal model ---

// The maxon two-mass thermal model: winding -- R_th1 -- housing -- R_th2 -- ambient, time constants
// tau_w = R_th1 C_w and tau_s = R_th2 C_h.
struct ThermalConfig {
  double ambient_C = 25.0;
  double max_winding_C = 155.0;             // the over-temperature limit
  double winding_to_housing_K_per_W = 0.0;  // R_th1
  double housing_to_ambient_K_per_W = 0.0;  // R_th2
  double winding_time_constant_s = 0.0;     // tau_w
  double motor_time_constant_s = 0.0;       // tau_s
  double copper_coefficient_per_K = 0.0;    // alpha of R(T); 0 = resistance independent of temperature
  double reference_C = 25.0;                // temperature of the data-sheet terminal resistance
};

// The thermal data of the motor. plant/params/drives.yaml has no thermal section (and this part of the
// emulator may not edit it), so the numbers live here, each with its source:
struct MotorThermalData {
  // maxon: every data-sheet value is given at 25 degC ambient; the nominal current is the one that heats
  // the winding to its maximum temperature there.
  double ambient_C = 25.0;
  // recalled: maxon DCX (graphite brushes) max. permissible winding temperature +155 degC; verify.
  double max_winding_C = 155.0;
  // recalled: order of magnitude of the DCX 35 L data sheet (thermal time constant winding ~45 s, motor
  // ~1300 s; R_th1 : R_th2 about 1.8 : 5.4 K/W, i.e. the winding-housing share 0.25); verify.
  double winding_time_constant_s = 45.0;
  double motor_time_constant_s = 1300.0;
  double winding_share = 0.25;  // R_th1 / (R_th1 + R_th2)
  // physics: copper, 0.393 %/K near 20-25 degC.
  double copper_coefficient_per_K = 0.00393;
};

// The thermal model of a motor: time constants, the share of the winding resistance and the limit from
// `data`; the TOTAL resistance R_th1 + R_th2 derived from the motor's nominal current, by the data
// sheet's definition of it (the continuous current that heats the winding from ambient to its maximum):
//   R_th1 + R_th2 = (T_max - T_a) / (I_N^2 R_ref (1 + alpha (T_max - T_ref))).
// The recalled absolute resistances (1.8 + 5.4 K/W) would put the DCX 35 L at 4.26 A only 68 K above
// ambient, contradicting its nominal current; deriving the sum keeps the model consistent with I_N
// (13.7 K/W: C_w = 45 s / 3.4 K/W = 13 J/K, about the heat capacity of 35 g of copper).
// Throws std::invalid_argument naming the value when the motor data or `data` cannot give one.
ThermalConfig derive_thermal_config(const plant::MotorParameters& motor, const MotorThermalData& data = {});

// Exact integration of the two-mass network under a held power. The transition matrix of the last dt
// is cached, so a run at a fixed dt costs a few multiplications per step.
class WindingThermalModel {
 public:
  // Throws std::invalid_argument when a resistance or time constant is not positive.
  explicit WindingThermalModel(const ThermalConfig& config);

  void reset();  // winding and housing at ambient
  // Advances by dt (> 0) with the Joule power in the winding held.
  void step(double power_W, double dt_s);

  double winding_C() const { return config_.ambient_C + rise_winding_K_; }
  double housing_C() const { return config_.ambient_C + rise_housing_K_; }
  // Where the winding settles under a held power (resistances in series).
  double steady_winding_C(double power_W) const;
  // Fault injection (drive_emulator.h, over-temperature): `energy_J` put into the winding at once, as a
  // hot spot would; it then cools through the network like any other heat. C_w = 1 / (a R_th1).
  void add_winding_heat(double energy_J);
  double winding_heat_capacity_J_per_K() const { return 1.0 / (a_ * config_.winding_to_housing_K_per_W); }
  const ThermalConfig& config() const { return config_; }

 private:
  void update_transition(double dt_s);

  ThermalConfig config_;
  double a_ = 0.0, c_ = 0.0, d_ = 0.0;  // 1/(C_w R_th1), 1/(C_h R_th1), 1/(C_h R_th2)
  double rise_winding_K_ = 0.0, rise_housing_K_ = 0.0;
  double cached_dt_s_ = -1.0;
  double e00_ = 1.0, e01_ = 0.0, e10_ = 0.0, e11_ = 1.0;  // exp(A dt)
};

// --- Motor ---

struct MotorConfig {
  double torque_constant_Nm_per_A = 0.0;  // k_M, also the back-EMF constant (V s/rad)
  double resistance_ohm = 0.0;            // terminal resistance at thermal.reference_C
  double inductance_H = 0.0;
  double supply_voltage_V = 0.0;          // the highest terminal voltage the power stage applies
  double peak_current_A = 0.0;            // the limit at all times (EPOS4: output current limit 3001h:02)
  double continuous_current_A = 0.0;      // the limit while derated (EPOS4: nominal current 3001h:01)
  double over_current_trip_A = 0.0;       // |i| above this sets the over-current flag
  double derating_hysteresis_K = 5.0;     // derating ends this far below the winding limit
  ThermalConfig thermal;
};

// The drive's defaults for a motor: supply = the winding's nominal voltage (chosen: the 24 V battery),
// peak current = output_current_limit_A (the drive data's 3001h:02; 0 = 2 x nominal, the EPOS4's
// factory setting), continuous = nominal, over-current trip at 1.5 x peak (chosen: above what the current loop
// lets through when it holds the peak limit, so the flag means a current the controller did not
// command: a voltage command, a stall at full voltage), thermal model from derive_thermal_config.
// Throws std::invalid_argument naming the field when a motor number is not positive.
MotorConfig make_motor_config(const plant::MotorParameters& motor, const MotorThermalData& thermal = {},
                              double output_current_limit_A = 0.0);

class MotorModel {
 public:
  // Throws std::invalid_argument naming the field when a number is not positive (or the limits are not
  // ordered continuous <= peak <= trip).
  explicit MotorModel(const MotorConfig& config);

  void reset();  // no current, winding and housing at ambient, flags clear

  // Power stage on: terminal voltage (clamped to +-supply) and shaft speed held for dt (> 0).
  void step(double voltage_V, double shaft_speed_radps, double dt_s);
  // Power stage off (bridge open): no current; the winding only cools. The short diode conduction that
  // ends the current and the braking once the back-EMF exceeds the supply (above ~7800 rpm) are neglected.
  void step_disabled(double dt_s);

  double current_A() const { return current_A_; }
  double torque_Nm() const { return config_.torque_constant_Nm_per_A * current_A_; }
  // The mean current of the latest step (exact for the exponential within it), and its torque.
  double mean_current_A() const { return mean_current_A_; }
  double mean_torque_Nm() const { return config_.torque_constant_Nm_per_A * mean_current_A_; }
  double voltage_V() const { return voltage_V_; }  // as applied in the latest step (after clamping)
  double back_emf_V(double shaft_speed_radps) const {
    return config_.torque_constant_Nm_per_A * shaft_speed_radps;
  }
  double resistance_ohm() const;  // at the present winding temperature

  double winding_C() const { return thermal_.winding_C(); }
  double housing_C() const { return thermal_.housing_C(); }
  // Fault injection: heat put into the winding at once (WindingThermalModel::add_winding_heat).
  void add_winding_heat(double energy_J) { thermal_.add_winding_heat(energy_J); }
  bool over_temperature() const { return thermal_.winding_C() >= config_.thermal.max_winding_C; }
  // I^2 t: derated from the moment the winding reaches its limit until it has cooled by the hysteresis.
  bool derated() const { return derated_; }
  // What the current controller may demand now: the peak limit, or the continuous one while derated
  // (which, at steady state, holds the winding at its limit: that is how the nominal current is defined).
  double current_limit_A() const { return derated_ ? config_.continuous_current_A : peak_current_A_; }
  // The output current limit 3001h:02 as the drive's object dictionary holds it now (a master writes
  // it when it configures the drive); clamped to [continuous, over-current trip / 1.5], the range in
  // which the over-current flag still means a current the controller did not command.
  void set_peak_current_A(double peak_A);
  // Latched: |i| exceeded the trip current at the end of some step since the last reset / clear_flags.
  bool over_current() const { return over_current_; }
  void clear_flags() { over_current_ = false; }

  const MotorConfig& config() const { return config_; }
  const WindingThermalModel& thermal() const { return thermal_; }

 private:
  void heat(double mean_square_current_A2, double dt_s);

  MotorConfig config_;
  WindingThermalModel thermal_;
  double current_A_ = 0.0;
  double mean_current_A_ = 0.0;
  double peak_current_A_ = 0.0;  // config_.peak_current_A until set_peak_current_A
  double voltage_V_ = 0.0;
  bool derated_ = false;
  bool over_current_ = false;
};

}  // namespace legbench::emulator
