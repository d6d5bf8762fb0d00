#pragma once
// Random states of the leg for the plant tests, from a seeded generator (the same sequence on every
// run): joint states in gait-like ranges, hip states in a hip-motion robot's range.

#include <numbers>
#include <random>

#include <legbench/plant/hip_motion.h>
#include <legbench/plant/leg_parameters.h>

namespace legbench::plant {

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

struct JointState {
  JointVector q, qd, qdd;
};

// Gait-like ranges: knee flexion -5..75 deg, ankle pf -30..25 deg, ankle ie -20..20 deg; speeds up to
// 7 / 5 / 2 rad/s; accelerations up to 60 / 40 / 20 rad/s^2.
inline JointState random_joint_state(std::mt19937_64& rng) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  JointState s;
  s.q = {uniform(rng, -5, 75) * kDeg, uniform(rng, -30, 25) * kDeg, uniform(rng, -20, 20) * kDeg};
  s.qd = {uniform(rng, -7, 7), uniform(rng, -5, 5), uniform(rng, -2, 2)};
  s.qdd = {uniform(rng, -60, 60), uniform(rng, -40, 40), uniform(rng, -20, 20)};
  return s;
}

// A hip-motion robot's range: hip within half a metre, thigh -25..35 deg, 1.5 m/s, 3 rad/s, 10 m/s^2,
// 30 rad/s^2.
inline HipState random_hip_state(std::mt19937_64& rng) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  HipState h;
  h.position_m = {uniform(rng, -0.5, 0.5), uniform(rng, 0.5, 1.2)};
  h.velocity_mps = {uniform(rng, -1.5, 1.5), uniform(rng, -1.5, 1.5)};
  h.acceleration_mps2 = {uniform(rng, -10, 10), uniform(rng, -10, 10)};
  h.thigh_rad = uniform(rng, -25, 35) * kDeg;
  h.thigh_radps = uniform(rng, -3, 3);
  h.thigh_radps2 = uniform(rng, -30, 30);
  return h;
}

}  // namespace legbench::plant
