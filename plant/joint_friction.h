#pragma once
// Joint friction B(qd) = b qd + fc tanh(qd / v_s): viscous plus a smooth Coulomb term (plant-model.md).
// One definition shared by Newton-Euler, Lagrange-Euler and the Simbody plant.

#include <cmath>

#include <legbench/plant/leg_parameters.h>

namespace legbench::plant {

inline JointVector joint_friction(const LegParameters& p, const JointVector& qd) {
  JointVector tau;
  for (int i = 0; i < kJointCount; ++i) {
    tau[i] = p.viscous_friction_Nms_per_rad[i] * qd[i] +
             p.coulomb_friction_Nm[i] * std::tanh(qd[i] / p.friction_velocity_scale_radps);
  }
  return tau;
}

}  // namespace legbench::plant
