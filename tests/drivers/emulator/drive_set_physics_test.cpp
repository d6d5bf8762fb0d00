// The three drives of drives.yaml on the Simbody leg (fixed hip, no ground): holding the leg against
// gravity, csp sine tracking per joint with and without feed-forward from Newton-Euler (the master's
// side, converted with cia402/drive_units.h), the plant stepped at the velocity-loop rate vs once per
// period, and determinism.

#include <legbench/drivers/emulator/drive_set_physics.h>

#include <gtest/gtest.h>

#include "tests/drivers/emulator/axis_commands.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <numbers>
#include <optional>
#include <utility>

#include <legbench/bench/config/drive_data.h>
#include <legbench/drivers/cia402/drive_units.h>
#include <legbench/plant/drive_parameters.h>
#include <legbench/plant/newton_euler.h>

namespace legbench::emulator {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
using plant::JointVector;

TEST(DriveSetPhysics, AxisConfigsFromTheLegsInertia) {
  const JointVector inertia = joint_inertias_kgm2(plant::LegParameters{}, JointVector::Zero());
  EXPECT_NEAR(inertia[0], 0.716, 1e-3);
  EXPECT_NEAR(inertia[1], 0.0561, 1e-4);
  EXPECT_NEAR(inertia[2], 0.000268, 1e-6);
  const AxisConfigs axes = make_axis_configs(config::default_drive_data(), plant::LegParameters{});
  // Velocity gain w_v (J_r + J_leg) / (N^2 k_M): knee 1.30, ankle_pf 0.328, ankle_ie 0.248 A s/rad.
  EXPECT_NEAR(axes[0].gains.velocity_p_As_per_rad, 1.30, 0.01);
  EXPECT_NEAR(axes[1].gains.velocity_p_As_per_rad, 0.328, 0.002);
  EXPECT_NEAR(axes[2].gains.velocity_p_As_per_rad, 0.248, 0.002);
  for (const AxisConfig& a : axes) EXPECT_NEAR(a.gains.position_p_per_s, 2 * kPi * 20, 1e-9);
}

// The set with default options on the default leg.
struct Bench {
  explicit Bench(const DriveSetOptions& options = {}, std::uint32_t window = 2000, const LoopBandwidths& bw = {})
      : drives(config::default_drive_data()), configs(make_axis_configs(drives, plant::LegParameters{}, bw)) {
    for (AxisConfig& c : configs) c.following_error.window_increments = window;
    set.emplace(plant::LegParameters{}, configs, hip, options);
  }
  const cia402::DriveUnits& units(int i) const { return configs[i].units; }

  plant::DriveSet drives;
  AxisConfigs configs;
  plant::FixedHip hip;
  std::optional<DriveSetPhysics> set;
};

using test::csp;

// Given the leg at knee 30 deg, ankle_pf -10 deg, ankle_ie 5 deg, when the three axes hold those
// positions in csp without feed-forward, then the velocity integrators take the gravity load: after
// 0.5 s the errors are within 2 increments and the torques on the joints are Newton-Euler's gravity
// torques, which the drives report (6077h) as tau / N per mille of 0.12 N m (at standstill the train
// transmits losslessly).
TEST(DriveSetPhysics, HoldsTheLegAgainstGravity) {
  Bench bench;
  DriveSetPhysics& set = *bench.set;
  const JointVector q0(30 * kDeg, -10 * kDeg, 5 * kDeg);
  set.reset(q0, JointVector::Zero());
  AxisCommands commands;
  for (int i = 0; i < kAxisCount; ++i) commands[i] = csp(cia402::position_to_drive(bench.units(i), q0[i]).value);
  for (int k = 0; k < 250; ++k) set.step(commands);
  const JointVector gravity = plant::newton_euler_torques(set.model(), set.plant_state().q, JointVector::Zero(),
                                                          JointVector::Zero());
  std::cout << "[ report ] holding: gravity " << gravity.transpose() << " N m, applied "
            << set.plant_state().applied_torque_Nm.transpose() << " N m\n";
  for (int i = 0; i < kAxisCount; ++i) {
    const AxisFeedback& f = set.feedback()[i];
    EXPECT_LE(std::abs(f.following_error), 2) << i;
    EXPECT_FALSE(f.faults.any()) << i;
    EXPECT_NEAR(set.plant_state().applied_torque_Nm[i], gravity[i], 0.01 * std::abs(gravity[i]) + 0.02) << i;
    const double permille = gravity[i] / plant::total_ratio(bench.drives[i]) / 0.12 * 1000.0;
    EXPECT_NEAR(f.torque_actual, permille, 0.02 * std::abs(permille) + 3) << i;
  }
  EXPECT_GT(std::abs(gravity[0]), 3.0);  // a real load on the knee
}

// Given the leg at knee 30 deg, ankle_pf -10 deg and every power stage off, when 0.3 s pass, then
// without holding brakes the leg falls under gravity (the knee swings by degrees), and with them
// (DriveSetOptions::holding_brakes) each joint stays within 0.1 deg of where it was; an enabled axis
// is free again: holding the pose in csp, its brake no longer closed.
TEST(DriveSetPhysics, HoldingBrakesKeepAnUnpoweredLegWhereItStood) {
  const JointVector q0(30 * kDeg, -10 * kDeg, 5 * kDeg);
  const AxisCommands off{};
  const auto moved_after = [&](bool brakes) {
    DriveSetOptions options;
    options.holding_brakes = brakes;
    Bench bench(options);
    bench.set->reset(q0, JointVector::Zero());
    for (int k = 0; k < 150; ++k) bench.set->step(off);
    return JointVector((bench.set->plant_state().q - q0).cwiseAbs());
  };
  const JointVector falling = moved_after(false);
  const JointVector held = moved_after(true);
  std::cout << "[ report ] 0.3 s unpowered: moved " << (falling / kDeg).transpose() << " deg without brakes, "
            << (held / kDeg).transpose() << " deg with\n";
  EXPECT_GT(falling[0], 2 * kDeg);
  for (int i = 0; i < kAxisCount; ++i) EXPECT_LT(held[i], 0.1 * kDeg) << i;

  DriveSetOptions options;
  options.holding_brakes = true;
  Bench bench(options);
  DriveSetPhysics& set = *bench.set;
  set.reset(q0, JointVector::Zero());
  set.step(off);
  EXPECT_TRUE(set.holding_brake_closed(0));
  AxisCommands hold;
  for (int i = 0; i < kAxisCount; ++i) hold[i] = csp(cia402::position_to_drive(bench.units(i), q0[i]).value);
  set.step(hold);
  for (int i = 0; i < kAxisCount; ++i) EXPECT_FALSE(set.holding_brake_closed(i)) << i;
}

struct JointSine {
  double offset_rad, amplitude_rad;
  double q(double t) const { return offset_rad + amplitude_rad * std::sin(2 * kPi * t); }
  double qd(double t) const { return amplitude_rad * 2 * kPi * std::cos(2 * kPi * t); }
  double qdd(double t) const { return -amplitude_rad * 4 * kPi * kPi * std::sin(2 * kPi * t); }
};

// knee 30 +- 20 deg, ankle_pf +-10 deg, ankle_ie +-10 deg, all at 1 Hz.
constexpr std::array<JointSine, kAxisCount> kSines{{{30 * kDeg, 20 * kDeg}, {0.0, 10 * kDeg}, {0.0, 10 * kDeg}}};

enum class FeedForward { none, velocity, velocity_and_torque };

struct Tracking {
  std::array<int, kAxisCount> max_following_error{};  // |60F4h|, after the first second
  std::array<double, kAxisCount> max_joint_error_deg{};
  std::array<double, kAxisCount> rms_following_error{};
  bool faulted = false;
};

// 3 s of csp along the sines from their initial state. For the period [t, t + T] the master sends the
// target q(t + T); with feed-forward 60B1h = (q(t + T) - q(t)) / T and 60B2h = the motor torque of
// Newton-Euler's joint torque at mid-period (on the set's model: the leg with the drives' armature),
// through plant::motor_torque_Nm, in per mille.
Tracking track(FeedForward ff, const DriveSetOptions& options = {}, const LoopBandwidths& bandwidths = {}) {
  Bench bench(options, 20000, bandwidths);  // window widened: without feed-forward the start-up passes 2000
  DriveSetPhysics& set = *bench.set;
  const double period = set.ticks().period_s;
  JointVector q0, qd0;
  for (int i = 0; i < kAxisCount; ++i) {
    q0[i] = kSines[i].q(0.0);
    qd0[i] = kSines[i].qd(0.0);
  }
  set.reset(q0, qd0);
  Tracking result;
  const int periods = static_cast<int>(std::lround(3.0 / period));
  for (int k = 0; k < periods; ++k) {
    const double t = k * period, mid = t + 0.5 * period;
    JointVector q, qd, qdd;
    for (int i = 0; i < kAxisCount; ++i) {
      q[i] = kSines[i].q(mid);
      qd[i] = kSines[i].qd(mid);
      qdd[i] = kSines[i].qdd(mid);
    }
    const JointVector tau = plant::newton_euler_torques(set.model(), q, qd, qdd);
    AxisCommands commands;
    for (int i = 0; i < kAxisCount; ++i) {
      const cia402::DriveUnits& u = bench.units(i);
      commands[i] = csp(cia402::position_to_drive(u, kSines[i].q(t + period)).value);
      if (ff != FeedForward::none) {
        commands[i].set_points.velocity_offset =
            cia402::velocity_to_drive(u, (kSines[i].q(t + period) - kSines[i].q(t)) / period).value;
      }
      if (ff == FeedForward::velocity_and_torque) {
        commands[i].set_points.torque_offset =
            cia402::motor_torque_to_drive(u, plant::motor_torque_Nm(bench.drives[i], tau[i], qd[i])).value;
      }
    }
    const AxisFeedbacks& f = set.step(commands);
    const double now = set.plant_state().t_s;
    for (int i = 0; i < kAxisCount; ++i) {
      result.faulted = result.faulted || f[i].faults.any();
      if (now < 1.0) continue;
      result.max_following_error[i] = std::max(result.max_following_error[i], std::abs(f[i].following_error));
      result.rms_following_error[i] += static_cast<double>(f[i].following_error) * f[i].following_error;
      result.max_joint_error_deg[i] =
          std::max(result.max_joint_error_deg[i], std::abs(set.plant_state().q[i] - kSines[i].q(now)) / kDeg);
    }
  }
  for (double& r : result.rms_following_error) r = std::sqrt(r / (periods - static_cast<int>(1.0 / period)));
  return result;
}

void report(const char* name, const Tracking& r) {
  std::cout << "[ report ] " << name << ": max |60F4h| knee " << r.max_following_error[0] << ", ankle_pf "
            << r.max_following_error[1] << ", ankle_ie " << r.max_following_error[2]
            << " inc; max joint error " << r.max_joint_error_deg[0] << ", " << r.max_joint_error_deg[1] << ", "
            << r.max_joint_error_deg[2] << " deg; rms 60F4h " << r.rms_following_error[0] << ", "
            << r.rms_following_error[1] << ", " << r.rms_following_error[2] << " inc\n";
}

// Without feed-forward the error is the position loop's velocity lag, qd_max c N / (2 pi Kp): knee
// 2.19 rad/s x 78643 / 125.7 = 1371, ankle_pf 1.10 x 78643 / 125.7 = 686, ankle_ie 1.10 x 39114 /
// 125.7 = 341 increments. With the velocity (60B1h) and Newton-Euler torque (60B2h) feed-forward a few
// increments are left: the encoder's quantisation (the position loop acts on whole counts) and the
// torque held over each 0.5 ms plant step. Bounds: knee 10, ankle_pf 8, ankle_ie 5 increments
// (measured 4, 3, 1). At the default 100 Hz velocity loop the velocity feed-forward alone reaches the
// same floor (measured 3, 2, 1): the loop's integral takes 1 Hz inertia and gravity torques with no
// visible error. The next test shows the torque feed-forward's share on a softer loop.
TEST(DriveSetPhysics, CspSineTrackingOnTheLegWithNewtonEulerFeedForward) {
  const Tracking none = track(FeedForward::none);
  const Tracking velocity = track(FeedForward::velocity);
  const Tracking both = track(FeedForward::velocity_and_torque);
  report("leg, csp sines 1 Hz, no feed-forward", none);
  report("leg, csp sines 1 Hz, velocity feed-forward", velocity);
  report("leg, csp sines 1 Hz, velocity + torque feed-forward", both);
  EXPECT_FALSE(none.faulted);
  EXPECT_FALSE(velocity.faulted);
  EXPECT_FALSE(both.faulted);
  const std::array<int, kAxisCount> lag{1371, 686, 341};
  const std::array<int, kAxisCount> bound{10, 8, 5};
  for (int i = 0; i < kAxisCount; ++i) {
    EXPECT_NEAR(none.max_following_error[i], lag[i], 0.05 * lag[i]) << i;
    EXPECT_LT(both.max_following_error[i], bound[i]) << i;
    EXPECT_LT(velocity.max_following_error[i], bound[i]) << i;
    EXPECT_LT(both.max_following_error[i] * 50, none.max_following_error[i]) << i;
  }
}

// On a velocity loop tuned five times softer (20 Hz, position 4 Hz) the velocity feed-forward alone
// leaves the loop to make the torque from a velocity error (measured max 72, 117, 20 increments); the
// Newton-Euler torque feed-forward takes that work off it (14, 13, 4).
TEST(DriveSetPhysics, TorqueFeedForwardCarriesTheDynamicsOnASofterLoop) {
  LoopBandwidths soft;
  soft.velocity_radps = 2 * kPi * 20;
  soft.position_radps = 2 * kPi * 4;
  const Tracking velocity = track(FeedForward::velocity, {}, soft);
  const Tracking both = track(FeedForward::velocity_and_torque, {}, soft);
  report("leg, soft loops, velocity feed-forward", velocity);
  report("leg, soft loops, velocity + torque feed-forward", both);
  for (int i = 0; i < kAxisCount; ++i) {
    EXPECT_LT(both.max_following_error[i] * 3, velocity.max_following_error[i]) << i;
    EXPECT_LT(both.rms_following_error[i] * 3, velocity.rms_following_error[i]) << i;
  }
  EXPECT_LT(both.max_following_error[0], 25);
}

// Given the leg held at a pose, when every target steps by 40 increments (small enough for the loops'
// linear range), then each joint settles within 2 increments in 40 ms and overshoots by less than 5 %:
// the gains designed on each joint's inertia at q = 0 are well damped on the coupled leg.
TEST(DriveSetPhysics, SmallCspStepsOnTheLegSettle) {
  Bench bench;
  DriveSetPhysics& set = *bench.set;
  const JointVector q0(30 * kDeg, -10 * kDeg, 5 * kDeg);
  set.reset(q0, JointVector::Zero());
  std::array<std::int32_t, kAxisCount> start{};
  AxisCommands commands;
  for (int i = 0; i < kAxisCount; ++i) {
    start[i] = cia402::position_to_drive(bench.units(i), q0[i]).value;
    commands[i] = csp(start[i]);
  }
  for (int k = 0; k < 250; ++k) set.step(commands);  // the integrators take gravity
  for (int i = 0; i < kAxisCount; ++i) commands[i] = csp(start[i] + 40);
  std::array<double, kAxisCount> peak{}, settled{-1, -1, -1};
  for (int k = 1; k <= 100; ++k) {
    set.step(commands);
    for (int i = 0; i < kAxisCount; ++i) {
      const double moved = set.plant_state().q[i] * bench.units(i).increments_per_joint_rad() -
                           q0[i] * bench.units(i).increments_per_joint_rad();
      peak[i] = std::max(peak[i], moved);
      if (std::abs(moved - 40.0) > 2.0) settled[i] = -1;
      else if (settled[i] < 0) settled[i] = k * 2e-3;
    }
  }
  for (int i = 0; i < kAxisCount; ++i) {
    std::cout << "[ report ] leg csp step 40 inc, " << plant::kJointNames[i] << ": overshoot "
              << 100.0 * (peak[i] - 40.0) / 40.0 << " %, settled (+-2 inc) after " << 1e3 * settled[i] << " ms\n";
    EXPECT_LT(peak[i], 40.0 * 1.05) << i;
    EXPECT_GT(settled[i], 0.0) << i;
    EXPECT_LT(settled[i], 0.040) << i;
  }
}

// Stepping the plant once per 2 ms period with the period's mean torque (the loops then see the joint
// state held for 2 ms) tracks worse than stepping it at the velocity-loop rate: the reason for the default.
TEST(DriveSetPhysics, PlantStepsAtTheVelocityLoopRateTrackBetter) {
  DriveSetOptions held;
  held.timing.plant_steps_per_period = 1;
  const Tracking coarse = track(FeedForward::velocity_and_torque, held);
  const Tracking fine = track(FeedForward::velocity_and_torque);
  report("leg, csp sines, plant once per period", coarse);
  report("leg, csp sines, plant at the velocity-loop rate", fine);
  EXPECT_LT(fine.max_following_error[0], coarse.max_following_error[0]);
}

// The same commands from the same reset give the same trajectory, bit for bit.
TEST(DriveSetPhysics, Deterministic) {
  const auto run = [] {
    Bench bench;
    DriveSetPhysics& set = *bench.set;
    set.reset(JointVector(0.4, 0.1, -0.05), JointVector::Zero());
    AxisCommands commands;
    for (int k = 0; k < 200; ++k) {
      for (int i = 0; i < kAxisCount; ++i) {
        commands[i] = csp(cia402::position_to_drive(bench.units(i), 0.2 * std::sin(0.01 * k) + 0.1 * i).value);
      }
      set.step(commands);
    }
    return std::pair{set.plant_state().q, set.feedback()[0].current_instant_mA};
  };
  const auto a = run(), b = run();
  EXPECT_EQ(a.first[0], b.first[0]);
  EXPECT_EQ(a.first[1], b.first[1]);
  EXPECT_EQ(a.first[2], b.first[2]);
  EXPECT_EQ(a.second, b.second);
}

// The plant is stepped exactly one interpolation period per step(), in plant steps of period / P.
TEST(DriveSetPhysics, StepsOnePeriod) {
  Bench bench;
  DriveSetPhysics& set = *bench.set;
  EXPECT_DOUBLE_EQ(set.simulation().options().dt_s, 5e-4);
  set.reset(JointVector::Zero(), JointVector::Zero(), 1.0);
  set.step(AxisCommands{});
  EXPECT_NEAR(set.plant_state().t_s, 1.002, 1e-12);
  // Disabled: no torque; the leg falls under gravity from q = 0 (holding it there takes -3.3 N m at the
  // knee: gravity flexes it).
  EXPECT_DOUBLE_EQ(set.joint_torques_Nm().norm(), 0.0);
  EXPECT_GT(set.plant_state().qd[0], 0.0);
  EXPECT_EQ(set.feedback()[0].velocity_actual,
            cia402::velocity_to_drive(bench.units(0), set.plant_state().q[0] / 2e-3).value);
}

}  // namespace
}  // namespace legbench::emulator
