#pragma once
// Lagrange-Euler dynamics, the paper's equation 3: tau = D(q) qdd + C(q, qd) + H(q) + B(qd), extended
// with the socket's motion. D is the full, symmetric joint-space mass matrix; C comes from exact
// derivatives of D (Christoffel symbols, via dual numbers: no finite differences); H is gravity.
// With hip motion the chain is written over six coordinates (x_h, y_h, phi, q1, q2, q3): the joint rows
// of the Euler-Lagrange equations then carry the base's acceleration and rotation.

#include <Eigen/Core>

#include <legbench/plant/hip_motion.h>
#include <legbench/plant/leg_model.h>

namespace legbench::plant {

struct LagrangeEulerTerms {
  Eigen::Matrix3d D;        // joint-space mass matrix (includes reflected inertia when enabled)
  JointVector C;            // Coriolis and centrifugal torques, including base-rotation terms
  JointVector H;            // gravity torques
  JointVector B;            // joint friction
  JointVector base;         // torques due to the base's linear and angular acceleration
};

// D(q) alone (thigh orientation does not change it).
Eigen::Matrix3d mass_matrix(const LegModel& model, const JointVector& q);

LagrangeEulerTerms lagrange_euler_terms(const LegModel& model, const JointVector& q, const JointVector& qd,
                                        const HipState& hip = {});

// D qdd + C + H + B + base.
JointVector lagrange_euler_torques(const LegModel& model, const JointVector& q, const JointVector& qd,
                                   const JointVector& qdd, const HipState& hip = {});

}  // namespace legbench::plant
