#pragma once
// Recursive Newton-Euler inverse dynamics, as the paper's equations 10-17: an outward pass of angular
// velocity/acceleration and linear acceleration from the (moving, rotating) socket to the foot, then an
// inward pass of forces and moments; joint torque = moment about each z axis. Friction B(qd) and the
// drives' reflected inertia are added per joint. Fixed-size Eigen, no allocation.

#include <legbench/plant/hip_motion.h>
#include <legbench/plant/leg_model.h>

namespace legbench::plant {

JointVector newton_euler_torques(const LegModel& model, const JointVector& q, const JointVector& qd,
                                 const JointVector& qdd, const HipState& hip = {});

}  // namespace legbench::plant
