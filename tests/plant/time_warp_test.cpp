// The gait's warped clock: rate 0 -> 1 -> 0, tau 0 -> D, continuous, and its derivatives consistent.
#include <legbench/plant/time_warp.h>

#include <stdexcept>

#include <gtest/gtest.h>

namespace {

using legbench::plant::TimeWarp;
using legbench::plant::WarpSample;

TEST(TimeWarp, StartsAndEndsAtRestAndCoversTheWholeScenario) {
  const TimeWarp warp(9.0, 0.5);
  EXPECT_DOUBLE_EQ(warp.run_duration_s(), 9.5);
  const WarpSample start = warp.at(0.0);
  EXPECT_EQ(start.tau_s, 0.0);
  EXPECT_EQ(start.rate, 0.0);
  const WarpSample end = warp.at(9.5);
  EXPECT_DOUBLE_EQ(end.tau_s, 9.0);
  EXPECT_EQ(end.rate, 0.0);
  EXPECT_DOUBLE_EQ(warp.at(100.0).tau_s, 9.0);
  EXPECT_DOUBLE_EQ(warp.at(-1.0).tau_s, 0.0);
  EXPECT_DOUBLE_EQ(warp.at(4.0).rate, 1.0);
  EXPECT_DOUBLE_EQ(warp.at(4.0).tau_s, 3.75);
}

TEST(TimeWarp, IsContinuousAndItsRateIsTheDerivative) {
  const TimeWarp warp(3.0, 0.8);
  constexpr double kDt = 1e-6;
  for (double t = 0.001; t < warp.run_duration_s(); t += 0.0137) {
    const WarpSample here = warp.at(t);
    const WarpSample next = warp.at(t + kDt);
    EXPECT_NEAR((next.tau_s - here.tau_s) / kDt, here.rate, 1e-5) << t;
    EXPECT_NEAR((next.rate - here.rate) / kDt, here.rate_per_s, 1e-5) << t;
    EXPECT_GE(here.rate, 0.0);
    EXPECT_LE(here.rate, 1.0);
  }
}

TEST(TimeWarp, RefusesALeadLongerThanTheScenario) {
  EXPECT_THROW(TimeWarp(1.0, 2.0), std::invalid_argument);
  EXPECT_THROW(TimeWarp(1.0, 0.0), std::invalid_argument);
}

}  // namespace
