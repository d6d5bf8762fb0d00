// Warped motion: the chain rule applied to joints and hip matches numerical differentiation of the
// warped paths, and the settable hip clock extrapolates within a period.
#include <legbench/plant/warped_motion.h>

#include <gtest/gtest.h>

#include <legbench/plant/hip_trajectory.h>
#include <legbench/plant/trajectory.h>

namespace {

using namespace legbench::plant;

ViaPointTrajectory path(std::vector<ViaPoint> points) {
  return ViaPointTrajectory(std::move(points), TrajectoryMode::periodic_spline, 2.0);
}

TEST(WarpedMotion, JointAndHipDerivativesFollowTheChainRule) {
  const JointTrajectory joints(path({{0, 0.1}, {1.0, 0.9}, {2.0, 0.1}}), path({{0, 0}, {0.7, -0.3}, {2.0, 0}}),
                               path({{0, 0}, {1.2, 0.05}, {2.0, 0}}));
  const HipTrajectory hip(HipTrajectories{.x_m = path({{0, 0}, {1.0, 0.05}, {2.0, 0}}),
                                          .y_m = path({{0, 0}, {0.5, -0.04}, {2.0, 0}}),
                                          .thigh_rad = path({{0, 0.3}, {1.0, -0.2}, {2.0, 0.3}})});
  const TimeWarp warp(4.0, 0.6);
  constexpr double kDt = 1e-6;
  for (double t = 0.013; t < warp.run_duration_s(); t += 0.097) {
    const JointTrajectorySample a = warped(joints, warp.at(t)), b = warped(joints, warp.at(t + kDt));
    EXPECT_NEAR((b.q - a.q).norm() / kDt, a.qd.norm(), 1e-4) << t;
    EXPECT_LT(((b.q - a.q) / kDt - a.qd).norm(), 1e-4) << t;
    EXPECT_LT(((b.qd - a.qd) / kDt - a.qdd).norm(), 1e-3) << t;
    const HipState ha = warped(hip, warp.at(t)), hb = warped(hip, warp.at(t + kDt));
    EXPECT_NEAR((hb.thigh_rad - ha.thigh_rad) / kDt, ha.thigh_radps, 1e-4) << t;
    EXPECT_NEAR((hb.thigh_radps - ha.thigh_radps) / kDt, ha.thigh_radps2, 1e-3) << t;
    EXPECT_LT(((hb.position_m - ha.position_m) / kDt - ha.velocity_mps).norm(), 1e-4) << t;
  }
  EXPECT_EQ(warped(joints, warp.at(0.0)).qd.norm(), 0.0);  // at rest at the start
}

TEST(WarpedMotion, SettableHipClockExtrapolatesAndHoldsBeforeTheFirstSet) {
  const HipTrajectory hip(HipTrajectories{.thigh_rad = path({{0, 0.3}, {1.0, -0.2}, {2.0, 0.3}})});
  WarpedHipMotion follower(hip);
  EXPECT_DOUBLE_EQ(follower.at(5.0).thigh_rad, 0.3);
  EXPECT_EQ(follower.at(5.0).thigh_radps, 0.0);
  follower.set(10.0, WarpSample{0.5, 1.0, 0.0});
  EXPECT_NEAR(follower.at(10.002).thigh_rad, hip.at(0.502).thigh_rad, 1e-12);
  EXPECT_NEAR(follower.at(10.002).thigh_radps, hip.at(0.502).thigh_radps, 1e-12);
}

}  // namespace
