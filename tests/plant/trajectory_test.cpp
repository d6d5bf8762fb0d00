#include <legbench/plant/trajectory.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <legbench/plant/joint_trajectory.h>

namespace legbench::plant {
namespace {

constexpr double kCycle = 2.5;

// A knee-like gait profile over the paper's 2.5 s cycle, non-uniform spacing, first = last.
std::vector<ViaPoint> knee_points() {
  return {{0.0, 0.1}, {0.3, 0.35}, {0.9, 0.05}, {1.25, 0.2}, {1.6, 1.1}, {2.0, 0.6}, {2.5, 0.1}};
}

// Expect the constructor to throw std::invalid_argument with exactly this message.
void expect_invalid(const std::vector<ViaPoint>& points, TrajectoryMode mode, double cycle,
                    const std::string& message) {
  try {
    ViaPointTrajectory trajectory(points, mode, cycle);
    ADD_FAILURE() << "no exception, expected: " << message;
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

// Times at least `margin` away from every via-point (and thus every segment boundary).
std::vector<double> random_times_away_from_knots(const std::vector<ViaPoint>& points, int count, double margin,
                                                 unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> dist(0.0, points.back().t_s);
  std::vector<double> times;
  while (static_cast<int>(times.size()) < count) {
    const double t = dist(rng);
    bool near_knot = false;
    for (const ViaPoint& p : points) near_knot = near_knot || std::abs(t - p.t_s) < margin;
    if (!near_knot) times.push_back(t);
  }
  return times;
}

class BothModes : public ::testing::TestWithParam<TrajectoryMode> {};

INSTANTIATE_TEST_SUITE_P(ViaPointTrajectory, BothModes,
                         ::testing::Values(TrajectoryMode::cubic_rest, TrajectoryMode::periodic_spline),
                         [](const auto& info) {
                           return info.param == TrajectoryMode::cubic_rest ? "cubic_rest" : "periodic_spline";
                         });

TEST_P(BothModes, HitsEveryViaPoint) {
  const auto points = knee_points();
  const ViaPointTrajectory trajectory(points, GetParam(), kCycle);
  for (const ViaPoint& p : points) EXPECT_NEAR(trajectory.sample(p.t_s).value, p.value, 1e-12) << "t = " << p.t_s;
}

TEST_P(BothModes, AnalyticDerivativesMatchCentralDifferences) {
  const auto points = knee_points();
  const ViaPointTrajectory trajectory(points, GetParam(), kCycle);
  const double h = 1e-5;
  for (double t : random_times_away_from_knots(points, 500, 1e-3, 42)) {
    const TrajectorySample s = trajectory.sample(t);
    const TrajectorySample lo = trajectory.sample(t - h);
    const TrajectorySample hi = trajectory.sample(t + h);
    EXPECT_NEAR(s.rate, (hi.value - lo.value) / (2 * h), 1e-6) << "t = " << t;
    EXPECT_NEAR(s.acceleration, (hi.rate - lo.rate) / (2 * h), 1e-6) << "t = " << t;
  }
}

TEST_P(BothModes, RepeatsEveryCycle) {
  const auto points = knee_points();
  const ViaPointTrajectory trajectory(points, GetParam(), kCycle);
  for (double t : random_times_away_from_knots(points, 50, 1e-3, 7)) {
    const TrajectorySample base = trajectory.sample(t);
    for (int k = 1; k <= 4; ++k) {
      const TrajectorySample later = trajectory.sample(t + k * kCycle);
      // t + k c is rounded, so allow the resulting shift in t times the derivative.
      EXPECT_NEAR(later.value, base.value, 1e-12) << "t = " << t << ", k = " << k;
      EXPECT_NEAR(later.rate, base.rate, 1e-11) << "t = " << t << ", k = " << k;
      EXPECT_NEAR(later.acceleration, base.acceleration, 1e-10) << "t = " << t << ", k = " << k;
    }
  }
}

TEST_P(BothModes, EndOfEveryCycleSamplesTheLastViaPoint) {
  auto points = knee_points();
  points.back().value = 0.1;  // equal to the first in both modes
  const ViaPointTrajectory trajectory(points, GetParam(), kCycle);
  const TrajectorySample end = trajectory.sample(kCycle);
  EXPECT_NEAR(end.value, points.back().value, 1e-12);
  for (int k = 2; k <= 5; ++k) {
    const TrajectorySample s = trajectory.sample(k * kCycle);  // k * 2.5 is exact
    EXPECT_EQ(s.value, end.value) << "k = " << k;
    EXPECT_EQ(s.rate, end.rate) << "k = " << k;
    EXPECT_EQ(s.acceleration, end.acceleration) << "k = " << k;
  }
  // Just after the end of a cycle: the start of the next one.
  const TrajectorySample next = trajectory.sample(2 * kCycle + 1e-9);
  EXPECT_NEAR(next.value, points.front().value, 1e-9);
}

TEST_P(BothModes, NegativeTimeSamplesTheStart) {
  const ViaPointTrajectory trajectory(knee_points(), GetParam(), kCycle);
  const TrajectorySample start = trajectory.sample(0.0);
  EXPECT_EQ(start.value, 0.1);
  for (double t : {-1e-9, -0.7, -100.0, std::nan("")}) {
    const TrajectorySample s = trajectory.sample(t);
    EXPECT_EQ(s.value, start.value) << "t = " << t;
    EXPECT_EQ(s.rate, start.rate) << "t = " << t;
    EXPECT_EQ(s.acceleration, start.acceleration) << "t = " << t;
  }
}

TEST(CubicRestTrajectory, ZeroVelocityAtEveryViaPoint) {
  auto points = knee_points();
  points.back().value = 0.4;  // cubic_rest does not need a closed cycle
  const ViaPointTrajectory trajectory(points, TrajectoryMode::cubic_rest, kCycle);
  for (const ViaPoint& p : points) {
    EXPECT_NEAR(trajectory.sample(p.t_s).value, p.value, 1e-12) << "t = " << p.t_s;
    EXPECT_NEAR(trajectory.sample(p.t_s).rate, 0.0, 1e-12) << "t = " << p.t_s;
    // Left limit at the via-point: the end of the previous segment.
    const double before = std::nextafter(p.t_s, -1.0);
    if (p.t_s > 0.0) {
      EXPECT_NEAR(trajectory.sample(before).rate, 0.0, 1e-12) << "t = " << p.t_s << "-";
    }
  }
}

TEST(CubicRestTrajectory, SegmentMatchesPaperCoefficients) {
  // Segment from (1.6, 1.1) to (2.0, 0.6): T = 0.4, thf - th0 = -0.5.
  const ViaPointTrajectory trajectory(knee_points(), TrajectoryMode::cubic_rest, kCycle);
  const double th0 = 1.1, thf = 0.6, big_t = 0.4;
  const double s0 = th0, s1 = 0.0;
  const double s2 = 3.0 * (thf - th0) / (big_t * big_t);
  const double s3 = -2.0 * (thf - th0) / (big_t * big_t * big_t);
  EXPECT_NEAR(s2, -9.375, 1e-12);
  EXPECT_NEAR(s3, 15.625, 1e-12);
  for (double tau : {0.0, 0.05, 0.1, 0.2, 0.33, 0.399}) {  // t = 2.0 starts the next segment
    const TrajectorySample s = trajectory.sample(1.6 + tau);
    EXPECT_NEAR(s.value, s0 + s1 * tau + s2 * tau * tau + s3 * tau * tau * tau, 1e-12) << "tau = " << tau;
    EXPECT_NEAR(s.rate, s1 + 2 * s2 * tau + 3 * s3 * tau * tau, 1e-11) << "tau = " << tau;
    EXPECT_NEAR(s.acceleration, 2 * s2 + 6 * s3 * tau, 1e-10) << "tau = " << tau;
  }
  // Mid-segment: half way, with the peak speed 1.5 (thf - th0) / T.
  EXPECT_NEAR(trajectory.sample(1.8).value, 0.85, 1e-12);
  EXPECT_NEAR(trajectory.sample(1.8).rate, 1.5 * (thf - th0) / big_t, 1e-12);
  EXPECT_NEAR(trajectory.sample(1.8).acceleration, 0.0, 1e-12);
}

TEST(CubicRestTrajectory, TwoPointsIsOneRestToRestSegment) {
  const ViaPointTrajectory trajectory({{0.0, 0.0}, {2.0, 1.0}}, TrajectoryMode::cubic_rest, 2.0);
  EXPECT_NEAR(trajectory.sample(1.0).value, 0.5, 1e-15);
  EXPECT_NEAR(trajectory.sample(1.0).rate, 0.75, 1e-15);  // 1.5 * 1 / 2
  EXPECT_NEAR(trajectory.sample(0.0).acceleration, 1.5, 1e-15);   // 6 / T^2
  EXPECT_NEAR(trajectory.sample(2.0).acceleration, -1.5, 1e-15);
}

TEST(PeriodicSplineTrajectory, C2ContinuousAtInteriorKnots) {
  const auto points = knee_points();
  const ViaPointTrajectory trajectory(points, TrajectoryMode::periodic_spline, kCycle);
  for (std::size_t i = 1; i + 1 < points.size(); ++i) {
    const double t = points[i].t_s;
    const TrajectorySample right = trajectory.sample(t);                       // start of segment i
    const TrajectorySample left = trajectory.sample(std::nextafter(t, -1.0));  // end of segment i-1
    EXPECT_NEAR(left.value, right.value, 1e-12) << "t = " << t;
    EXPECT_NEAR(left.rate, right.rate, 1e-10) << "t = " << t;
    EXPECT_NEAR(left.acceleration, right.acceleration, 1e-10) << "t = " << t;
    // The knots are not rest points: a spline through this profile moves through them.
    if (i == 4) {
      EXPECT_GT(std::abs(right.rate), 0.1);
    }
  }
}

TEST(PeriodicSplineTrajectory, PeriodicInValueRateAndAcceleration) {
  const ViaPointTrajectory trajectory(knee_points(), TrajectoryMode::periodic_spline, kCycle);
  const TrajectorySample start = trajectory.sample(0.0);
  const TrajectorySample end = trajectory.sample(kCycle);
  EXPECT_NEAR(start.value, end.value, 1e-12);
  EXPECT_NEAR(start.rate, end.rate, 1e-10);
  EXPECT_NEAR(start.acceleration, end.acceleration, 1e-10);
  EXPECT_GT(std::abs(start.rate), 1e-3);  // non-trivial: the profile is not at rest at t = 0
}

TEST(PeriodicSplineTrajectory, ThreePointsMatchesHandSolution) {
  // (0, 0), (1, 1), (2, 0): M0 = 6, M1 = -6 from [[4, 2], [2, 4]] M = [12, -12].
  const ViaPointTrajectory trajectory({{0.0, 0.0}, {1.0, 1.0}, {2.0, 0.0}}, TrajectoryMode::periodic_spline, 2.0);
  EXPECT_NEAR(trajectory.sample(0.0).acceleration, 6.0, 1e-12);
  EXPECT_NEAR(trajectory.sample(1.0).acceleration, -6.0, 1e-12);
  EXPECT_NEAR(trajectory.sample(2.0).acceleration, 6.0, 1e-12);
  // Segment 0: c1 = 1 - (2 * 6 - 6) / 6 = 0, by symmetry zero rate at both knots.
  EXPECT_NEAR(trajectory.sample(0.0).rate, 0.0, 1e-12);
  EXPECT_NEAR(trajectory.sample(1.0).rate, 0.0, 1e-12);
  // value(0.5) = 3 * 0.25 - 2 * 0.125 = 0.5.
  EXPECT_NEAR(trajectory.sample(0.5).value, 0.5, 1e-12);
  EXPECT_NEAR(trajectory.sample(0.5).rate, 1.5, 1e-12);
}

TEST(PeriodicSplineTrajectory, TwoEqualPointsIsConstant) {
  const ViaPointTrajectory trajectory({{0.0, 0.3}, {1.5, 0.3}}, TrajectoryMode::periodic_spline, 1.5);
  for (double t : {0.0, 0.2, 0.75, 1.5, 3.1}) {
    const TrajectorySample s = trajectory.sample(t);
    EXPECT_EQ(s.value, 0.3) << "t = " << t;
    EXPECT_EQ(s.rate, 0.0) << "t = " << t;
    EXPECT_EQ(s.acceleration, 0.0) << "t = " << t;
  }
}

TEST(PeriodicSplineTrajectory, ApproximatesASinusoid) {
  // 21 uniform samples of sin(2 pi t / c): the periodic spline's error is O(h^4).
  const double pi = std::acos(-1.0);
  std::vector<ViaPoint> points;
  for (int i = 0; i <= 20; ++i) {
    const double t = kCycle * i / 20.0;
    points.push_back({t, i == 20 ? 0.0 : std::sin(2 * pi * t / kCycle)});
  }
  const ViaPointTrajectory trajectory(points, TrajectoryMode::periodic_spline, kCycle);
  const double w = 2 * pi / kCycle;
  for (int i = 0; i <= 200; ++i) {
    const double t = kCycle * i / 200.0;
    const TrajectorySample s = trajectory.sample(t);
    EXPECT_NEAR(s.value, std::sin(w * t), 1e-4) << "t = " << t;
    EXPECT_NEAR(s.rate, w * std::cos(w * t), 2e-3) << "t = " << t;
    EXPECT_NEAR(s.acceleration, -w * w * std::sin(w * t), 0.1) << "t = " << t;
  }
}

TEST(ViaPointTrajectoryValidation, RejectsWithPreciseMessages) {
  using M = TrajectoryMode;
  expect_invalid({{0.0, 1.0}}, M::cubic_rest, 2.5, "a trajectory needs at least 2 via-points (got 1)");
  expect_invalid({}, M::periodic_spline, 2.5, "a trajectory needs at least 2 via-points (got 0)");
  expect_invalid({{0.0, 0.0}, {1.3, 1.0}, {1.25, 2.0}, {2.5, 0.0}}, M::cubic_rest, 2.5,
                 "times must increase (1.25 after 1.3)");
  expect_invalid({{0.0, 0.0}, {1.3, 1.0}, {1.3, 2.0}, {2.5, 0.0}}, M::cubic_rest, 2.5,
                 "times must increase (1.3 after 1.3)");
  expect_invalid({{0.1, 0.0}, {2.5, 0.0}}, M::cubic_rest, 2.5, "first via-point must be at t = 0 (got 0.1)");
  expect_invalid({{0.0, 0.0}, {2.4, 0.0}}, M::cubic_rest, 2.5,
                 "last via-point must be at t = cycle_s = 2.5 (got 2.4)");
  expect_invalid({{0.0, 0.0}, {1.0, 1.0}, {2.5, 5.0}}, M::periodic_spline, 2.5,
                 "periodic_spline needs the last value equal to the first (0 vs 5)");
  expect_invalid({{0.0, 0.0}, {2.5, 0.0}}, M::cubic_rest, 0.0, "cycle_s must be a positive number of seconds (got 0)");
  expect_invalid({{0.0, 0.0}, {2.5, 0.0}}, M::cubic_rest, -2.5,
                 "cycle_s must be a positive number of seconds (got -2.5)");
  expect_invalid({{0.0, 0.0}, {1.0, std::nan("")}, {2.5, 0.0}}, M::cubic_rest, 2.5,
                 "via-point values must be finite (got nan at t = 1)");
  expect_invalid({{0.0, 0.0}, {std::numeric_limits<double>::infinity(), 1.0}, {2.5, 0.0}}, M::cubic_rest, 2.5,
                 "via-point times must be finite (got inf)");
  // Rounding in computed end times is forgiven (1e-9 cycle_s) and snapped to 0 and cycle_s exactly.
  const ViaPointTrajectory rounded({{1e-12, 0.0}, {1.0, 1.0}, {2.5 - 1e-12, 0.0}}, M::periodic_spline, 2.5);
  EXPECT_EQ(rounded.points().front().t_s, 0.0);
  EXPECT_EQ(rounded.points().back().t_s, 2.5);
  // cubic_rest accepts different end values, periodic_spline equal ones.
  EXPECT_NO_THROW(ViaPointTrajectory({{0.0, 0.0}, {1.0, 1.0}, {2.5, 5.0}}, M::cubic_rest, 2.5));
  EXPECT_NO_THROW(ViaPointTrajectory({{0.0, 5.0}, {1.0, 1.0}, {2.5, 5.0}}, M::periodic_spline, 2.5));
}

TEST(JointTrajectory, SamplesEachJoint) {
  const ViaPointTrajectory knee(knee_points(), TrajectoryMode::cubic_rest, kCycle);
  const ViaPointTrajectory pf({{0.0, -0.1}, {1.0, 0.2}, {2.5, -0.1}}, TrajectoryMode::periodic_spline, kCycle);
  const ViaPointTrajectory ie({{0.0, 0.05}, {2.5, 0.05}}, TrajectoryMode::cubic_rest, kCycle);
  const JointTrajectory joints(knee, pf, ie);
  for (double t : {0.0, 0.3, 0.77, 1.0, 1.8, 2.5, 4.2}) {
    const JointTrajectorySample s = joints.sample(t);
    const TrajectorySample expected[] = {knee.sample(t), pf.sample(t), ie.sample(t)};
    for (int j = 0; j < kJointCount; ++j) {
      EXPECT_EQ(s.q[j], expected[j].value) << kJointNames[j] << " t = " << t;
      EXPECT_EQ(s.qd[j], expected[j].rate) << kJointNames[j] << " t = " << t;
      EXPECT_EQ(s.qdd[j], expected[j].acceleration) << kJointNames[j] << " t = " << t;
    }
  }
  EXPECT_NEAR(joints.sample(1.6).q[0], 1.1, 1e-12);
  EXPECT_NEAR(joints.sample(1.0).q[1], 0.2, 1e-12);
  EXPECT_EQ(joints.sample(1.0).q[2], 0.05);
  EXPECT_EQ(joints.joint(Joint::ankle_pf).mode(), TrajectoryMode::periodic_spline);
}

}  // namespace
}  // namespace legbench::plant
