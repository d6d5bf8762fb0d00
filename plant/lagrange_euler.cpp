#include <legbench/plant/lagrange_euler.h>

#include <array>
#include <cmath>

#include <Eigen/Geometry>  // cross()

#include <legbench/plant/dual_number.h>
#include <legbench/plant/joint_friction.h>

// Lagrange-Euler, the paper's equations 4-9, over six generalised coordinates
//   Q = (x_h, y_h, phi, q1, q2, q3)
// (hip position in the world, thigh angle about +Z, the three joints). For every link i the centre of
// mass h_i (eqs. 4-5) and the world inertia I_i = R_i I_mi R_i^T (eq. 6) give the geometric Jacobians
// A_i (linear) and B_i (angular) of eq. 7 and the mass matrix of eq. 8, summed over the links:
//   D6 = sum_i m_i A_i^T A_i + B_i^T I_i B_i.
// Jacobian columns: x_h, y_h translate (unit X, unit Y); phi rotates about +Z through the hip point;
// joint j rotates about z_j through o_j (links i >= j only).
//
// The same function is evaluated with Dual<6> scalars, which gives every dD6/dQ_k exactly; then
//   c_i = sum_jk (dD_ij/dQ_k - 1/2 dD_jk/dQ_i) Qd_j Qd_k          (Christoffel symbols of the first kind)
//   h_i = dV/dQ_i,  V = sum_i m_i g y_Ci                             (potential energy, gradient exactly)
// and the joint rows (3..5) of  D6 Qdd + c + h  are the joint torques, base motion included.

namespace legbench::plant {

namespace {

constexpr int kCoordinates = 6;  // x_h, y_h, phi, q1, q2, q3
constexpr int kFirstJoint = 3;   // index of q1 in Q

using Matrix6d = Eigen::Matrix<double, kCoordinates, kCoordinates>;
using Vector6d = Eigen::Matrix<double, kCoordinates, 1>;
using Dual6 = Dual<kCoordinates>;

// M v for a constant matrix M and a vector of scalars T (keeps double x Dual products cheap).
template <typename T>
Eigen::Matrix<T, 3, 1> times(const Eigen::Matrix3d& M, const Eigen::Matrix<T, 3, 1>& v) {
  return {M(0, 0) * v[0] + M(0, 1) * v[1] + M(0, 2) * v[2], M(1, 0) * v[0] + M(1, 1) * v[1] + M(1, 2) * v[2],
          M(2, 0) * v[0] + M(2, 1) * v[1] + M(2, 2) * v[2]};
}

// Mass matrix D6 (without the drives' reflected inertia) and potential energy V at Q, for a scalar T
// (double, or Dual6 for exact derivatives). Only the upper triangle is summed; the lower one is its mirror,
// so D6 is exactly symmetric.
template <typename T>
void mass_matrix_and_potential(const LegModel& model, const Eigen::Matrix<T, kCoordinates, 1>& Q,
                               Eigen::Matrix<T, kCoordinates, kCoordinates>& D6, T& V) {
  using std::cos;
  using std::sin;
  using Vec3 = Eigen::Matrix<T, 3, 1>;
  const T zero(0.0);
  const Vec3 zero3(zero, zero, zero);

  // Frame 0 in the world: x0 = (sin phi, -cos phi, 0), y0 = (-cos phi, -sin phi, 0), z0 = -Z,
  // origin o0 = hip + l_thigh x0. X, Y, Z below are the axes of the current frame, in the world.
  const T sp = sin(Q[2]);
  const T cp = cos(Q[2]);
  Vec3 X(sp, -cp, zero);
  Vec3 Y(-cp, -sp, zero);
  Vec3 Z(zero, zero, T(-1.0));
  const Vec3 hip(Q[0], Q[1], zero);
  Vec3 o = hip + X * T(model.parameters.thigh_length_m);

  std::array<Vec3, kJointCount> z;       // joint axes z_j in the world
  std::array<Vec3, kJointCount> origin;  // frame origins o_j in the world
  D6.setConstant(zero);
  V = zero;
  const double g = model.parameters.gravity_mps2;

  for (int i = 0; i < kJointCount; ++i) {
    // Frame i+1 = frame i * RotX(alpha) TransX(a) RotZ(theta) TransZ(d), applied to the axes:
    //   RotX(alpha):  Y' = ca Y + sa Z,  Z' = -sa Y + ca Z;   RotZ(theta): X'' = ct X + st Y', Y'' = -st X + ct Y'
    //   origin' = origin + a X + d Z'   (the same product as dh_transform).
    const DhRow& row = model.dh[i];
    const double ca = std::cos(row.alpha_rad);
    const double sa = std::sin(row.alpha_rad);
    const T ct = cos(Q[kFirstJoint + i]);
    const T st = sin(Q[kFirstJoint + i]);
    const Vec3 Y_alpha = Y * T(ca) + Z * T(sa);
    const Vec3 Z_alpha = Z * T(ca) - Y * T(sa);
    o += X * T(row.a_m) + Z_alpha * T(row.d_m);
    const Vec3 X_new = X * ct + Y_alpha * st;
    Y = Y_alpha * ct - X * st;
    X = X_new;
    Z = Z_alpha;
    z[i] = Z;
    origin[i] = o;

    // eqs. 4-5: centre of mass h_i in the world.
    const LinkInertial& link = model.links[i];
    const Eigen::Vector3d& c = link.com_m;
    const Vec3 h = o + X * T(c.x()) + Y * T(c.y()) + Z * T(c.z());

    // eq. 7: Jacobian columns over Q of this link's COM: A (linear, world axes) and B (angular, in the
    // link's own axes, so that eq. 6's world inertia R I R^T becomes B^T I B with the constant I).
    // Coordinates beyond joint i do not move link i: their columns are zero and are skipped.
    const int moved_by = kFirstJoint + i + 1;
    std::array<Vec3, kCoordinates> A;
    std::array<Vec3, kCoordinates> B;
    A[0] = Vec3(T(1.0), zero, zero);  // x_h: unit X
    A[1] = Vec3(zero, T(1.0), zero);  // y_h: unit Y
    B[0] = B[1] = zero3;
    const Vec3 r_hip = h - hip;       // phi: rotation about +Z through the hip
    A[2] = Vec3(-r_hip.y(), r_hip.x(), zero);
    B[2] = Vec3(X.z(), Y.z(), Z.z());  // world +Z in link axes
    for (int j = 0; j <= i; ++j) {
      A[kFirstJoint + j] = z[j].cross(h - origin[j]);
      B[kFirstJoint + j] = Vec3(X.dot(z[j]), Y.dot(z[j]), Z.dot(z[j]));
    }

    // eq. 8: D += m A^T A + B^T I B (upper triangle; B is zero for x_h and y_h).
    const T m(link.mass_kg);
    std::array<Vec3, kCoordinates> IB;
    for (int b = 2; b < moved_by; ++b) IB[b] = times(link.inertia_kgm2, B[b]);
    for (int a = 0; a < moved_by; ++a) {
      for (int b = a; b < moved_by; ++b) {
        T entry = m * A[a].dot(A[b]);
        if (a >= 2) entry += B[a].dot(IB[b]);
        D6(a, b) += entry;
      }
    }

    // Potential energy of the link: height y of its COM.
    V += m * g * h.y();
  }
  for (int a = 0; a < kCoordinates; ++a) {
    for (int b = 0; b < a; ++b) D6(a, b) = D6(b, a);
  }
}

Vector6d coordinates(const JointVector& q, const HipState& hip) {
  Vector6d Q;
  Q << hip.position_m.x(), hip.position_m.y(), hip.thigh_rad, q[0], q[1], q[2];
  return Q;
}

}  // namespace

Eigen::Matrix3d mass_matrix(const LegModel& model, const JointVector& q) {
  const Vector6d Q = coordinates(q, HipState{});
  Matrix6d D6;
  double V = 0.0;
  mass_matrix_and_potential<double>(model, Q, D6, V);
  Eigen::Matrix3d D = D6.block<3, 3>(kFirstJoint, kFirstJoint);
  D.diagonal() += model.parameters.reflected_inertia_kgm2;
  return D;
}

LagrangeEulerTerms lagrange_euler_terms(const LegModel& model, const JointVector& q, const JointVector& qd,
                                        const HipState& hip) {
  const Vector6d Q = coordinates(q, hip);
  Vector6d Qd;
  Qd << hip.velocity_mps.x(), hip.velocity_mps.y(), hip.thigh_radps, qd[0], qd[1], qd[2];

  // One pass with dual numbers: values and all six partial derivatives of D6 and V.
  Eigen::Matrix<Dual6, kCoordinates, 1> Q_dual;
  for (int k = 0; k < kCoordinates; ++k) Q_dual[k] = Dual6::variable(Q[k], k);
  Eigen::Matrix<Dual6, kCoordinates, kCoordinates> D6_dual;
  Dual6 V_dual;
  mass_matrix_and_potential<Dual6>(model, Q_dual, D6_dual, V_dual);

  Matrix6d D6;
  Matrix6d D6_dot = Matrix6d::Zero();  // dD6/dt = sum_k dD6/dQ_k Qd_k
  std::array<Matrix6d, kCoordinates> dD6;  // dD6/dQ_k
  for (int a = 0; a < kCoordinates; ++a) {
    for (int b = 0; b < kCoordinates; ++b) {
      const Dual6& entry = D6_dual(a, b);
      D6(a, b) = entry.v;
      for (int k = 0; k < kCoordinates; ++k) {
        dD6[k](a, b) = entry.d[k];
        D6_dot(a, b) += entry.d[k] * Qd[k];
      }
    }
  }

  // Christoffel: c_i = sum_jk dD_ij/dQ_k Qd_j Qd_k - 1/2 sum_jk dD_jk/dQ_i Qd_j Qd_k
  //                  = (Ddot Qd)_i - 1/2 Qd^T (dD/dQ_i) Qd.
  Vector6d c6 = D6_dot * Qd;
  for (int i = 0; i < kCoordinates; ++i) c6[i] -= 0.5 * Qd.dot(dD6[i] * Qd);

  // Gravity: h_i = dV/dQ_i.
  Vector6d h6;
  for (int i = 0; i < kCoordinates; ++i) h6[i] = V_dual.d[i];

  const Eigen::Vector3d base_acceleration(hip.acceleration_mps2.x(), hip.acceleration_mps2.y(),
                                          hip.thigh_radps2);

  LagrangeEulerTerms terms;
  terms.D = D6.block<3, 3>(kFirstJoint, kFirstJoint);
  terms.D.diagonal() += model.parameters.reflected_inertia_kgm2;  // armature (constant: no Christoffel terms)
  terms.C = c6.segment<3>(kFirstJoint);
  terms.H = h6.segment<3>(kFirstJoint);
  terms.B = joint_friction(model.parameters, qd);
  terms.base = D6.block<3, 3>(kFirstJoint, 0) * base_acceleration;
  return terms;
}

JointVector lagrange_euler_torques(const LegModel& model, const JointVector& q, const JointVector& qd,
                                   const JointVector& qdd, const HipState& hip) {
  const LagrangeEulerTerms t = lagrange_euler_terms(model, q, qd, hip);
  return t.D * qdd + t.C + t.H + t.B + t.base;
}

}  // namespace legbench::plant
