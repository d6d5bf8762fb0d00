#pragma once
// Inverse dynamics of the free leg (no contact) by Simbody: the third, independent check on the
// Newton-Euler and Lagrange-Euler torques (plant-model.md, "Dynamics").
//
// The Simbody system of simbody_leg.h with free base mobilities (no Motion objects): q and u of the base
// (x_h, y_h, phi) and of the joints are set from HipState and the joint state, and
// SimbodyMatterSubsystem::calcResidualForceIgnoringConstraints gets the known udot of every mobility
// (hip accelerations and qdd) with the Force::Gravity body forces applied. The joint entries of the
// residual are the joint torques; joint friction B(qd) and the armature term reflected_inertia * qdd
// are added. The base bodies carry no mass by default; their masses would change only the base entries
// of the residual, not the joint torques (tested).
//
// Not thread-safe (keeps a Simbody State); movable. Simbody's residual operator allocates ten small
// temporaries internally on every call (and calcM a few), so unlike LegSimulation::step this is not
// allocation-free; for real-time feed-forward use newton_euler_torques().

#include <array>
#include <memory>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <legbench/plant/hip_motion.h>
#include <legbench/plant/leg_model.h>

namespace legbench::plant {

struct BaseBodies;

class SimbodyInverseDynamics {
 public:
  explicit SimbodyInverseDynamics(const LegModel& model);
  // With massive base bodies (to show they do not change the joint torques).
  SimbodyInverseDynamics(const LegModel& model, const BaseBodies& base_bodies);
  ~SimbodyInverseDynamics();
  SimbodyInverseDynamics(SimbodyInverseDynamics&&) noexcept;
  SimbodyInverseDynamics& operator=(SimbodyInverseDynamics&&) noexcept;

  // tau = D qdd + C + H + B + base terms, as newton_euler_torques().
  JointVector torques(const JointVector& q, const JointVector& qd, const JointVector& qdd,
                      const HipState& hip = {}) const;

  // All six residual entries (x_h, y_h, phi, knee, ankle_pf, ankle_ie): the base entries are the
  // generalized forces the hip must supply (forces along world X and Y at the hip centre, moment
  // about +Z). Joint entries include friction and armature.
  Eigen::Matrix<double, 6, 1> generalized_forces(const JointVector& q, const JointVector& qd,
                                                 const JointVector& qdd, const HipState& hip = {}) const;

  // Joint block of Simbody's calcM plus the armature on the diagonal.
  Eigen::Matrix3d mass_matrix(const JointVector& q) const;

  // Frames 0..4 (4 = toe) in the world from Simbody's body poses.
  std::array<Eigen::Isometry3d, 5> frames(const JointVector& q, const HipPose& hip = {}) const;

  // Heel and toe sphere centres in the world.
  std::array<Eigen::Vector3d, 2> contact_sphere_centers(const JointVector& q, const HipPose& hip = {}) const;

  const LegModel& model() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace legbench::plant
