#include <legbench/plant/newton_euler.h>

#include <array>
#include <cmath>

#include <Eigen/Geometry>

#include <legbench/plant/joint_friction.h>
#include <legbench/plant/kinematics.h>

// Recursive Newton-Euler (Craig, "Introduction to Robotics", section 6.5), named as in the paper's
// equations 10-17. Notation: frame i's quantities are expressed in frame i; R_{i+1} = ^i_{i+1}R is the
// rotation of frame i+1 in frame i and P_{i+1} = ^iP_{i+1} the origin of frame i+1 in frame i, both
// from the D-H row of link i+1; Z = (0, 0, 1).
//
// Two misprints in the paper are corrected here (Craig's equations are the reference):
//  - eq. 12 prints  w_i x (wdot_i x P_{i+1}); the centripetal term is  w_i x (w_i x P_{i+1}).
//  - eq. 15 prints  w x (I wdot);            the gyroscopic term is   w x (I w).
//
// The base (frame 0) moves with the socket. The hip is at p_h in the world, the thigh at angle phi about
// +Z; frame 0 has z0 = -Z, so its angular velocity in frame 0 is (0, 0, -phidot). Gravity enters as
// an upward acceleration of the base (Craig's trick): vdot_0 = R0^T (p0ddot - g_world).

namespace legbench::plant {

namespace {

const Eigen::Vector3d kZ = Eigen::Vector3d::UnitZ();

}  // namespace

JointVector newton_euler_torques(const LegModel& model, const JointVector& q, const JointVector& qd,
                                 const JointVector& qdd, const HipState& hip) {
  const LegParameters& p = model.parameters;

  // ---- Base: frame 0 fixed to the socket at the knee axis -------------------------------------------
  // p0 = hip + l_thigh x0(phi), x0 = (sin phi, -cos phi, 0):
  //   x0'  = phidot (cos phi, sin phi, 0)
  //   x0'' = phiddot (cos phi, sin phi, 0) + phidot^2 (-sin phi, cos phi, 0)
  const double s = std::sin(hip.thigh_rad);
  const double c = std::cos(hip.thigh_rad);
  const double phid = hip.thigh_radps;
  const double phidd = hip.thigh_radps2;
  Eigen::Matrix3d world_R0;
  world_R0.col(0) << s, -c, 0.0;   // x0
  world_R0.col(1) << -c, -s, 0.0;  // y0
  world_R0.col(2) << 0.0, 0.0, -1.0;  // z0 = -Z
  const Eigen::Vector3d x0_dd(phidd * c - phid * phid * s, phidd * s + phid * phid * c, 0.0);
  const Eigen::Vector3d p0_dd =
      Eigen::Vector3d(hip.acceleration_mps2.x(), hip.acceleration_mps2.y(), 0.0) + p.thigh_length_m * x0_dd;
  const Eigen::Vector3d g_world(0.0, -p.gravity_mps2, 0.0);

  Eigen::Vector3d w(0.0, 0.0, -phid);      // ^0 w_0
  Eigen::Vector3d wd(0.0, 0.0, -phidd);    // ^0 wdot_0
  Eigen::Vector3d vd = world_R0.transpose() * (p0_dd - g_world);  // ^0 vdot_0 (gravity included)

  // Link transforms R_{i+1}, P_{i+1} for i = 0..2 (frames 1..3).
  std::array<Eigen::Matrix3d, kJointCount> R;
  std::array<Eigen::Vector3d, kJointCount> P;
  for (int i = 0; i < kJointCount; ++i) {
    const Eigen::Isometry3d t = dh_transform(model.dh[i], q[i]);
    R[i] = t.linear();
    P[i] = t.translation();
  }

  // ---- Outward pass, i = 0, 1, 2: from the socket to the foot ----------------------------------------
  std::array<Eigen::Vector3d, kJointCount> F;  // ^{i+1}F_{i+1}, inertial force at the COM
  std::array<Eigen::Vector3d, kJointCount> N;  // ^{i+1}N_{i+1}, inertial moment about the COM
  for (int i = 0; i < kJointCount; ++i) {
    const Eigen::Matrix3d Rt = R[i].transpose();  // ^{i+1}_iR
    const LinkInertial& link = model.links[i];

    // eq. 12: vdot_{i+1} = R^T (wdot_i x P_{i+1} + w_i x (w_i x P_{i+1}) + vdot_i)   (uses w_i, wdot_i)
    vd = Rt * (wd.cross(P[i]) + w.cross(w.cross(P[i])) + vd);
    // eq. 11: wdot_{i+1} = R^T wdot_i + R^T w_i x thetadot_{i+1} Z + thetaddot_{i+1} Z
    const Eigen::Vector3d w_in = Rt * w;
    wd = Rt * wd + w_in.cross(qd[i] * kZ) + qdd[i] * kZ;
    // eq. 10: w_{i+1} = R^T w_i + thetadot_{i+1} Z
    w = w_in + qd[i] * kZ;

    // eq. 13: vdot_C = wdot x P_C + w x (w x P_C) + vdot
    const Eigen::Vector3d& Pc = link.com_m;
    const Eigen::Vector3d vcd = wd.cross(Pc) + w.cross(w.cross(Pc)) + vd;
    // eq. 14: F = m vdot_C;   eq. 15: N = I_C wdot + w x (I_C w)
    F[i] = link.mass_kg * vcd;
    N[i] = link.inertia_kgm2 * wd + w.cross(link.inertia_kgm2 * w);
  }

  // ---- Inward pass, i = 3, 2, 1: from the foot back to the socket ------------------------------------
  // The toe (frame 4) is free: f_4 = n_4 = 0, so the foot's own terms start the recursion.
  JointVector tau;
  Eigen::Vector3d f = Eigen::Vector3d::Zero();  // ^{i+1}f_{i+1}
  Eigen::Vector3d n = Eigen::Vector3d::Zero();  // ^{i+1}n_{i+1}
  for (int i = kJointCount - 1; i >= 0; --i) {
    // Forces of the outer link (frame i+2) are rotated into frame i+1 by R_{i+2} (none beyond the foot).
    Eigen::Vector3d f_out = Eigen::Vector3d::Zero();
    Eigen::Vector3d n_out = Eigen::Vector3d::Zero();
    if (i + 1 < kJointCount) {
      f_out = R[i + 1] * f;
      n_out = R[i + 1] * n;
      // eq. 17's last term, P_{i+2} x (R f_{i+2}), with P of the outer frame in this frame.
      n_out += P[i + 1].cross(f_out);
    }
    // eq. 16: f_i = R f_{i+1} + F_i
    f = f_out + F[i];
    // eq. 17: n_i = N_i + R n_{i+1} + P_C x F_i + P_{i+1} x R f_{i+1}
    n = N[i] + n_out + model.links[i].com_m.cross(F[i]);
    // Joint torque: the moment's component along the joint axis, tau_i = n_i . Z
    tau[i] = n.z();
  }

  // Drive side: reflected (armature) inertia on each joint, and joint friction B(qd).
  tau += p.reflected_inertia_kgm2.cwiseProduct(qdd);
  tau += joint_friction(p, qd);
  return tau;
}

}  // namespace legbench::plant
