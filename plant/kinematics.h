#pragma once
// Forward kinematics by the modified D-H convention (Craig): frames 0..3 of the leg and the toe
// (frame 4), for any pose of the socket in the world.

#include <array>

#include <Eigen/Geometry>

#include <legbench/plant/hip_motion.h>
#include <legbench/plant/leg_model.h>

namespace legbench::plant {

// T(i-1 -> i) = RotX(alpha) TransX(a) RotZ(theta) TransZ(d).
Eigen::Isometry3d dh_transform(const DhRow& row, double theta_rad);

// Frame 0 (knee axis, fixed to the socket) in the world for a hip pose:
// x0 = (sin phi, -cos phi, 0), y0 = (-cos phi, -sin phi, 0), z0 = -Z, origin = hip + l_thigh x0.
Eigen::Isometry3d world_from_frame0(const LegModel& model, const HipPose& hip);

struct LegFrames {
  // world_from[i] = pose of frame i in the world, i = 0..4 (4 = toe).
  std::array<Eigen::Isometry3d, 5> world_from;
};

LegFrames forward_kinematics(const LegModel& model, const JointVector& q, const HipPose& hip = {});

// Toe in frame 0 by the closed form of plant-model.md (a check on the D-H chain):
// [l1 cos t1 + d3 sin(t1+t2), l1 sin t1 - d3 cos(t1+t2), 0].
Eigen::Vector3d toe_closed_form_frame0(const LegModel& model, const JointVector& q);

}  // namespace legbench::plant
