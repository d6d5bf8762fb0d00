// The DC motor: electrical step (exact R-L solution), torque = k_M i, back-EMF, the current limits as
// the current loop applies them, the two-mass thermal model (settling at the rated rise at nominal
// current; over-temperature at 2 x nominal when the closed-form solution says), and the flags.
//
// The motor is the DCX 35 L 24 V of drives.yaml: k_M = 29.3 mNm/A, R = 0.346 ohm, L = 0.13 mH,
// I_N = 4.26 A; peak limit 2 I_N = 8.52 A, over-current trip 1.5 x peak = 12.78 A.

#include <legbench/drivers/emulator/motor_model.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <stdexcept>

#include <legbench/bench/config/drive_data.h>
#include <legbench/drivers/emulator/cascade_controller.h>

namespace legbench::emulator {
namespace {

constexpr double kRpm = 2.0 * std::numbers::pi / 60.0;  // rad/s per rpm

MotorConfig dcx_config(const MotorThermalData& thermal = {}) { return make_motor_config(config::default_drive_data()[0].motor, thermal); }

MotorThermalData constant_resistance() {
  MotorThermalData data;
  data.copper_coefficient_per_K = 0.0;
  return data;
}

TEST(MotorConfig, DefaultsFromTheDataSheet) {
  const MotorConfig c = dcx_config();
  EXPECT_DOUBLE_EQ(c.torque_constant_Nm_per_A, 0.0293);
  EXPECT_DOUBLE_EQ(c.supply_voltage_V, 24.0);
  EXPECT_DOUBLE_EQ(c.continuous_current_A, 4.26);
  EXPECT_DOUBLE_EQ(c.peak_current_A, 8.52);
  EXPECT_DOUBLE_EQ(c.over_current_trip_A, 12.78);
  // R_th1 + R_th2 = 130 K / (4.26^2 x 0.346 x (1 + 0.00393 x 130)) = 13.70 K/W, split 1 : 3.
  const double total = c.thermal.winding_to_housing_K_per_W + c.thermal.housing_to_ambient_K_per_W;
  EXPECT_NEAR(total, 130.0 / (4.26 * 4.26 * 0.346 * (1.0 + 0.00393 * 130.0)), 1e-12);
  EXPECT_NEAR(total, 13.70, 0.01);
  EXPECT_NEAR(c.thermal.winding_to_housing_K_per_W, 0.25 * total, 1e-12);
  // The winding's heat capacity comes out near that of its ~35 g of copper (0.385 J/(g K)).
  EXPECT_NEAR(c.thermal.winding_time_constant_s / c.thermal.winding_to_housing_K_per_W, 13.1, 0.1);
}

TEST(MotorConfig, ErrorsNameTheField) {
  plant::MotorParameters bad = config::default_drive_data()[0].motor;
  bad.terminal_inductance_H = 0.0;
  try {
    make_motor_config(bad);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "motor 'dcx35l_gb_kl_24v': terminal_inductance must be a positive number (got 0)");
  }
  MotorConfig c = dcx_config();
  c.peak_current_A = 20.0;  // above the trip
  EXPECT_THROW(MotorModel{c}, std::invalid_argument);
}

// Given a locked rotor, when a voltage is held, then after any step the current is the R-L solution
// u / R (1 - e^(-t R / L)) exactly, and at steady state torque = k_M i.
TEST(MotorModel, ElectricalStepIsTheExactRlSolution) {
  MotorModel motor(dcx_config(constant_resistance()));
  const double u = 1.0;
  const double tau_e = 0.13e-3 / 0.346;  // 0.376 ms
  motor.step(u, 0.0, 0.2e-3);
  EXPECT_NEAR(motor.current_A(), u / 0.346 * (1.0 - std::exp(-0.2e-3 / tau_e)), 1e-12);
  // The step's mean current is the exponential's mean: u / R (1 - tau_e / t (1 - e^(-t / tau_e))).
  EXPECT_NEAR(motor.mean_current_A(), u / 0.346 * (1.0 - tau_e / 0.2e-3 * (1.0 - std::exp(-0.2e-3 / tau_e))), 1e-12);
  for (int k = 0; k < 100; ++k) motor.step(u, 0.0, 1e-4);
  EXPECT_NEAR(motor.current_A(), u / 0.346, 1e-9);  // 10.2 tau_e later
  EXPECT_NEAR(motor.torque_Nm(), 0.0293 * u / 0.346, 1e-10);
  EXPECT_DOUBLE_EQ(motor.torque_Nm(), 0.0293 * motor.current_A());
}

// Given the shaft turning at 2000 rpm, the back-EMF k_M omega = 6.14 V: at that voltage no current
// flows; 1 V above it drives 1 V / R.
TEST(MotorModel, BackEmfOpposesTheVoltage) {
  MotorModel motor(dcx_config(constant_resistance()));
  const double omega = 2000.0 * kRpm;
  EXPECT_NEAR(motor.back_emf_V(omega), 0.0293 * omega, 1e-12);
  EXPECT_NEAR(motor.back_emf_V(omega), 6.137, 1e-3);
  for (int k = 0; k < 200; ++k) motor.step(motor.back_emf_V(omega), omega, 1e-4);
  EXPECT_NEAR(motor.current_A(), 0.0, 1e-12);
  for (int k = 0; k < 200; ++k) motor.step(motor.back_emf_V(omega) + 1.0, omega, 1e-4);
  EXPECT_NEAR(motor.current_A(), 1.0 / 0.346, 1e-6);
}

// Given a stalled motor, when the power stage applies the full 24 V, then the current heads for the
// stall current 24 / 0.346 = 69 A and the over-current flag is set (latched until cleared); the
// voltage is clamped to the supply.
TEST(MotorModel, OverCurrentFlagAtStall) {
  MotorModel motor(dcx_config());
  motor.step(100.0, 0.0, 1e-4);
  EXPECT_DOUBLE_EQ(motor.voltage_V(), 24.0);
  // 0.1 ms in: 69.4 A (1 - e^(-0.266)) = 16.2 A, past the 12.78 A trip.
  EXPECT_NEAR(motor.current_A(), 24.0 / 0.346 * (1.0 - std::exp(-1e-4 * 0.346 / 0.13e-3)), 1e-9);
  EXPECT_NEAR(motor.current_A(), 16.2, 0.05);
  EXPECT_TRUE(motor.over_current());
  for (int k = 0; k < 100; ++k) motor.step(24.0, 0.0, 1e-4);
  EXPECT_NEAR(motor.current_A(), 24.0 / motor.resistance_ohm(), 0.05);  // R rises ~0.5 % in these 10 ms
}

TEST(MotorModel, OverCurrentFlagIsLatched) {
  MotorModel motor(dcx_config());
  motor.step(24.0, 0.0, 0.05e-3);  // 69.4 (1 - e^-0.133) = 8.6 A: below the trip
  EXPECT_NEAR(motor.current_A(), 24.0 / 0.346 * (1.0 - std::exp(-0.05e-3 * 0.346 / 0.13e-3)), 1e-9);
  EXPECT_FALSE(motor.over_current());
  motor.step(24.0, 0.0, 0.05e-3);  // 16.2 A
  EXPECT_GT(motor.current_A(), 12.78);
  EXPECT_TRUE(motor.over_current());
  motor.step(0.0, 0.0, 5e-3);  // decays to ~0
  EXPECT_LT(std::abs(motor.current_A()), 0.01);
  EXPECT_TRUE(motor.over_current());
  motor.clear_flags();
  EXPECT_FALSE(motor.over_current());
}

// Given the current loop (gains by design_gains) demanding 20 A from a stalled motor through the
// clamp the cascade applies (the motor's current limit), then the current settles at the 8.52 A peak
// limit, its torque at k_M x 8.52 = 0.2496 N m, without tripping the over-current flag.
TEST(MotorModel, CurrentLimitClampsTheDemand) {
  const MotorConfig config = dcx_config();
  MotorModel motor(config);
  const CascadeGains gains = design_gains(config, 6e-5);
  PiController loop;
  const double dt = 1e-4;
  double peak = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const double demand = std::clamp(20.0, -motor.current_limit_A(), motor.current_limit_A());
    const double u = loop.update(demand - motor.current_A(), 0.0, config.supply_voltage_V, gains.current_p_V_per_A,
                                 gains.current_i_V_per_As, dt);
    motor.step(u, 0.0, dt);
    peak = std::max(peak, motor.current_A());
  }
  EXPECT_NEAR(motor.current_A(), 8.52, 1e-4);  // the integrator follows the winding's rising resistance
  EXPECT_NEAR(motor.torque_Nm(), 0.0293 * 8.52, 1e-5);
  EXPECT_LT(peak, 8.52 * 1.02);  // the loop with its zero on the winding's pole: (almost) no overshoot
  EXPECT_FALSE(motor.over_current());
  EXPECT_FALSE(motor.derated());
}

// Given the current held at the nominal 4.26 A (the terminal voltage following the hot resistance) on
// a locked rotor at 25 degC ambient, then the winding settles at its 155 degC limit, the rated rise
// of 130 K by the data sheet's definition of the nominal current, within 0.3 K after 4 h (the slow
// thermal mode has ~1400 s), and its resistance has risen by 1 + 0.00393 x 130 = 1.51.
TEST(MotorThermal, NominalCurrentSettlesAtTheRatedRise) {
  MotorModel motor(dcx_config());
  const double dt = 0.01;  // 26 electrical time constants: each step reaches the steady current
  double t = 0.0;
  double after_1h = 0.0;
  while (t < 4 * 3600.0) {
    motor.step(4.26 * motor.resistance_ohm(), 0.0, dt);
    t += dt;
    if (after_1h == 0.0 && t >= 3600.0) after_1h = motor.winding_C();
  }
  EXPECT_NEAR(motor.current_A(), 4.26, 1e-3);
  EXPECT_NEAR(motor.winding_C(), 155.0, 0.3);
  EXPECT_LT(after_1h, 155.0 - 5.0);  // not there after one hour: the housing is slow
  EXPECT_GT(after_1h, 100.0);
  EXPECT_NEAR(motor.resistance_ohm(), 0.346 * (1.0 + 0.00393 * 130.0), 0.002);
  // The housing carries the R_th2 share: 155 - 130 x 0.25 = 122.5 degC.
  EXPECT_NEAR(motor.housing_C(), 25.0 + 0.75 * 130.0, 0.3);
}

// The two-mass network's closed form, derived independently of the model's Sylvester formula: modes
// v = [a, a + l] (from the first row of A), x(t) = x_ss + sum c_i v_i e^(l_i t) with x(0) = 0.
double closed_form_winding_rise(const ThermalConfig& t, double power_W, double time_s) {
  const double r1 = t.winding_to_housing_K_per_W;
  const double r2 = t.housing_to_ambient_K_per_W;
  const double cw = t.winding_time_constant_s / r1;
  const double ch = t.motor_time_constant_s / r2;
  const double a = 1.0 / (cw * r1), c = 1.0 / (ch * r1), d = 1.0 / (ch * r2);
  const double tr = -(a + c + d), det = a * d;
  const double l1 = 0.5 * (tr + std::sqrt(tr * tr - 4 * det)), l2 = 0.5 * (tr - std::sqrt(tr * tr - 4 * det));
  const double xw = power_W * (r1 + r2), xh = power_W * r2;  // steady state
  // -x_ss = c1 [a, a + l1] + c2 [a, a + l2]
  const double c1 = (-xh * a + xw * (a + l2)) / (a * (l1 - l2));
  const double c2 = (-xw - c1 * a) / a;
  return xw + c1 * a * std::exp(l1 * time_s) + c2 * a * std::exp(l2 * time_s);
}

// Given twice the nominal current from ambient, with the resistance held at its 25 degC value (the
// default thermal network, copper coefficient then set to 0, so that the closed form is exact), then the
// over-temperature flag rises when the closed form reaches 155 degC: P = 4 P_N = 4 x 4.26^2 x 0.346 =
// 25.1 W into C_w = 45 s / 3.43 K/W = 13.1 J/K. The winding alone would settle P R_th1 = 86 K above the
// housing, short of the 130 K: it gets there only as the housing warms, so the time (356 s) lies between
// the adiabatic bound C_w 130 K / P (all heat kept in the winding, 68 s) and the motor's thermal time
// constant (1300 s). From then on the current is derated to the continuous limit. With the copper
// coefficient (the default) the winding gets there much sooner (its power grows 50 % on the way).
TEST(MotorThermal, TwiceNominalReachesTheLimitWhenTheClosedFormSays) {
  const MotorConfig with_copper = dcx_config();
  MotorConfig config = with_copper;
  config.thermal.copper_coefficient_per_K = 0.0;
  const double power = (2 * 4.26) * (2 * 4.26) * 0.346;
  double lo = 0.0, hi = 5000.0;  // bisection on the closed form
  for (int k = 0; k < 100; ++k) {
    const double mid = 0.5 * (lo + hi);
    (25.0 + closed_form_winding_rise(config.thermal, power, mid) < 155.0 ? lo : hi) = mid;
  }
  const double expected = lo;
  const double winding_capacity = config.thermal.winding_time_constant_s / config.thermal.winding_to_housing_K_per_W;
  const double adiabatic = winding_capacity * 130.0 / power;
  EXPECT_NEAR(adiabatic, 68.0, 0.5);
  EXPECT_GT(expected, adiabatic);
  EXPECT_NEAR(config.thermal.winding_to_housing_K_per_W * power, 86.0, 0.5);
  EXPECT_LT(expected, config.thermal.motor_time_constant_s);
  EXPECT_NEAR(expected, 355.7, 0.1);

  const auto time_to_limit = [&](const MotorConfig& c) {
    MotorModel motor(c);
    const double dt = 1e-3;
    for (int k = 1; k <= 2'000'000; ++k) {
      motor.step(8.52 * motor.resistance_ohm(), 0.0, dt);
      if (motor.over_temperature()) {
        EXPECT_TRUE(motor.derated());
        EXPECT_DOUBLE_EQ(motor.current_limit_A(), 4.26);
        return k * dt;
      }
      EXPECT_DOUBLE_EQ(motor.current_limit_A(), 8.52);
    }
    return -1.0;
  };
  const double reached = time_to_limit(config);
  EXPECT_NEAR(reached, expected, 2e-3) << "closed form " << expected << " s";
  std::cout << "[ report ] 2 x nominal, constant R: over-temperature after " << reached << " s (closed form "
            << expected << " s, adiabatic bound " << adiabatic << " s, winding time constant "
            << config.thermal.winding_time_constant_s << " s)\n";
  const double copper = time_to_limit(with_copper);
  EXPECT_GT(copper, adiabatic * 0.5);
  EXPECT_LT(copper, reached);
  std::cout << "[ report ] 2 x nominal, R(T) of copper: over-temperature after " << copper << " s\n";
}

// Given a winding at its limit and derated, when it cools by the hysteresis (5 K) then the peak limit
// returns.
TEST(MotorThermal, DeratingEndsBelowTheHysteresis) {
  MotorModel motor(dcx_config());
  while (!motor.over_temperature()) motor.step(12.0 * motor.resistance_ohm(), 0.0, 1e-3);
  EXPECT_TRUE(motor.derated());
  while (motor.winding_C() > 155.0 - 4.0) motor.step_disabled(1e-3);
  EXPECT_TRUE(motor.derated());
  while (motor.winding_C() > 155.0 - 5.0) motor.step_disabled(1e-3);
  EXPECT_FALSE(motor.derated());
  EXPECT_DOUBLE_EQ(motor.current_limit_A(), 8.52);
  EXPECT_DOUBLE_EQ(motor.current_A(), 0.0);
}

// The thermal model's exact integration does not depend on the step: one 100 s step, or 10^5 of 1 ms.
TEST(MotorThermal, ExactIntegrationIsStepIndependent) {
  const MotorConfig config = dcx_config();
  WindingThermalModel coarse(config.thermal), fine(config.thermal);
  coarse.step(20.0, 100.0);
  for (int k = 0; k < 100000; ++k) fine.step(20.0, 1e-3);
  EXPECT_NEAR(coarse.winding_C(), fine.winding_C(), 1e-8);
  EXPECT_NEAR(coarse.housing_C(), fine.housing_C(), 1e-8);
  EXPECT_NEAR(coarse.winding_C() - 25.0, closed_form_winding_rise(config.thermal, 20.0, 100.0), 1e-9);
  EXPECT_NEAR(coarse.steady_winding_C(20.0), 25.0 + 20.0 * 13.70, 0.2);
}

}  // namespace
}  // namespace legbench::emulator
