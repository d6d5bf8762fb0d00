// One axis on a rigid inertia (no leg): the knee drive of drives.yaml moving J = 0.716 kg m^2 (the leg
// about the knee at q = 0) + 0.1666 kg m^2 (its own rotor and gearhead, the armature) = 0.883 kg m^2.
// csp step and sine tracking (with and without feed-forward), csv, cst, the following-error fault of a
// blocked joint, disabled behaviour, the encoder, the I^2 t derating.
//
// Knee units: 78643.2 increments per joint rad, 1152 rpm per joint rad/s, 1000 per mille = 0.12 N m at
// the motor; N = 120.637, eta = 0.729.

#include <legbench/drivers/emulator/drive_axis.h>

#include <gtest/gtest.h>

#include "tests/drivers/emulator/axis_commands.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <numbers>

#include <legbench/bench/config/drive_data.h>
#include <legbench/drivers/cia402/drive_units.h>
#include <legbench/plant/drive_parameters.h>

namespace legbench::emulator {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kKneeLegInertia = 0.716;  // kg m^2, joint_inertias_kgm2 of the default leg at q = 0

AxisConfig knee_config() { return make_axis_config(config::default_drive_data()[0], kKneeLegInertia); }

// A rigid inertia under the axis's torque and a load torque, integrated exactly over each plant step
// with the torque held (as the leg simulation holds it).
class InertiaRig {
 public:
  explicit InertiaRig(const AxisConfig& config, const LoopTiming& timing = {})
      : axis_(config, timing), inertia_(config.gear.rotor_inertia_kgm2 + kKneeLegInertia) {
    axis_.reset(sample());
  }

  void start(double q, double qd) {
    q_ = q;
    qd_ = qd;
    qdd_ = 0.0;
    axis_.reset(sample());
  }

  const AxisFeedback& period(const AxisCommand& command) {
    axis_.begin_period(command);
    const double dt = axis_.ticks().plant_dt_s;
    for (int s = 0; s < axis_.ticks().plant_steps_per_period; ++s) {
      torque_ = axis_.advance(sample());
      max_current_demand_ = std::max(max_current_demand_, std::abs(axis_.controller().current_demand_A()));
      if (blocked) continue;
      qdd_ = (torque_ + load_Nm) / inertia_;
      q_ += qd_ * dt + 0.5 * qdd_ * dt * dt;
      qd_ += qdd_ * dt;
    }
    t_ += axis_.ticks().period_s;
    return axis_.end_period(sample());
  }

  JointSample sample() const { return {q_, qd_, qdd_}; }
  double q() const { return q_; }
  double qd() const { return qd_; }
  double t() const { return t_; }
  double torque() const { return torque_; }  // of the latest plant step
  double inertia() const { return inertia_; }
  double max_current_demand() const { return max_current_demand_; }
  DriveAxis& axis() { return axis_; }

  double load_Nm = 0.0;
  bool blocked = false;

 private:
  DriveAxis axis_;
  double inertia_;
  double q_ = 0.0, qd_ = 0.0, qdd_ = 0.0, t_ = 0.0;
  double torque_ = 0.0;
  double max_current_demand_ = 0.0;
};

using test::csp;

// Given the knee at rest and enabled, when the target steps by 40 increments (0.03 deg, small enough
// that the current demand stays below the 8.52 A limit: the loops' linear response), then the joint
// settles within 2 increments of the target in 40 ms, overshooting by no more than 3 %.
TEST(DriveAxis, CspStepResponseSettlesWithoutOvershoot) {
  InertiaRig rig(knee_config());
  const cia402::DriveUnits& units = rig.axis().config().units;
  for (int k = 0; k < 10; ++k) rig.period(csp(0));
  const double t0 = rig.t();
  const int step = 40;
  double peak = 0.0, settled_at = -1.0;
  while (rig.t() < t0 + 0.2) {
    rig.period(csp(step));
    const double position = rig.q() * units.increments_per_joint_rad();
    peak = std::max(peak, position);
    if (std::abs(position - step) > 2.0) settled_at = -1.0;
    else if (settled_at < 0.0) settled_at = rig.t() - t0;
  }
  const double overshoot = (peak - step) / step;
  std::cout << "[ report ] knee csp step 40 inc: overshoot " << 100.0 * overshoot << " %, settled (+-2 inc) after "
            << 1e3 * settled_at << " ms, peak current demand " << rig.max_current_demand() << " A\n";
  EXPECT_LT(rig.max_current_demand(), 8.52);
  EXPECT_LT(overshoot, 0.03);
  EXPECT_GT(settled_at, 0.0);
  EXPECT_LT(settled_at, 0.040);
  EXPECT_LE(std::abs(rig.axis().feedback().following_error), 2);
}

// The trajectory of the sine tests: q = A sin(2 pi f t).
struct Sine {
  double amplitude_rad;
  double frequency_hz;
  double w() const { return 2.0 * kPi * frequency_hz; }
  double q(double t) const { return amplitude_rad * std::sin(w() * t); }
  double qd(double t) const { return amplitude_rad * w() * std::cos(w() * t); }
  double qdd(double t) const { return -amplitude_rad * w() * w() * std::sin(w() * t); }
};

struct Tracking {
  int max_following_error = 0;  // |60F4h| after the first second
  double max_joint_error_rad = 0.0;
};

// csp along the sine for 3 s from its own initial state. With feed-forward the master sends, for the
// period [t, t + T]: 60B1h = the ramp's slope (q(t + T) - q(t)) / T, 60B2h = the motor torque of the
// inertia's J qdd at mid-period through the train (plant::motor_torque_Nm). The following-error window is
// widened to 10000: without feed-forward, the start (the joint at 2.2 rad/s while the loops start from
// zero) passes 2000 for ~60 ms.
Tracking track_sine(const Sine& sine, bool feed_forward) {
  AxisConfig config = knee_config();
  config.following_error.window_increments = 10000;
  InertiaRig rig(config);
  const plant::DriveParameters drive = config::default_drive_data()[0];
  const cia402::DriveUnits& units = rig.axis().config().units;
  const double period = rig.axis().ticks().period_s;
  rig.start(sine.q(0.0), sine.qd(0.0));
  Tracking result;
  for (int k = 0; k < 1500; ++k) {
    const double t = k * period;
    AxisCommand command = csp(cia402::position_to_drive(units, sine.q(t + period)).value);
    if (feed_forward) {
      const double mid = t + 0.5 * period;
      command.set_points.velocity_offset =
          cia402::velocity_to_drive(units, (sine.q(t + period) - sine.q(t)) / period).value;
      const double motor_torque = plant::motor_torque_Nm(drive, rig.inertia() * sine.qdd(mid), sine.qd(mid));
      command.set_points.torque_offset = cia402::motor_torque_to_drive(units, motor_torque).value;
    }
    const AxisFeedback& f = rig.period(command);
    EXPECT_FALSE(f.faults.any()) << "at " << rig.t() << " s";
    if (rig.t() >= 1.0) {
      result.max_following_error = std::max(result.max_following_error, std::abs(f.following_error));
      result.max_joint_error_rad = std::max(result.max_joint_error_rad, std::abs(rig.q() - sine.q(rig.t())));
    }
  }
  return result;
}

// Given the knee following 20 deg at 1 Hz (2.19 rad/s, 13.8 rad/s^2 peaks), the following error without
// feed-forward is the position loop's velocity lag, qd / Kp = 2.19 x 78643 / 125.7 = 1371 increments;
// with the velocity and torque feed-forward it is cut to a few increments.
TEST(DriveAxis, CspSineFeedForwardReducesTheFollowingError) {
  const Sine sine{20.0 * kDeg, 1.0};
  const Tracking without = track_sine(sine, false);
  const Tracking with = track_sine(sine, true);
  std::cout << "[ report ] knee on its inertia, csp 20 deg 1 Hz: max |60F4h| " << without.max_following_error
            << " inc without feed-forward, " << with.max_following_error << " inc with (max joint error "
            << without.max_joint_error_rad / kDeg << " deg / " << with.max_joint_error_rad / kDeg << " deg)\n";
  EXPECT_NEAR(without.max_following_error, 1371, 60);
  EXPECT_LT(with.max_following_error, 20);
  EXPECT_LT(with.max_following_error * 20, without.max_following_error);
}

// Given csv at 1000 rpm against a 5 N m load, the velocity settles at 1000 rpm (the integrator takes the
// load: 5 N m / (eta N) = 0.0569 N m at the motor = 474 per mille).
TEST(DriveAxis, CsvTracksTheVelocity) {
  InertiaRig rig(knee_config());
  rig.load_Nm = -5.0;
  AxisCommand command;
  command.enabled = true;
  command.set_points.mode = cia402::Mode::cyclic_sync_velocity;
  command.set_points.target_velocity = 1000;
  AxisFeedback f;
  for (int k = 0; k < 250; ++k) f = rig.period(command);  // 0.5 s
  EXPECT_NEAR(f.velocity_actual, 1000, 1);
  EXPECT_NEAR(rig.qd(), 1000.0 / 1152.0, 1e-3);
  const double motor_torque = 5.0 / (0.729 * plant::total_ratio(config::default_drive_data()[0]));
  EXPECT_NEAR(f.torque_actual, motor_torque / 0.12 * 1000.0, 3);
  EXPECT_NEAR(f.current_actual_mA, motor_torque / 0.0293 * 1000.0, 20);
  EXPECT_EQ(f.following_error, 0);  // not csp
  // The offset adds: 1000 + 200 rpm.
  command.set_points.velocity_offset = 200;
  for (int k = 0; k < 100; ++k) f = rig.period(command);
  EXPECT_NEAR(f.velocity_actual, 1200, 1);
}

// Given cst at 500 per mille (0.06 N m at the motor, 2.048 A), the joint gets eta N 0.06 = 5.277 N m
// once it moves (the train losing 27 % as the motor drives), and the actual values report the
// commanded torque and current.
TEST(DriveAxis, CstProducesTheCommandedTorque) {
  InertiaRig rig(knee_config());
  AxisCommand command;
  command.enabled = true;
  command.set_points.mode = cia402::Mode::cyclic_sync_torque;
  command.set_points.target_torque = 500;
  AxisFeedback f;
  for (int k = 0; k < 100; ++k) f = rig.period(command);  // 0.2 s: qd ~ 1.2 rad/s
  const double n = plant::total_ratio(config::default_drive_data()[0]);
  EXPECT_NEAR(rig.torque(), 0.729 * n * 0.06, 1e-3);
  EXPECT_EQ(f.torque_actual, 500);
  EXPECT_NEAR(f.current_actual_mA, 2048, 1);
  EXPECT_NEAR(rig.qd(), 0.2 * 0.729 * n * 0.06 / rig.inertia(), 0.01);
  // And on a blocked joint (standstill: the blend transmits the lossless N tau).
  InertiaRig blocked(knee_config());
  blocked.blocked = true;
  for (int k = 0; k < 20; ++k) f = blocked.period(command);
  EXPECT_NEAR(blocked.torque(), n * 0.06, 1e-3);
  EXPECT_EQ(f.torque_actual, 500);
}

// Given a blocked joint in csp with the target running away at 100 increments per period (25 per
// velocity tick), the error first exceeds the 2000-increment window at velocity tick 81 (2025); after
// the 10 ms time-out (20 more ticks, tick 101, in period 26) the following-error fault is set, and stays
// until cleared. Nothing else trips.
TEST(DriveAxis, BlockedJointTripsTheFollowingErrorFault) {
  InertiaRig rig(knee_config());
  rig.blocked = true;
  int fault_period = 0;
  for (int k = 1; k <= 40; ++k) {
    const AxisFeedback& f = rig.period(csp(100 * k));
    if (f.faults.following_error && fault_period == 0) fault_period = k;
    EXPECT_FALSE(f.faults.over_current);
    EXPECT_FALSE(f.faults.over_temperature);
    if (k == 40) {
      EXPECT_EQ(f.following_error, 4000);
    }
  }
  EXPECT_EQ(fault_period, 26);
  EXPECT_TRUE(rig.axis().feedback().faults.following_error);
  rig.axis().clear_faults();
  EXPECT_FALSE(rig.axis().feedback().faults.any());

  // The same with the joint free but loaded far beyond the drive (250 N m against ~49 N m driving and
  // ~92 N m braking at the 19 A output current limit): the motor loses, the error grows, the fault comes.
  InertiaRig loaded(knee_config());
  loaded.load_Nm = -250.0;
  bool faulted = false;
  for (int k = 0; k < 100 && !faulted; ++k) faulted = loaded.period(csp(0)).faults.following_error;
  EXPECT_TRUE(faulted);
}

// Given the joint coasting at 1 rad/s with the axis disabled, no current flows and no torque acts; the
// actual values still report the motion. Enabling in csp with the target at the actual position takes
// over without a jump.
TEST(DriveAxis, DisabledIsFreeAndEnablingDoesNotJump) {
  InertiaRig rig(knee_config());
  rig.start(0.3, 1.0);
  const cia402::DriveUnits& units = rig.axis().config().units;
  AxisFeedback f;
  for (int k = 0; k < 10; ++k) {
    f = rig.period(AxisCommand{});
    EXPECT_DOUBLE_EQ(rig.torque(), 0.0);
  }
  EXPECT_EQ(f.current_actual_mA, 0);
  EXPECT_EQ(f.torque_actual, 0);
  EXPECT_NEAR(rig.qd(), 1.0, 1e-12);
  EXPECT_EQ(f.velocity_actual, 1152);
  EXPECT_EQ(f.position_actual, cia402::position_to_drive(units, rig.q()).value);
  EXPECT_EQ(f.position_actual, std::lround((0.3 + 10 * 2e-3) * 78643.2));
  // Enable: the master sends the actual position and velocity (CiA 402 bring-up), the drive holds the motion.
  for (int k = 0; k < 20; ++k) {
    const std::int32_t next = cia402::position_to_drive(units, rig.q() + rig.qd() * 2e-3).value;
    f = rig.period(csp(next, 1152));
    EXPECT_LT(std::abs(f.following_error), 30) << k;
  }
  EXPECT_NEAR(rig.qd(), 1.0, 0.01);
}

// Given backlash, the motor encoder reads the motor's side of the play: resting on the negative side it
// counts half the play below the joint.
TEST(DriveAxis, EncoderReadsTheMotorSideOfThePlay) {
  AxisConfig config = knee_config();
  config.gear.backlash_rad = 0.2 * kDeg;
  DriveAxis axis(config, LoopTiming{});
  axis.reset(JointSample{0.5, 0.0, 0.0}, -1);
  EXPECT_EQ(axis.feedback().position_actual, std::lround((0.5 - 0.1 * kDeg) * 78643.2));
  EXPECT_EQ(axis.encoder_count(0.5), axis.feedback().position_actual);
}

// The emulated drive limits its current to the drive data's output current limit (3001h:02), and trips
// on over-current only above what its loop then lets through.
TEST(DriveAxis, CurrentLimitIsTheDriveDataOutputCurrentLimit) {
  const auto& drives = config::default_drive_data();
  const AxisConfig knee = make_axis_config(drives[0], kKneeLegInertia);
  EXPECT_DOUBLE_EQ(knee.motor.peak_current_A, 19.0);
  EXPECT_DOUBLE_EQ(knee.motor.continuous_current_A, 4.26);
  EXPECT_GT(knee.motor.over_current_trip_A, knee.motor.peak_current_A);
  const AxisConfig ankle_ie = make_axis_config(drives[2], 0.01);
  EXPECT_DOUBLE_EQ(ankle_ie.motor.peak_current_A, 2.0 * 4.26);
}

// The limit in force is the object dictionary's 3001h:02, as the command carries it each period (0: the
// last one stays): 10 A written, the current holds 10 A on a blocked joint asked for more in cst.
TEST(DriveAxis, TheWrittenOutputCurrentLimitHoldsTheCurrent) {
  InertiaRig rig(knee_config());
  rig.blocked = true;
  AxisCommand command;
  command.enabled = true;
  command.set_points.mode = cia402::Mode::cyclic_sync_torque;
  command.set_points.target_torque = 3000;  // 3 x the rated torque: 12.3 A
  command.output_current_limit_A = 10.0;
  AxisFeedback f = rig.period(command);
  for (int k = 0; k < 20; ++k) f = rig.period(command);
  EXPECT_NEAR(f.current_actual_mA, 10000, 5);
  command.output_current_limit_A = 19.0;  // written again, the drive data's: the 12.3 A asked, all of it
  for (int k = 0; k < 20; ++k) f = rig.period(command);
  EXPECT_NEAR(f.current_actual_mA, 12300, 150);
}

// 6072h, as the command carries it: the motor torque, and so the current, held within it in every mode.
// cst asks for 3 x the rated torque (12.3 A) on a blocked knee: 500 per mille holds 0.5 x 0.12 N m /
// 0.0293 N m/A = 2.05 A; in csp, a target 0.1 rad away (the loop wants the full current), the same.
TEST(DriveAxis, TheWrittenMaxTorqueHoldsTheCurrentInEveryMode) {
  constexpr double kHalfRatedTorque_mA = 0.5 * 0.12 / 0.0293 * 1e3;
  for (const cia402::Mode mode : {cia402::Mode::cyclic_sync_torque, cia402::Mode::cyclic_sync_position}) {
    InertiaRig rig(knee_config());
    rig.blocked = true;
    AxisCommand command;
    command.enabled = true;
    command.set_points.mode = mode;
    command.set_points.target_torque = 3000;
    command.set_points.target_position = 7864;  // 0.1 rad at the joint
    command.max_torque_permille = 500;
    AxisFeedback f = rig.period(command);
    for (int k = 0; k < 20; ++k) f = rig.period(command);
    EXPECT_NEAR(std::abs(f.current_actual_mA), kHalfRatedTorque_mA, 5) << cia402::to_string(mode);
    command.max_torque_permille.reset();  // none: the current limit only
    for (int k = 0; k < 20; ++k) f = rig.period(command);
    EXPECT_GT(std::abs(f.current_actual_mA), 3.0 * kHalfRatedTorque_mA) << cia402::to_string(mode);
  }
}

// 6065h / 6066h, as the command carries them, are the axis's window and time-out: a blocked knee asked
// 0.1 rad on trips after the 10 ms of the axis config's time-out, and after 2 ms when 2 ms is written.
TEST(DriveAxis, TheWrittenFollowingErrorLimitsAreTheAxissOwn) {
  const auto periods_to_fault = [](std::optional<FollowingErrorLimits> written) {
    InertiaRig rig(knee_config());
    rig.blocked = true;
    AxisCommand command;
    command.enabled = true;
    command.set_points.mode = cia402::Mode::cyclic_sync_position;
    command.set_points.target_position = 7864;  // 0.1 rad at the joint, far outside the window
    command.following_error = written;
    int periods = 0;
    while (!rig.period(command).faults.following_error && periods < 100) ++periods;
    return periods;
  };
  const int configured = periods_to_fault(std::nullopt);
  const int written = periods_to_fault(FollowingErrorLimits{.window_increments = 2000, .timeout_ms = 2});
  EXPECT_LT(configured, 100);
  EXPECT_LT(written, configured) << "2 ms written against the configured 10 ms";
}

// Given cst demanding beyond the peak on a blocked joint, the current holds the 8.52 A limit until the
// winding reaches 155 degC (the axis latches over-temperature), then the drive derates to the continuous
// 4.26 A, which holds the winding at its limit.
TEST(DriveAxis, OverTemperatureDeratesToTheContinuousCurrent) {
  plant::DriveParameters factory = config::default_drive_data()[0];
  factory.output_current_limit_A = 0.0;  // the EPOS4's factory limit, 2 x nominal = 8.52 A
  InertiaRig rig(make_axis_config(factory, kKneeLegInertia));
  rig.blocked = true;
  AxisCommand command;
  command.enabled = true;
  command.set_points.mode = cia402::Mode::cyclic_sync_torque;
  command.set_points.target_torque = 3000;
  AxisFeedback f = rig.period(command);
  for (int k = 0; k < 50; ++k) f = rig.period(command);
  EXPECT_NEAR(f.current_actual_mA, 8520, 5);
  int periods = 50;
  while (!f.faults.over_temperature && periods < 500'000) {
    f = rig.period(command);
    ++periods;
  }
  std::cout << "[ report ] knee blocked at the 8.52 A peak: over-temperature after " << periods * 2e-3 << " s\n";
  EXPECT_TRUE(f.derated);
  EXPECT_GT(periods * 2e-3, 60.0);
  EXPECT_LT(periods * 2e-3, 300.0);
  for (int k = 0; k < 100; ++k) f = rig.period(command);
  EXPECT_NEAR(f.current_actual_mA, 4260, 5);
  EXPECT_NEAR(f.winding_C, 155.0, 1.0);
  EXPECT_FALSE(f.faults.over_current);
}

}  // namespace
}  // namespace legbench::emulator
