#pragma once
// The joint torques that the ground's forces on the sole exert on the leg: a force F acting at a point
// p of the foot turns joint i (about the axis z_i through the origin o_i of frame i, i = 1..3 for knee,
// ankle_pf, ankle_ie) by z_i . ((p - o_i) x F). The equation of motion is then
//   M(q) qdd + c(q, qd) + g(q) + B(qd) = tau_drives + tau_contact,
// so the drives' share of an inverse-dynamics torque in stance is tau_ID - tau_contact. Each force acts
// at the lowest point of its sphere (contact_force.h), as the plant applies it.
// Pure kinematics; allocation-free.

#include <Eigen/Core>

#include <legbench/plant/hip_motion.h>
#include <legbench/plant/leg_model.h>

namespace legbench::plant {

JointVector contact_joint_torques(const LegModel& model, const JointVector& q, const HipPose& hip,
                                  const Eigen::Vector3d& heel_force_N, const Eigen::Vector3d& toe_force_N);

}  // namespace legbench::plant
