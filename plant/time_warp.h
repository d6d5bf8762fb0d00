#pragma once
// Scenario time from run time, so that the gait starts and ends at rest without a jump.
//
// A scenario's trajectory is periodic: at t = 0 its joints (and the hip) already move. Starting it at
// once would step the velocity demand; stopping it at the end, the same. So the gait runs on a warped
// clock tau(t): its rate d tau / dt rises from 0 to 1 over the lead-in L, stays 1, and falls back to 0
// over the last L, reaching the scenario's end D exactly:
//
//   rate(t) = t / L            0 <= t < L            tau = t^2 / (2 L)
//           = 1                L <= t < D            tau = t - L / 2
//           = (D + L - t) / L  D <= t <= D + L       tau = D - (D + L - t)^2 / (2 L)
//
// The run lasts D + L. Joint and hip references then follow by the chain rule:
//   q = q_s(tau), qd = rate q_s'(tau), qdd = rate_dot q_s'(tau) + rate^2 q_s''(tau),
// continuous in position and velocity, with finite steps in acceleration at the seams (1 / L).
// Needs D >= L (the lead-in and lead-out must not overlap).

#include <stdexcept>

namespace legbench::plant {

struct WarpSample {
  double tau_s = 0.0;         // scenario time
  double rate = 0.0;          // d tau / dt
  double rate_per_s = 0.0;    // d^2 tau / dt^2
};

class TimeWarp {
 public:
  // std::invalid_argument unless 0 < lead_s <= duration_s.
  TimeWarp(double scenario_duration_s, double lead_s);

  WarpSample at(double t_s) const noexcept;  // t < 0: the start; t > run_duration: the end, at rest
  double run_duration_s() const { return duration_s_ + lead_s_; }
  double scenario_duration_s() const { return duration_s_; }
  double lead_s() const { return lead_s_; }

 private:
  double duration_s_;
  double lead_s_;
};

}  // namespace legbench::plant
