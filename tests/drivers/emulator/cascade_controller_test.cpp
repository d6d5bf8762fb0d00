// The cascade's bookkeeping: loop timing, gain design, the PI clamp, the csp position-demand ramp and
// the following-error window (6065h) with its time-out (6066h). Its dynamics on an inertia are in
// drive_axis_test.cpp.

#include <legbench/drivers/emulator/cascade_controller.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <legbench/bench/config/drive_data.h>
#include <legbench/bench/config/drive_data_units.h>
#include <legbench/drivers/cia402/drive_units.h>

namespace legbench::emulator {
namespace {

using std::chrono::microseconds;
using std::chrono::milliseconds;

TEST(LoopTiming, DefaultsAtTwoMilliseconds) {
  const TickCounts t = resolve_timing(LoopTiming{});
  EXPECT_EQ(t.current_per_period, 20);
  EXPECT_EQ(t.velocity_per_period, 4);
  EXPECT_EQ(t.current_per_velocity, 5);
  EXPECT_EQ(t.plant_steps_per_period, 4);  // one per velocity tick
  EXPECT_EQ(t.current_per_plant_step, 5);
  EXPECT_DOUBLE_EQ(t.current_dt_s, 1e-4);
  EXPECT_DOUBLE_EQ(t.velocity_dt_s, 5e-4);
  EXPECT_DOUBLE_EQ(t.plant_dt_s, 5e-4);

  LoopTiming one_ms;
  one_ms.period = milliseconds{1};
  one_ms.plant_steps_per_period = 1;
  const TickCounts u = resolve_timing(one_ms);
  EXPECT_EQ(u.velocity_per_period, 2);
  EXPECT_EQ(u.plant_steps_per_period, 1);
  EXPECT_EQ(u.current_per_plant_step, 10);
  EXPECT_DOUBLE_EQ(u.plant_dt_s, 1e-3);
}

std::string timing_error(const LoopTiming& timing) {
  try {
    resolve_timing(timing);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no exception";
}

TEST(LoopTiming, ErrorsNameTheValuesAndTheFix) {
  LoopTiming t;
  t.period = microseconds{1200};
  EXPECT_EQ(timing_error(t),
            "emulator loop timing: the interpolation period 1200000 ns holds 12 current-loop ticks at 10000 Hz, "
            "not a multiple of velocity_loop_divider 5 (the position and velocity loops need whole ticks per "
            "period); use a period that is a multiple of 500000 ns, or another divider");
  t.period = microseconds{1234};
  EXPECT_EQ(timing_error(t),
            "emulator loop timing: the interpolation period 1234000 ns is not a whole number of current-loop "
            "ticks at 10000 Hz; use a multiple of 100000 ns or another current_loop_hz");
  t = LoopTiming{};
  t.plant_steps_per_period = 3;
  EXPECT_EQ(timing_error(t),
            "emulator loop timing: plant_steps_per_period 3 does not divide the 4 velocity-loop ticks of the "
            "period; use a divisor of it (or 0 for one plant step per velocity tick)");
  t = LoopTiming{};
  t.period = milliseconds{0};
  EXPECT_EQ(timing_error(t), "emulator loop timing: the interpolation period must be positive (got 0 ns)");
}

// The knee (J = (0.1666 + 0.716) / N^2 = 6.07e-5 kg m^2 at the motor) with the default bandwidths:
// current Kp = 0.13 mH x 2 pi 800 = 0.653 V/A, Ki = 0.346 x 2 pi 800 = 1739 V/(A s); velocity
// Kp = 2 pi 100 x 6.07e-5 / 0.0293 = 1.30 A s/rad, Ki = Kp x 0.25 x 2 pi 100 = 205 A/rad; position
// Kp = 2 pi 20 = 125.7 1/s.
TEST(GainDesign, FromBandwidthsAndInertia) {
  const MotorConfig motor = make_motor_config(config::default_drive_data()[0].motor);
  const double n = plant::total_ratio(config::default_drive_data()[0]);
  const double inertia = (plant::reflected_inertia_kgm2(config::default_drive_data()[0]) + 0.716) / (n * n);
  EXPECT_NEAR(inertia, 6.07e-5, 0.01e-5);
  const CascadeGains g = design_gains(motor, inertia);
  EXPECT_NEAR(g.current_p_V_per_A, 0.13e-3 * 2 * std::numbers::pi * 800, 1e-12);
  EXPECT_NEAR(g.current_p_V_per_A, 0.653, 1e-3);
  EXPECT_NEAR(g.current_i_V_per_As, 1739.2, 0.1);
  EXPECT_NEAR(g.velocity_p_As_per_rad, 1.30, 0.01);
  EXPECT_NEAR(g.velocity_i_A_per_rad, g.velocity_p_As_per_rad * 0.25 * 2 * std::numbers::pi * 100, 1e-9);
  EXPECT_NEAR(g.position_p_per_s, 125.66, 0.01);
  EXPECT_THROW(design_gains(motor, 0.0), std::invalid_argument);
}

// Given an output beyond the clamp, the PI stops integrating errors that push further into it and
// integrates those that lead out of it.
TEST(PiController, ConditionalIntegration) {
  PiController pi;
  EXPECT_DOUBLE_EQ(pi.update(1.0, 0.0, 10.0, 2.0, 100.0, 0.01), 3.0);  // 2 x 1 + 100 x 1 x 0.01
  EXPECT_DOUBLE_EQ(pi.integral(), 1.0);
  EXPECT_DOUBLE_EQ(pi.update(100.0, 0.0, 10.0, 2.0, 100.0, 0.01), 10.0);  // clamped
  EXPECT_DOUBLE_EQ(pi.integral(), 1.0);                                  // not wound up
  EXPECT_DOUBLE_EQ(pi.update(-1.0, 20.0, 10.0, 2.0, 100.0, 0.01), 10.0);  // still clamped by the feed-forward
  EXPECT_DOUBLE_EQ(pi.integral(), 0.0);                                  // but this error leads out of it
  EXPECT_DOUBLE_EQ(pi.update(0.0, -15.0, 10.0, 2.0, 100.0, 0.01), -10.0);
}

CascadeConfig knee_cascade() {
  CascadeConfig c;
  c.units = config::drive_units(config::default_drive_data()[0]);
  c.torque_constant_Nm_per_A = 0.0293;
  c.max_motor_speed_radps = plant::drive_speed_limit_radps(config::default_drive_data()[0]);
  c.gains.position_p_per_s = 100.0;
  return c;
}

// Given csp with the previous target 1000 and the new one 1400, the demand ramps 1000, 1100, 1200, 1300
// over the four velocity ticks of the 2 ms period and reaches 1400 at its end (60F4h = 1400 - actual).
// Entering csp, the ramp starts at the actual position; without interpolation the target is held.
TEST(CascadeController, CspDemandRampsOverThePeriod) {
  const TickCounts ticks = resolve_timing(LoopTiming{});
  CascadeController c(knee_cascade(), ticks);
  c.reset(1000);
  SetPoints sp;
  sp.mode = cia402::Mode::cyclic_sync_position;
  sp.target_position = 1000;
  c.begin_period(sp, 1000);
  for (int k = 0; k < 4; ++k) c.update_motion_loops(1000, 0.0, 8.0);
  sp.target_position = 1400;
  c.begin_period(sp, 1000);
  for (const double expected : {1000.0, 1100.0, 1200.0, 1300.0}) {
    c.update_motion_loops(1000, 0.0, 8.0);
    EXPECT_DOUBLE_EQ(c.position_demand_increments(), expected);
    EXPECT_EQ(c.following_error(), static_cast<std::int32_t>(expected) - 1000);
  }
  EXPECT_EQ(c.following_error_at_period_end(1390), 10);
  // At the last tick 300 increments of error: 300 x 2 pi / 4096 rad x 100 1/s = 46.0 rad/s demanded.
  EXPECT_NEAR(c.velocity_demand_radps(), 300 * 2 * std::numbers::pi / 4096 * 100.0, 1e-9);

  // Entering csp from csv at 5000: the ramp starts there.
  sp.mode = cia402::Mode::cyclic_sync_velocity;
  c.begin_period(sp, 5000);
  c.update_motion_loops(5000, 0.0, 8.0);
  sp.mode = cia402::Mode::cyclic_sync_position;
  sp.target_position = 5400;
  c.begin_period(sp, 5000);
  c.update_motion_loops(5000, 0.0, 8.0);
  EXPECT_DOUBLE_EQ(c.position_demand_increments(), 5000.0);

  CascadeConfig held = knee_cascade();
  held.interpolate_position = false;
  CascadeController h(held, ticks);
  h.reset(0);
  sp.target_position = 400;
  h.begin_period(sp, 0);
  h.update_motion_loops(0, 0.0, 8.0);
  EXPECT_DOUBLE_EQ(h.position_demand_increments(), 400.0);
}

// Second order: targets of a constant acceleration (steps 100, 200, 300: a bend of 100 increments per
// period) are followed along their parabola, and the velocity demand's feed-forward goes on across the
// SYNC without the linear ramp's step.
TEST(CascadeController, CspSecondOrderDemandFollowsTheParabola) {
  const TickCounts ticks = resolve_timing(LoopTiming{});
  CascadeConfig config = knee_cascade();
  config.second_order_interpolation = true;
  config.demand_velocity_feedforward = 1.0;
  config.gains.position_p_per_s = 0.0;  // the feed-forward alone: the demand's slope
  CascadeController c(config, ticks);
  c.reset(0);
  SetPoints sp;
  sp.mode = cia402::Mode::cyclic_sync_position;
  const double n = ticks.velocity_per_period;
  const double rad_per_increment = 2 * std::numbers::pi / 4096;
  double last_slope = 0.0;
  std::int64_t target = 0;
  for (int period = 1; period <= 3; ++period) {
    target += 100 * period;
    sp.target_position = static_cast<std::int32_t>(target);
    c.begin_period(sp, 0);
    for (int k = 0; k < ticks.velocity_per_period; ++k) {
      c.update_motion_loops(0, 0.0, 8.0);
      const double u = k / n;
      if (period == 1) {
        // Entering csp there is no step before to bend with: the first period's ramp is linear.
        EXPECT_NEAR(c.position_demand_increments(), 100.0 * u, 1e-9) << k;
        EXPECT_NEAR(c.velocity_demand_radps(), 100.0 * rad_per_increment / ticks.period_s, 1e-9) << k;
        continue;
      }
      // The parabola through the last three targets (the steps grow by 100 each period).
      const double prev = static_cast<double>(target - 100 * period);
      const double expected = prev + 100.0 * period * u + 0.5 * 100.0 * (u * u - u);
      EXPECT_NEAR(c.position_demand_increments(), expected, 1e-9) << period << " " << k;
      const double slope = (100.0 * period + 100.0 * (u - 0.5)) * rad_per_increment / ticks.period_s;
      EXPECT_NEAR(c.velocity_demand_radps(), slope, 1e-9);
      if (k == 0 && period == 3) {
        // across the SYNC the slope moves on by one tick's worth of the acceleration, not by a whole step
        EXPECT_NEAR(slope - last_slope, 100.0 / n * rad_per_increment / ticks.period_s, 1e-9);
      }
      last_slope = slope;
    }
  }
}

// csv with velocity interpolation: the demand ramps from the previous 60FFh to the new one over the
// period (entering csv, the first target at once); without it the target is held.
TEST(CascadeController, CsvDemandRampsFromThePreviousTarget) {
  const TickCounts ticks = resolve_timing(LoopTiming{});
  CascadeConfig config = knee_cascade();
  config.interpolate_velocity = true;
  CascadeController c(config, ticks);
  c.reset(0);
  SetPoints sp;
  sp.mode = cia402::Mode::cyclic_sync_velocity;
  sp.target_velocity = 100;
  c.begin_period(sp, 0);
  c.update_motion_loops(0, 0.0, 8.0);
  const double unit = c.velocity_demand_radps() / 100.0;  // rad/s per velocity unit
  ASSERT_GT(unit, 0.0);
  for (int k = 1; k < ticks.velocity_per_period; ++k) c.update_motion_loops(0, 0.0, 8.0);
  sp.target_velocity = 500;
  c.begin_period(sp, 0);
  for (int k = 0; k < ticks.velocity_per_period; ++k) {
    c.update_motion_loops(0, 0.0, 8.0);
    EXPECT_NEAR(c.velocity_demand_radps(), (100.0 + 400.0 * k / ticks.velocity_per_period) * unit, 1e-9) << k;
  }
  CascadeController held(knee_cascade(), ticks);
  held.reset(0);
  sp.target_velocity = 100;
  held.begin_period(sp, 0);
  held.update_motion_loops(0, 0.0, 8.0);
  sp.target_velocity = 500;
  held.begin_period(sp, 0);
  held.update_motion_loops(0, 0.0, 8.0);
  EXPECT_NEAR(held.velocity_demand_radps(), 500.0 * unit, 1e-9);
}

// Given the window 2000 and the time-out 10 ms (20 velocity ticks of 0.5 ms), when the error leaves the
// window and stays out, then the fault comes at the 21st tick outside (10 ms after the first); an error
// that returns inside restarts the count; 0xFFFFFFFF switches the check off.
// csp set-points holding `target`.
SetPoints csp_holding(std::int32_t target) {
  SetPoints sp;
  sp.mode = cia402::Mode::cyclic_sync_position;
  sp.target_position = target;
  return sp;
}

TEST(CascadeController, FollowingErrorWindowAndTimeOut) {
  const TickCounts ticks = resolve_timing(LoopTiming{});
  CascadeController c(knee_cascade(), ticks);
  c.reset(0);
  SetPoints sp = csp_holding(2001);
  c.begin_period(sp, 2001);  // entering csp at 2001: the ramp is flat at 2001
  int ticks_outside = 0;
  while (!c.following_error_fault()) {
    c.update_motion_loops(0, 0.0, 8.0);
    ++ticks_outside;
    if (ticks_outside % 4 == 0) c.begin_period(sp, 0);
    ASSERT_LT(ticks_outside, 100);
  }
  EXPECT_EQ(ticks_outside, 21);
  EXPECT_EQ(c.following_error(), 2001);

  c.clear_faults();
  EXPECT_FALSE(c.following_error_fault());
  for (int k = 0; k < 15; ++k) c.update_motion_loops(0, 0.0, 8.0);
  c.update_motion_loops(1, 0.0, 8.0);  // 2000: inside again
  for (int k = 0; k < 15; ++k) c.update_motion_loops(0, 0.0, 8.0);
  EXPECT_FALSE(c.following_error_fault());

  CascadeConfig off = knee_cascade();
  off.following_error.window_increments = kFollowingErrorCheckOff;
  CascadeController o(off, ticks);
  o.reset(0);
  sp.target_position = 2'000'000'000;
  o.begin_period(sp, 2'000'000'000);
  for (int k = 0; k < 100; ++k) o.update_motion_loops(0, 0.0, 8.0);
  EXPECT_FALSE(o.following_error_fault());
  EXPECT_EQ(o.following_error(), 2'000'000'000);
}

// 6065h / 6066h written later (by SDO, carried by the command) replace the configured ones from then on:
// 600 increments off stays within the default 2000 for good, and trips a 500 window after its 2 ms
// time-out (4 velocity ticks, the fault at the 5th).
TEST(CascadeController, FollowingErrorLimitsWrittenLaterTakeEffect) {
  CascadeController c(knee_cascade(), resolve_timing(LoopTiming{}));
  c.reset(600);
  c.begin_period(csp_holding(600), 600);
  for (int k = 0; k < 100; ++k) c.update_motion_loops(0, 0.0, 8.0);
  EXPECT_FALSE(c.following_error_fault());
  c.set_following_error_limits({.window_increments = 500, .timeout_ms = 2});
  int ticks_outside = 0;
  while (!c.following_error_fault() && ticks_outside < 100) {
    c.update_motion_loops(0, 0.0, 8.0);
    ++ticks_outside;
  }
  EXPECT_TRUE(c.following_error_fault());
  EXPECT_EQ(c.config().following_error.window_increments, 500u);
  EXPECT_EQ(ticks_outside, 5);
}

// cst: 6071h + 60B2h per mille of the rated 0.12 N m, over k_M: (400 + 100) / 1000 x 0.12 / 0.0293 =
// 2.048 A; clamped to the limit given.
TEST(CascadeController, CstCurrentDemandFromPerMille) {
  CascadeController c(knee_cascade(), resolve_timing(LoopTiming{}));
  c.reset(0);
  SetPoints sp;
  sp.mode = cia402::Mode::cyclic_sync_torque;
  sp.target_torque = 400;
  sp.torque_offset = 100;
  c.begin_period(sp, 0);
  EXPECT_NEAR(c.update_motion_loops(0, 0.0, 8.0), 0.5 * 0.12 / 0.0293, 1e-12);
  EXPECT_DOUBLE_EQ(c.update_motion_loops(0, 0.0, 1.5), 1.5);
  sp.mode = cia402::Mode::profile_position;  // not modelled: no current
  c.begin_period(sp, 0);
  EXPECT_DOUBLE_EQ(c.update_motion_loops(0, 0.0, 8.0), 0.0);
}

}  // namespace
}  // namespace legbench::emulator
