#include <legbench/plant/hip_trajectory.h>

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>

namespace legbench::plant {
namespace {

void expect_same_as_fixed_hip(const HipState& s) {
  const HipState fixed = FixedHip().at(0.0);
  EXPECT_EQ(s.position_m, fixed.position_m);
  EXPECT_EQ(s.velocity_mps, fixed.velocity_mps);
  EXPECT_EQ(s.acceleration_mps2, fixed.acceleration_mps2);
  EXPECT_EQ(s.thigh_rad, fixed.thigh_rad);
  EXPECT_EQ(s.thigh_radps, fixed.thigh_radps);
  EXPECT_EQ(s.thigh_radps2, fixed.thigh_radps2);
}

TEST(HipTrajectory, DefaultIsAFixedHipWithFullWeight) {
  const HipTrajectory hip;
  const HipTrajectory from_empty{HipTrajectories{}};
  for (double t : {0.0, 0.4, 1.0, 2.5, 17.3}) {
    expect_same_as_fixed_hip(hip.at(t));
    expect_same_as_fixed_hip(from_empty.at(t));
    EXPECT_EQ(hip.weight_fraction(t), 1.0) << "t = " << t;
    EXPECT_EQ(from_empty.weight_fraction(t), 1.0) << "t = " << t;
  }
}

TEST(HipTrajectory, SamplesYViaPoints) {
  // The hip drops 5 cm in mid-stance and returns, rest-to-rest; x and thigh stay 0.
  const ViaPointTrajectory y({{0.0, 0.0}, {1.0, -0.05}, {2.5, 0.0}}, TrajectoryMode::cubic_rest, 2.5);
  const HipTrajectory hip(HipTrajectories{.y_m = y});
  const std::unique_ptr<HipMotionSource> source = std::make_unique<HipTrajectory>(hip);

  EXPECT_NEAR(source->at(1.0).position_m.y(), -0.05, 1e-12);
  EXPECT_NEAR(source->at(1.0).velocity_mps.y(), 0.0, 1e-12);
  EXPECT_NEAR(source->at(2.5).position_m.y(), 0.0, 1e-12);
  // Half way down the first segment (T = 1, delta = -0.05): value -0.025, rate 1.5 delta / T = -0.075,
  // acceleration 0; at its start acceleration 6 delta / T^2 = -0.3.
  const HipState mid = source->at(0.5);
  EXPECT_NEAR(mid.position_m.y(), -0.025, 1e-12);
  EXPECT_NEAR(mid.velocity_mps.y(), -0.075, 1e-12);
  EXPECT_NEAR(mid.acceleration_mps2.y(), 0.0, 1e-12);
  EXPECT_NEAR(source->at(0.0).acceleration_mps2.y(), -0.3, 1e-12);
  for (double t : {0.0, 0.3, 0.5, 1.7, 2.5, 3.3}) {
    const HipState s = source->at(t);
    const TrajectorySample expected = y.sample(t);
    EXPECT_EQ(s.position_m.y(), expected.value) << "t = " << t;
    EXPECT_EQ(s.velocity_mps.y(), expected.rate) << "t = " << t;
    EXPECT_EQ(s.acceleration_mps2.y(), expected.acceleration) << "t = " << t;
    EXPECT_EQ(s.position_m.x(), 0.0);
    EXPECT_EQ(s.velocity_mps.x(), 0.0);
    EXPECT_EQ(s.acceleration_mps2.x(), 0.0);
    EXPECT_EQ(s.thigh_rad, 0.0);
    EXPECT_EQ(s.thigh_radps, 0.0);
    EXPECT_EQ(s.thigh_radps2, 0.0);
    EXPECT_EQ(source->weight_fraction(t), 1.0);
  }
}

TEST(HipTrajectory, SamplesXAndThighIntoTheirFields) {
  const ViaPointTrajectory x({{0.0, 0.0}, {1.0, 0.2}, {2.0, 0.0}}, TrajectoryMode::periodic_spline, 2.0);
  const ViaPointTrajectory thigh({{0.0, 0.4}, {1.2, -0.2}, {2.0, 0.4}}, TrajectoryMode::cubic_rest, 2.0);
  const HipTrajectory hip(x, std::nullopt, thigh);
  for (double t : {0.0, 0.25, 1.0, 1.6, 2.0, 5.1}) {
    const HipState s = hip.at(t);
    EXPECT_EQ(s.position_m.x(), x.sample(t).value) << "t = " << t;
    EXPECT_EQ(s.velocity_mps.x(), x.sample(t).rate) << "t = " << t;
    EXPECT_EQ(s.acceleration_mps2.x(), x.sample(t).acceleration) << "t = " << t;
    EXPECT_EQ(s.thigh_rad, thigh.sample(t).value) << "t = " << t;
    EXPECT_EQ(s.thigh_radps, thigh.sample(t).rate) << "t = " << t;
    EXPECT_EQ(s.thigh_radps2, thigh.sample(t).acceleration) << "t = " << t;
    EXPECT_EQ(s.position_m.y(), 0.0);
  }
  EXPECT_NEAR(hip.at(1.0).position_m.x(), 0.2, 1e-12);
  EXPECT_NEAR(hip.at(1.2).thigh_rad, -0.2, 1e-12);
  EXPECT_NEAR(hip.at(0.25).pose().thigh_rad, hip.at(0.25).thigh_rad, 0.0);
}

TEST(HipTrajectory, WeightFractionFollowsItsTrajectory) {
  // Unload in swing: 1 -> 0 -> 1, rest-to-rest.
  const ViaPointTrajectory w({{0.0, 1.0}, {1.5, 1.0}, {2.0, 0.0}, {2.5, 1.0}}, TrajectoryMode::cubic_rest, 2.5);
  const HipTrajectory hip(HipTrajectories{.weight_fraction = w});
  EXPECT_EQ(hip.weight_fraction(0.7), 1.0);
  EXPECT_NEAR(hip.weight_fraction(1.75), 0.5, 1e-12);
  EXPECT_NEAR(hip.weight_fraction(2.0), 0.0, 1e-12);
  EXPECT_NEAR(hip.weight_fraction(2.0 + 2.5), 0.0, 1e-12);
  expect_same_as_fixed_hip(hip.at(1.75));
}

TEST(HipTrajectory, WeightFractionOfASplineIsClampedToUnitInterval) {
  // A periodic spline through 1, 1, 0, 1 overshoots above 1 between the two 1s and below 0 nearby.
  const ViaPointTrajectory w({{0.0, 1.0}, {1.0, 1.0}, {1.5, 0.0}, {2.5, 1.0}}, TrajectoryMode::periodic_spline, 2.5);
  double raw_max = 0.0, raw_min = 1.0;
  const HipTrajectory hip(HipTrajectories{.weight_fraction = w});
  for (int i = 0; i <= 1000; ++i) {
    const double t = 2.5 * i / 1000.0;
    const double raw = w.sample(t).value;
    raw_max = std::max(raw_max, raw);
    raw_min = std::min(raw_min, raw);
    const double clamped = hip.weight_fraction(t);
    EXPECT_GE(clamped, 0.0) << "t = " << t;
    EXPECT_LE(clamped, 1.0) << "t = " << t;
    if (raw >= 0.0 && raw <= 1.0) {
      EXPECT_EQ(clamped, raw) << "t = " << t;
    }
  }
  EXPECT_GT(raw_max, 1.01);  // the spline does overshoot, so clamping matters
  EXPECT_EQ(hip.weight_fraction(0.5), 1.0);
}

TEST(HipTrajectory, RejectsWeightFractionOutsideUnitInterval) {
  auto expect_message = [](const ViaPointTrajectory& w, const std::string& message) {
    try {
      const HipTrajectory hip(std::nullopt, std::nullopt, std::nullopt, w);
      ADD_FAILURE() << "no exception, expected: " << message;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  };
  expect_message(ViaPointTrajectory({{0.0, 1.0}, {0.5, 1.2}, {2.5, 1.0}}, TrajectoryMode::cubic_rest, 2.5),
                 "weight_fraction values must be within [0, 1] (got 1.2 at t = 0.5)");
  expect_message(ViaPointTrajectory({{0.0, 0.0}, {1.25, -0.1}, {2.5, 0.0}}, TrajectoryMode::periodic_spline, 2.5),
                 "weight_fraction values must be within [0, 1] (got -0.1 at t = 1.25)");
  EXPECT_NO_THROW(HipTrajectory(HipTrajectories{
      .weight_fraction = ViaPointTrajectory({{0.0, 0.0}, {1.0, 1.0}, {2.5, 0.0}}, TrajectoryMode::cubic_rest, 2.5)}));
}

}  // namespace
}  // namespace legbench::plant
