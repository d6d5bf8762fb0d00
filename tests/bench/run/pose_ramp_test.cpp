// The rest-to-rest ramp between poses: ends at rest on the target, never faster than the limits.
#include <legbench/bench/run/pose_ramp.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace {

using legbench::bench::PoseRamp;
using legbench::plant::JointVector;

TEST(PoseRamp, DurationIsSetByTheSlowestJointAtItsSpeedLimit) {
  const PoseRamp ramp(JointVector(0.0, 0.0, 0.0), JointVector(1.0, -0.2, 0.05), JointVector(0.5, 0.5, 0.5), 0.1);
  EXPECT_DOUBLE_EQ(ramp.duration_s(), 15.0 / 8.0 * 1.0 / 0.5);
  double peak = 0.0;
  for (double t = 0.0; t <= ramp.duration_s(); t += 0.001) peak = std::max(peak, std::abs(ramp.at(t).qd[0]));
  EXPECT_NEAR(peak, 0.5, 1e-4);
}

TEST(PoseRamp, StartsAndEndsAtRestAndIsDifferentiable) {
  const JointVector from(0.1, 0.2, -0.1), to(0.5, -0.3, 0.2);
  const PoseRamp ramp(from, to, JointVector(1.0, 1.0, 1.0), 0.5);
  EXPECT_TRUE(ramp.at(0.0).q.isApprox(from));
  EXPECT_TRUE(ramp.at(ramp.duration_s()).q.isApprox(to));
  EXPECT_EQ(ramp.at(0.0).qd.norm(), 0.0);
  EXPECT_LT(ramp.at(ramp.duration_s()).qd.norm(), 1e-12);
  EXPECT_TRUE(ramp.at(-5.0).q.isApprox(from));
  EXPECT_TRUE(ramp.at(std::numeric_limits<double>::quiet_NaN()).q.isApprox(from));
  EXPECT_TRUE(ramp.at(1e9).q.isApprox(to));
  constexpr double kDt = 1e-6;
  for (double t = 0.01; t < ramp.duration_s(); t += 0.031) {
    EXPECT_NEAR((ramp.at(t + kDt).q[1] - ramp.at(t).q[1]) / kDt, ramp.at(t).qd[1], 1e-5);
    EXPECT_NEAR((ramp.at(t + kDt).qd[1] - ramp.at(t).qd[1]) / kDt, ramp.at(t).qdd[1], 1e-4);
  }
}

TEST(PoseRamp, ShortMovesTakeTheMinimumDuration) {
  const PoseRamp ramp(JointVector::Zero(), JointVector::Zero(), JointVector(1.0, 1.0, 1.0), 0.25);
  EXPECT_DOUBLE_EQ(ramp.duration_s(), 0.25);
  EXPECT_THROW(PoseRamp(JointVector::Zero(), JointVector::Zero(), JointVector(1.0, 0.0, 1.0), 0.25), std::invalid_argument);
}

}  // namespace
