#include <legbench/plant/simbody_inverse_dynamics.h>

#include <legbench/plant/joint_friction.h>
#include <legbench/plant/simbody_leg.h>

namespace legbench::plant {

struct SimbodyInverseDynamics::Impl {
  Impl(const LegModel& model, const BaseBodies& base)
      : leg(model, BaseMotion::free, base, nullptr, false),
        mobility_forces(SimbodyLeg::kMobilities, 0.0),
        known_udot(SimbodyLeg::kMobilities, 0.0),
        residual(SimbodyLeg::kMobilities, 0.0),
        mass(SimbodyLeg::kMobilities, SimbodyLeg::kMobilities, 0.0) {}

  SimTK::State& set(const JointVector& q, const JointVector& qd, const HipState& hip, SimTK::Stage stage) {
    SimTK::State& s = leg.state();
    leg.set_base(s, hip.position_m.x(), hip.position_m.y(), hip.thigh_rad, hip.velocity_mps.x(),
                 hip.velocity_mps.y(), hip.thigh_radps);
    leg.set_joints(s, q, qd);
    leg.system().realize(s, stage);
    return s;
  }

  SimbodyLeg leg;
  SimTK::Vector mobility_forces, known_udot, residual;
  SimTK::Matrix mass;
};

SimbodyInverseDynamics::SimbodyInverseDynamics(const LegModel& model)
    : SimbodyInverseDynamics(model, BaseBodies{}) {}

SimbodyInverseDynamics::SimbodyInverseDynamics(const LegModel& model, const BaseBodies& base_bodies)
    : impl_(std::make_unique<Impl>(model, base_bodies)) {}

SimbodyInverseDynamics::~SimbodyInverseDynamics() = default;
SimbodyInverseDynamics::SimbodyInverseDynamics(SimbodyInverseDynamics&&) noexcept = default;
SimbodyInverseDynamics& SimbodyInverseDynamics::operator=(SimbodyInverseDynamics&&) noexcept = default;

Eigen::Matrix<double, 6, 1> SimbodyInverseDynamics::generalized_forces(const JointVector& q, const JointVector& qd,
                                                                       const JointVector& qdd,
                                                                       const HipState& hip) const {
  Impl& m = *impl_;
  const SimTK::State& s = m.set(q, qd, hip, SimTK::Stage::Velocity);
  m.known_udot[SimbodyLeg::kHipX] = hip.acceleration_mps2.x();
  m.known_udot[SimbodyLeg::kHipY] = hip.acceleration_mps2.y();
  m.known_udot[SimbodyLeg::kThigh] = hip.thigh_radps2;
  for (int i = 0; i < kJointCount; ++i) m.known_udot[SimbodyLeg::kFirstJoint + i] = qdd[i];
  // Force::Gravity's body forces are a Position-stage cache of the element.
  m.leg.matter().calcResidualForceIgnoringConstraints(s, m.mobility_forces, m.leg.gravity().getBodyForces(s),
                                                      m.known_udot, m.residual);
  const LegParameters& p = m.leg.model().parameters;
  const JointVector extra = joint_friction(p, qd) + p.reflected_inertia_kgm2.cwiseProduct(qdd);
  Eigen::Matrix<double, 6, 1> f;
  for (int i = 0; i < SimbodyLeg::kMobilities; ++i) f[i] = m.residual[i];
  f.tail<3>() += extra;
  return f;
}

JointVector SimbodyInverseDynamics::torques(const JointVector& q, const JointVector& qd, const JointVector& qdd,
                                            const HipState& hip) const {
  return generalized_forces(q, qd, qdd, hip).tail<3>();
}

Eigen::Matrix3d SimbodyInverseDynamics::mass_matrix(const JointVector& q) const {
  Impl& m = *impl_;
  const SimTK::State& s = m.set(q, JointVector::Zero(), HipState{}, SimTK::Stage::Position);
  m.leg.matter().calcM(s, m.mass);
  Eigen::Matrix3d d;
  for (int r = 0; r < kJointCount; ++r) {
    for (int c = 0; c < kJointCount; ++c) d(r, c) = m.mass(SimbodyLeg::kFirstJoint + r, SimbodyLeg::kFirstJoint + c);
  }
  d.diagonal() += m.leg.model().parameters.reflected_inertia_kgm2;
  return d;
}

std::array<Eigen::Isometry3d, 5> SimbodyInverseDynamics::frames(const JointVector& q, const HipPose& hip) const {
  HipState h;
  h.position_m = hip.position_m;
  h.thigh_rad = hip.thigh_rad;
  Impl& m = *impl_;
  return m.leg.frames(m.set(q, JointVector::Zero(), h, SimTK::Stage::Position));
}

std::array<Eigen::Vector3d, 2> SimbodyInverseDynamics::contact_sphere_centers(const JointVector& q,
                                                                             const HipPose& hip) const {
  HipState h;
  h.position_m = hip.position_m;
  h.thigh_rad = hip.thigh_rad;
  Impl& m = *impl_;
  const SimTK::State& s = m.set(q, JointVector::Zero(), h, SimTK::Stage::Position);
  const ContactParameters& c = m.leg.model().parameters.contact;
  const SimTK::MobilizedBody& foot = m.leg.link(2);
  return {to_eigen(foot.findStationLocationInGround(s, to_simtk(c.heel_center_frame3_m))),
          to_eigen(foot.findStationLocationInGround(s, to_simtk(c.toe_center_frame3_m)))};
}

const LegModel& SimbodyInverseDynamics::model() const { return impl_->leg.model(); }

}  // namespace legbench::plant
