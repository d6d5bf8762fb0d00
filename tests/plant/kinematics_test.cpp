// Forward kinematics: the D-H chain against the closed form of plant-model.md, frame properties, the
// socket pose in the world, and the sign conventions (flexion, plantarflexion, inversion).

#include <legbench/plant/kinematics.h>

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

namespace legbench::plant {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

LegModel default_model() { return LegModel::build(LegParameters{}); }

JointVector random_joints(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  return {angle(rng), angle(rng), angle(rng)};
}

HipPose random_hip(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> position(-1.0, 1.0);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  HipPose hip;
  hip.position_m = {position(rng), position(rng)};
  hip.thigh_rad = angle(rng);
  return hip;
}

TEST(Kinematics, DhTransformIsCraigsProduct) {
  // RotX(alpha) TransX(a) RotZ(theta) TransZ(d), built factor by factor with Eigen's own types.
  const DhRow row{0.7, 0.3, -0.2};
  const double theta = -1.1;
  const Eigen::Isometry3d expected = Eigen::Isometry3d(Eigen::AngleAxisd(row.alpha_rad, Eigen::Vector3d::UnitX())) *
                                     Eigen::Translation3d(row.a_m, 0.0, 0.0) *
                                     Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()) *
                                     Eigen::Translation3d(0.0, 0.0, row.d_m);
  const Eigen::Isometry3d actual = dh_transform(row, theta);
  EXPECT_LT((actual.matrix() - expected.matrix()).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Kinematics, DhToeMatchesClosedForm) {
  const LegModel model = default_model();
  std::mt19937_64 rng(20240601);
  double worst = 0.0;
  for (int n = 0; n < 2000; ++n) {
    const JointVector q = random_joints(rng);
    Eigen::Isometry3d frame0_from_toe = Eigen::Isometry3d::Identity();
    for (int i = 0; i < kJointCount; ++i) frame0_from_toe = frame0_from_toe * dh_transform(model.dh[i], q[i]);
    frame0_from_toe.translate(Eigen::Vector3d(0.0, 0.0, model.toe_d_m));
    const double error = (frame0_from_toe.translation() - toe_closed_form_frame0(model, q)).norm();
    worst = std::max(worst, error);
    ASSERT_LT(error, 1e-12) << "q = " << q.transpose();
  }
  RecordProperty("worst_toe_error_m", std::to_string(worst));
}

TEST(Kinematics, ClosedFormAtHandPickedAngles) {
  const LegModel model = default_model();
  // t1 = 90 deg, t2 = 0: ankle at l1 along y0 (posterior), toe d3 further along x0 (down).
  const Eigen::Vector3d toe = toe_closed_form_frame0(model, JointVector(kPi / 2.0, 0.0, 0.3));
  EXPECT_NEAR(toe.x(), 0.25, 1e-15);
  EXPECT_NEAR(toe.y(), 0.45, 1e-15);
  EXPECT_EQ(toe.z(), 0.0);
}

TEST(Kinematics, FramesAreOrthonormalAndRightHanded) {
  const LegModel model = default_model();
  std::mt19937_64 rng(7);
  for (int n = 0; n < 500; ++n) {
    const LegFrames frames = forward_kinematics(model, random_joints(rng), random_hip(rng));
    for (const Eigen::Isometry3d& frame : frames.world_from) {
      const Eigen::Matrix3d R = frame.linear();
      EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-14);
      EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
      EXPECT_EQ(frame.matrix().row(3), Eigen::RowVector4d(0.0, 0.0, 0.0, 1.0));
    }
  }
}

TEST(Kinematics, WorldToeIsSocketPoseTimesClosedForm) {
  const LegModel model = default_model();
  std::mt19937_64 rng(99);
  for (int n = 0; n < 1000; ++n) {
    const JointVector q = random_joints(rng);
    const HipPose hip = random_hip(rng);
    const LegFrames frames = forward_kinematics(model, q, hip);
    const Eigen::Vector3d expected = world_from_frame0(model, hip) * toe_closed_form_frame0(model, q);
    ASSERT_LT((frames.world_from[4].translation() - expected).norm(), 1e-12);
    // The whole leg lies in the sagittal plane z = 0 except what inversion swings out (not the toe).
    EXPECT_LT(std::abs(frames.world_from[2].translation().z()), 1e-15);
  }
}

TEST(Kinematics, SocketFrameFollowsThighAngle) {
  const LegModel model = default_model();
  HipPose hip;
  hip.position_m = {0.1, 0.9};
  hip.thigh_rad = 30.0 * kDeg;  // hip flexion: thigh forward
  const Eigen::Isometry3d t = world_from_frame0(model, hip);
  // Knee = hip + 0.42 (sin 30, -cos 30): in front of and below the hip.
  EXPECT_NEAR(t.translation().x(), 0.1 + 0.42 * 0.5, 1e-15);
  EXPECT_NEAR(t.translation().y(), 0.9 - 0.42 * std::sqrt(3.0) / 2.0, 1e-15);
  EXPECT_EQ(t.translation().z(), 0.0);
  EXPECT_LT((t.linear().col(2) - Eigen::Vector3d(0.0, 0.0, -1.0)).norm(), 1e-15);
  // z0 = x0 x y0.
  EXPECT_LT((t.linear().col(0).cross(t.linear().col(1)) - t.linear().col(2)).norm(), 1e-15);
}

TEST(Kinematics, ZeroPoseShankHangsDownFootPointsForward) {
  const LegModel model = default_model();
  const LegFrames frames = forward_kinematics(model, JointVector::Zero());  // hip at origin, thigh vertical
  const Eigen::Vector3d knee = frames.world_from[1].translation();
  const Eigen::Vector3d ankle = frames.world_from[2].translation();
  const Eigen::Vector3d toe = frames.world_from[4].translation();
  EXPECT_LT((knee - Eigen::Vector3d(0.0, -0.42, 0.0)).norm(), 1e-15);
  EXPECT_LT((ankle - Eigen::Vector3d(0.0, -0.87, 0.0)).norm(), 1e-15);
  EXPECT_LT((toe - Eigen::Vector3d(0.25, -0.87, 0.0)).norm(), 1e-15);
  // Shank along world -Y (x1 = down), foot along world +X (z3 = anterior), sole normal x3 = down.
  EXPECT_LT((frames.world_from[1].linear().col(0) - Eigen::Vector3d(0.0, -1.0, 0.0)).norm(), 1e-15);
  EXPECT_LT((frames.world_from[3].linear().col(2) - Eigen::Vector3d(1.0, 0.0, 0.0)).norm(), 1e-15);
  EXPECT_LT((frames.world_from[3].linear().col(0) - Eigen::Vector3d(0.0, -1.0, 0.0)).norm(), 1e-15);
}

TEST(Kinematics, KneeFlexionMovesAnklePosterior) {
  const LegModel model = default_model();
  const LegFrames frames = forward_kinematics(model, JointVector(30.0 * kDeg, 0.0, 0.0));
  const Eigen::Vector3d ankle = frames.world_from[2].translation();
  // Ankle = knee + l1 (cos 30 x0 + sin 30 y0), x0 = -Y, y0 = -X.
  EXPECT_NEAR(ankle.x(), -0.45 * 0.5, 1e-15);
  EXPECT_NEAR(ankle.y(), -0.42 - 0.45 * std::sqrt(3.0) / 2.0, 1e-15);
  EXPECT_LT(ankle.x(), 0.0);  // posterior
}

TEST(Kinematics, PlantarflexionLowersToeAndInversionTurnsSoleMedial) {
  const LegModel model = default_model();
  const LegFrames neutral = forward_kinematics(model, JointVector::Zero());
  const LegFrames plantar = forward_kinematics(model, JointVector(0.0, 20.0 * kDeg, 0.0));
  const double toe_drop = neutral.world_from[4].translation().y() - plantar.world_from[4].translation().y();
  EXPECT_NEAR(toe_drop, 0.25 * std::sin(20.0 * kDeg), 1e-15);
  EXPECT_GT(toe_drop, 0.0);

  // Inversion about z3 (anterior): the sole normal x3 turns toward medial, world -Z for a right leg.
  const LegFrames inverted = forward_kinematics(model, JointVector(0.0, 0.0, 15.0 * kDeg));
  const Eigen::Vector3d sole_normal = inverted.world_from[3].linear().col(0);
  EXPECT_NEAR(sole_normal.z(), -std::sin(15.0 * kDeg), 1e-15);
  EXPECT_NEAR(sole_normal.y(), -std::cos(15.0 * kDeg), 1e-15);
  // ...and the toe stays where it was (it lies on the inversion axis).
  EXPECT_LT((inverted.world_from[4].translation() - neutral.world_from[4].translation()).norm(), 1e-15);
}

}  // namespace
}  // namespace legbench::plant
