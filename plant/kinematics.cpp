#include <legbench/plant/kinematics.h>

#include <cmath>

namespace legbench::plant {

Eigen::Isometry3d dh_transform(const DhRow& row, double theta_rad) {
  // RotX(alpha) TransX(a) RotZ(theta) TransZ(d), multiplied out (Craig, eq. 3.6):
  //   R = [ ct     -st     0  ]      p = [  a       ]
  //       [ ca st   ca ct -sa ]          [ -sa d    ]
  //       [ sa st   sa ct  ca ]          [  ca d    ]
  const double ct = std::cos(theta_rad);
  const double st = std::sin(theta_rad);
  const double ca = std::cos(row.alpha_rad);
  const double sa = std::sin(row.alpha_rad);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() << ct, -st, 0.0,  //
      ca * st, ca * ct, -sa,   //
      sa * st, sa * ct, ca;
  t.translation() << row.a_m, -sa * row.d_m, ca * row.d_m;
  return t;
}

Eigen::Isometry3d world_from_frame0(const LegModel& model, const HipPose& hip) {
  const double s = std::sin(hip.thigh_rad);
  const double c = std::cos(hip.thigh_rad);
  const Eigen::Vector3d x0(s, -c, 0.0);
  const Eigen::Vector3d y0(-c, -s, 0.0);
  const Eigen::Vector3d z0(0.0, 0.0, -1.0);  // = x0 x y0
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear().col(0) = x0;
  t.linear().col(1) = y0;
  t.linear().col(2) = z0;
  t.translation() = Eigen::Vector3d(hip.position_m.x(), hip.position_m.y(), 0.0) +
                    model.parameters.thigh_length_m * x0;
  return t;
}

LegFrames forward_kinematics(const LegModel& model, const JointVector& q, const HipPose& hip) {
  LegFrames frames;
  frames.world_from[0] = world_from_frame0(model, hip);
  for (int i = 0; i < kJointCount; ++i) {
    frames.world_from[i + 1] = frames.world_from[i] * dh_transform(model.dh[i], q[i]);
  }
  Eigen::Isometry3d toe = Eigen::Isometry3d::Identity();
  toe.translation() = Eigen::Vector3d(0.0, 0.0, model.toe_d_m);
  frames.world_from[4] = frames.world_from[3] * toe;
  return frames;
}

Eigen::Vector3d toe_closed_form_frame0(const LegModel& model, const JointVector& q) {
  const double l1 = model.parameters.l1_m;
  const double d3 = model.parameters.d3_m;
  const double t12 = q[0] + q[1];
  return {l1 * std::cos(q[0]) + d3 * std::sin(t12), l1 * std::sin(q[0]) - d3 * std::cos(t12), 0.0};
}

}  // namespace legbench::plant
