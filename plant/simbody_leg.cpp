#include <legbench/plant/simbody_leg.h>

#include <stdexcept>
#include <string>

#include <legbench/plant/joint_friction.h>

namespace legbench::plant {

namespace {

using SimTK::Inertia;
using SimTK::MassProperties;
using SimTK::MobilizedBody;
using SimTK::Rotation;
using SimTK::SpatialVec;
using SimTK::Transform;
using SimTK::Vec3;

// Inertia about the body origin from one about the COM (both in the body frame).
Inertia inertia_about_origin(double mass, const Eigen::Vector3d& com, const Eigen::Matrix3d& about_com) {
  const Eigen::Matrix3d i =
      about_com + mass * (com.squaredNorm() * Eigen::Matrix3d::Identity() - com * com.transpose());
  return Inertia(i(0, 0), i(1, 1), i(2, 2), 0.5 * (i(0, 1) + i(1, 0)), 0.5 * (i(0, 2) + i(2, 0)),
                 0.5 * (i(1, 2) + i(2, 1)));
}

SimTK::Body rigid_body(double mass, const Eigen::Vector3d& com, const Eigen::Matrix3d& about_com) {
  if (mass == 0.0 && about_com.isZero(0.0)) return SimTK::Body::Massless();
  return SimTK::Body::Rigid(MassProperties(mass, to_simtk(com), inertia_about_origin(mass, com, about_com)));
}

// The fixed part of a modified D-H link transform: RotX(alpha) TransX(a).
Transform dh_fixed(const DhRow& row) { return Transform(Rotation(row.alpha_rad, SimTK::XAxis), Vec3(row.a_m, 0, 0)); }

// udot of the Planar base (phi, x, y) prescribed from the hip sampler; y_dd = 0 unless prescribed.
class HipAccelerationMotion final : public SimTK::Motion::Custom::Implementation {
 public:
  HipAccelerationMotion(const HipSampler* sampler, bool prescribe_vertical)
      : sampler_(sampler), prescribe_vertical_(prescribe_vertical) {}

  SimTK::Motion::Level getLevel(const SimTK::State&) const override { return SimTK::Motion::Acceleration; }

  void calcPrescribedAcceleration(const SimTK::State& s, int nu, SimTK::Real* udot) const override {
    (void)nu;
    const HipState& h = sampler_->at(s.getTime());
    udot[0] = h.thigh_radps2;
    udot[1] = h.acceleration_mps2.x();
    udot[2] = prescribe_vertical_ ? h.acceleration_mps2.y() : 0.0;
  }

 private:
  const HipSampler* sampler_;
  bool prescribe_vertical_;
};

// Drive torques, joint friction, the loaded hip's vertical axis, heel and toe contact.
class LegForceElement final : public SimTK::Force::Custom::Implementation {
 public:
  LegForceElement(const LegModel* model, const HipSampler* sampler, const LegForceInputs* inputs,
                  LegForceOutputs* outputs, const MobilizedBody& foot)
      : model_(model), sampler_(sampler), inputs_(inputs), outputs_(outputs), foot_(foot) {}

  void calcForce(const SimTK::State& s, SimTK::Vector_<SpatialVec>& body_forces, SimTK::Vector_<Vec3>&,
                 SimTK::Vector& mobility_forces) const override {
    const LegForceInputs& in = *inputs_;
    LegForceOutputs& out = *outputs_;
    const SimTK::Vector& u = s.getU();
    const SimTK::Vector& q = s.getQ();

    JointVector qd(u[SimbodyLeg::kFirstJoint], u[SimbodyLeg::kFirstJoint + 1], u[SimbodyLeg::kFirstJoint + 2]);
    out.friction_Nm = in.joint_friction ? joint_friction(model_->parameters, qd) : JointVector::Zero();
    for (int i = 0; i < kJointCount; ++i) {
      mobility_forces[SimbodyLeg::kFirstJoint + i] += in.joint_torque_Nm[i] - out.friction_Nm[i];
    }

    out.axis_force_N = 0.0;
    if (in.vertical_axis) {
      const double t = s.getTime();
      const HipState& h = sampler_->at(t);
      const double w = sampler_->weight_fraction(t);
      out.axis_force_N = (1.0 - w) * (in.axis_load_mass_kg * model_->parameters.gravity_mps2 +
                                      in.axis_stiffness_N_per_m * (h.position_m.y() - q[SimbodyLeg::kHipY]) +
                                      in.axis_damping_Ns_per_m * (h.velocity_mps.y() - u[SimbodyLeg::kHipY]));
      mobility_forces[SimbodyLeg::kHipY] += out.axis_force_N;
    }

    if (in.contact) {
      const ContactParameters& cp = model_->parameters.contact;
      const Transform& x_gb = foot_.getBodyTransform(s);
      const SpatialVec& v_gb = foot_.getBodyVelocity(s);
      const Eigen::Vector3d origin = to_eigen(x_gb.p());
      const Eigen::Vector3d omega = to_eigen(v_gb[0]);
      const Eigen::Vector3d v_origin = to_eigen(v_gb[1]);
      SpatialVec& f_foot = body_forces[foot_.getMobilizedBodyIndex()];
      auto sphere = [&](const Eigen::Vector3d& center_in_foot, SphereContact& result) {
        const Eigen::Vector3d r = to_eigen(x_gb.R() * to_simtk(center_in_foot));
        result = sphere_ground_contact(cp, in.ground, origin + r, v_origin + omega.cross(r), omega);
        if (result.in_contact) {
          const Eigen::Vector3d arm = result.point_m - origin;
          f_foot[0] += to_simtk(arm.cross(result.force_N));
          f_foot[1] += to_simtk(result.force_N);
        }
      };
      sphere(cp.heel_center_frame3_m, out.heel);
      sphere(cp.toe_center_frame3_m, out.toe);
    } else {
      out.heel = SphereContact{};
      out.toe = SphereContact{};
    }
  }

  // Only gravity contributes to the reported potential energy; the contact and axis springs do not.
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }

 private:
  const LegModel* model_;
  const HipSampler* sampler_;
  const LegForceInputs* inputs_;
  LegForceOutputs* outputs_;
  MobilizedBody foot_;
};

}  // namespace

Eigen::Isometry3d to_eigen(const SimTK::Transform& x) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t.linear()(r, c) = x.R().asMat33()(r, c);
    t.translation()[r] = x.p()[r];
  }
  return t;
}

const HipState& HipSampler::at(double t_s) const {
  if (!state_valid_ || t_s != t_state_) {
    state_ = source_ ? source_->at(t_s) : HipState{};
    t_state_ = t_s;
    state_valid_ = true;
  }
  return state_;
}

double HipSampler::weight_fraction(double t_s) const {
  if (!weight_valid_ || t_s != t_weight_) {
    weight_ = source_ ? source_->weight_fraction(t_s) : 1.0;
    t_weight_ = t_s;
    weight_valid_ = true;
  }
  return weight_;
}

SimbodyLeg::SimbodyLeg(const LegModel& model, BaseMotion base, const BaseBodies& base_bodies,
                       const HipMotionSource* hip, bool with_force_element, bool prescribe_vertical)
    : model_(model),
      base_(base),
      base_bodies_(base_bodies),
      sampler_(std::make_unique<HipSampler>(hip)),
      inputs_(std::make_unique<LegForceInputs>()),
      outputs_(std::make_unique<LegForceOutputs>()),
      matter_(system_),
      forces_(system_),
      gravity_(forces_, matter_, -SimTK::YAxis, model.parameters.gravity_mps2),
      prescribe_vertical_(prescribe_vertical) {
  if (base != BaseMotion::free && hip == nullptr) {
    throw std::invalid_argument("SimbodyLeg: a prescribed base needs a HipMotionSource");
  }
  if (!(base_bodies.load_mass_kg >= 0.0) || !(base_bodies.thigh_mass_kg >= 0.0) ||
      !(base_bodies.thigh_inertia_kgm2 >= 0.0)) {
    throw std::invalid_argument("SimbodyLeg: base masses and inertia must be >= 0");
  }
  // Simbody's own decoration/visualisation is never used.
  matter_.setShowDefaultGeometry(false);

  // The load is a point mass at the hip centre (the body origin); the thigh mass sits at its COM.
  const double base_mass = base_bodies.load_mass_kg + base_bodies.thigh_mass_kg;
  Eigen::Vector3d base_com = Eigen::Vector3d::Zero();
  if (base_mass > 0.0) base_com = base_bodies.thigh_mass_kg / base_mass * base_bodies.thigh_com_m;
  // Inertia about the combined COM: the thigh's own, plus both point masses' offsets from it.
  const Eigen::Vector3d r_load = -base_com, r_thigh = base_bodies.thigh_com_m - base_com;
  auto point = [](double m, const Eigen::Vector3d& r) {
    return Eigen::Matrix3d(m * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose()));
  };
  const Eigen::Matrix3d base_inertia = base_bodies.thigh_inertia_kgm2 * Eigen::Matrix3d::Identity() +
                                       point(base_bodies.load_mass_kg, r_load) +
                                       point(base_bodies.thigh_mass_kg, r_thigh);
  thigh_ = MobilizedBody::Planar(matter_.Ground(), Transform(), rigid_body(base_mass, base_com, base_inertia),
                                 Transform());

  // Frame 0 in the thigh frame (phi = 0): x0 = -Y, y0 = -X, z0 = -Z, at the knee, l_thigh below the hip.
  const SimTK::Mat33 r_t0(0, -1, 0,  //
                          -1, 0, 0,  //
                          0, 0, -1);
  thigh_from_frame0_ = Transform(Rotation(r_t0, true), Vec3(0, -model.parameters.thigh_length_m, 0));
  toe_in_foot_ = Vec3(0, 0, model.toe_d_m);

  MobilizedBody parent = thigh_;
  Transform parent_from_previous_frame = thigh_from_frame0_;
  for (int i = 0; i < kJointCount; ++i) {
    const LinkInertial& link = model.links[i];
    const DhRow& row = model.dh[i];
    // T(i-1 -> i) = [RotX(alpha) TransX(a)] (fixed, = F) * RotZ(theta) (the pin) * TransZ(d) (M in child).
    links_[i] = MobilizedBody::Pin(parent, parent_from_previous_frame * dh_fixed(row),
                                   rigid_body(link.mass_kg, link.com_m, link.inertia_kgm2),
                                   Transform(Vec3(0, 0, -row.d_m)));
    parent = links_[i];
    parent_from_previous_frame = Transform();
  }

  if (base == BaseMotion::prescribed) {
    SimTK::Motion::Custom(thigh_, new HipAccelerationMotion(sampler_.get(), prescribe_vertical));
  }
  if (with_force_element) {
    SimTK::Force::Custom(forces_,
                         new LegForceElement(&model_, sampler_.get(), inputs_.get(), outputs_.get(), links_[2]));
  }

  state_ = system_.realizeTopology();
  system_.realizeModel(state_);
  system_.realize(state_, SimTK::Stage::Instance);

  if (state_.getNU() != kMobilities || state_.getNQ() != kMobilities) {
    throw std::logic_error("SimbodyLeg: expected 6 mobilities, got " + std::to_string(state_.getNU()));
  }
  const std::array<const MobilizedBody*, 4> order{&thigh_, &links_[0], &links_[1], &links_[2]};
  const std::array<int, 4> first{kThigh, kFirstJoint, kFirstJoint + 1, kFirstJoint + 2};
  for (int i = 0; i < 4; ++i) {
    if (int(order[i]->getFirstUIndex(state_)) != first[i] || int(order[i]->getFirstQIndex(state_)) != first[i]) {
      throw std::logic_error("SimbodyLeg: unexpected mobility order");
    }
  }
  motion_forces_.resize(kMobilities);
}

SimbodyLeg::~SimbodyLeg() = default;

double SimbodyLeg::vertical_motion_force(const SimTK::State& s) const {
  matter_.findMotionForces(s, motion_forces_);
  return motion_forces_[kHipY];
}

void SimbodyLeg::set_base(SimTK::State& s, double x, double y, double phi, double xd, double yd,
                          double phid) const {
  SimTK::Vector& q = s.updQ();
  q[kHipX] = x;
  q[kHipY] = y;
  q[kThigh] = phi;
  SimTK::Vector& u = s.updU();
  u[kHipX] = xd;
  u[kHipY] = yd;
  u[kThigh] = phid;
}

void SimbodyLeg::set_joints(SimTK::State& s, const JointVector& q, const JointVector& qd) const {
  SimTK::Vector& sq = s.updQ();
  SimTK::Vector& su = s.updU();
  for (int i = 0; i < kJointCount; ++i) {
    sq[kFirstJoint + i] = q[i];
    su[kFirstJoint + i] = qd[i];
  }
}

std::array<Eigen::Isometry3d, 5> SimbodyLeg::frames(const SimTK::State& s) const {
  std::array<Eigen::Isometry3d, 5> f;
  f[0] = to_eigen(thigh_.getBodyTransform(s) * thigh_from_frame0_);
  for (int i = 0; i < kJointCount; ++i) f[i + 1] = to_eigen(links_[i].getBodyTransform(s));
  f[4] = to_eigen(links_[2].getBodyTransform(s) * Transform(toe_in_foot_));
  return f;
}

Eigen::Matrix4d SimbodyLeg::slider_and_joint_mass_matrix(const SimTK::State& s) const {
  // Coordinate 0 = hip y (every body translates along Y), 1..3 = joints (link k >= j rotates about z_j
  // through o_j). M_ab = sum_k m_k v_ka . v_kb + w_ka^T I_k w_kb with v at each link's COM.
  std::array<Eigen::Vector3d, kJointCount> axis, origin, com;
  std::array<Eigen::Matrix3d, kJointCount> inertia;
  for (int k = 0; k < kJointCount; ++k) {
    const Eigen::Isometry3d x = to_eigen(links_[k].getBodyTransform(s));
    axis[k] = x.linear().col(2);
    origin[k] = x.translation();
    com[k] = x * model_.links[k].com_m;
    inertia[k] = x.linear() * model_.links[k].inertia_kgm2 * x.linear().transpose();
  }
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = base_bodies_.load_mass_kg + base_bodies_.thigh_mass_kg + model_.leg_mass_kg();
  for (int k = 0; k < kJointCount; ++k) {
    const double mk = model_.links[k].mass_kg;
    std::array<Eigen::Vector3d, kJointCount> v;  // COM velocity of link k per unit rate of joint j <= k
    for (int j = 0; j <= k; ++j) {
      v[j] = axis[j].cross(com[k] - origin[j]);
      m(0, j + 1) += mk * v[j].y();
    }
    for (int a = 0; a <= k; ++a) {
      for (int b = a; b <= k; ++b) {
        m(a + 1, b + 1) += mk * v[a].dot(v[b]) + axis[a].dot(inertia[k] * axis[b]);
      }
    }
  }
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < a; ++b) m(a, b) = m(b, a);
  }
  return m;
}

Eigen::Vector4d SimbodyLeg::free_residual(const SimTK::State& s, const Eigen::Vector3d& base_udot) const {
  const SimTK::Vector_<SpatialVec>& body_forces = system_.getRigidBodyForces(s, SimTK::Stage::Dynamics);
  const SimTK::Vector& mobility_forces = system_.getMobilityForces(s, SimTK::Stage::Dynamics);
  const double phi_dd = base_udot[0];
  const Eigen::Vector3d hip_acc(base_udot[1], base_udot[2], 0.0);
  const Eigen::Vector3d hip = to_eigen(thigh_.getBodyTransform(s).p());

  // Net spatial force (moment about the body origin, force), Ground frame, that each body's motion
  // needs beyond what the applied forces supply, with zero free accelerations.
  auto net_force = [&](const MobilizedBody& body, const Eigen::Vector3d& origin, double mass,
                       const Eigen::Vector3d& com, const Eigen::Matrix3d& inertia_origin,
                       Eigen::Vector3d& moment, Eigen::Vector3d& force) {
    const Eigen::Vector3d alpha(0.0, 0.0, phi_dd);
    const Eigen::Vector3d a = hip_acc + alpha.cross(origin - hip);
    const SpatialVec& centrifugal = matter_.getTotalCentrifugalForces(s, body.getMobilizedBodyIndex());
    const SpatialVec& applied = body_forces[body.getMobilizedBodyIndex()];
    moment = inertia_origin * alpha + mass * com.cross(a) + to_eigen(centrifugal[0]) - to_eigen(applied[0]);
    force = mass * (a + alpha.cross(com)) + to_eigen(centrifugal[1]) - to_eigen(applied[1]);
  };

  Eigen::Vector4d r = Eigen::Vector4d::Zero();
  {  // base body: its mass properties are the ones it was built with
    const SimTK::MassProperties& mp = thigh_.getBodyMassProperties(s);
    const Eigen::Matrix3d rot = to_eigen(thigh_.getBodyTransform(s)).linear();
    const SimTK::Inertia i_o = mp.calcInertia();
    Eigen::Matrix3d i_b;
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) i_b(a, b) = i_o.toMat33()(a, b);
    }
    Eigen::Vector3d moment, force;
    net_force(thigh_, hip, mp.getMass(), rot * to_eigen(mp.getMassCenter()), rot * i_b * rot.transpose(), moment,
              force);
    r[0] += force.y();
  }
  std::array<Eigen::Vector3d, kJointCount> axis, origin, moment, force;
  for (int k = 0; k < kJointCount; ++k) {
    const Eigen::Isometry3d x = to_eigen(links_[k].getBodyTransform(s));
    axis[k] = x.linear().col(2);
    origin[k] = x.translation();
    const LinkInertial& link = model_.links[k];
    const Eigen::Vector3d c = x.linear() * link.com_m;
    const Eigen::Matrix3d i_com = x.linear() * link.inertia_kgm2 * x.linear().transpose();
    const Eigen::Matrix3d i_origin =
        i_com + link.mass_kg * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
    net_force(links_[k], origin[k], link.mass_kg, c, i_origin, moment[k], force[k]);
    r[0] += force[k].y();
  }
  r[0] -= mobility_forces[kHipY];
  for (int j = 0; j < kJointCount; ++j) {
    double rj = -mobility_forces[kFirstJoint + j];
    for (int k = j; k < kJointCount; ++k) {
      rj += axis[j].dot(moment[k]) + axis[j].cross(origin[k] - origin[j]).dot(force[k]);
    }
    r[j + 1] = rj;
  }
  return r;
}

Eigen::Matrix4d SimbodyLeg::contact_friction_damping(const SimTK::State& s) const {
  Eigen::Matrix4d d = Eigen::Matrix4d::Zero();
  const ContactParameters& cp = model_.parameters.contact;
  std::array<Eigen::Vector3d, kJointCount> axis, origin;
  bool poses = false;
  for (const SphereContact* c : {&outputs_->heel, &outputs_->toe}) {
    if (!c->in_contact) continue;
    if (!poses) {
      for (int k = 0; k < kJointCount; ++k) {
        const Eigen::Isometry3d x = to_eigen(links_[k].getBodyTransform(s));
        axis[k] = x.linear().col(2);
        origin[k] = x.translation();
      }
      poses = true;
    }
    const double v = c->slip_velocity_mps.norm();
    const double slope = v > 0.0 ? c->normal_force_N * friction_coefficient(cp, v) / v
                                 : c->normal_force_N * ((2.0 * cp.static_friction - cp.dynamic_friction) /
                                                            cp.transition_velocity_mps +
                                                        cp.viscous_friction_s_per_m);
    Eigen::Matrix<double, 3, 4> j;
    j.col(0) = Eigen::Vector3d::UnitY();
    for (int k = 0; k < kJointCount; ++k) j.col(k + 1) = axis[k].cross(c->point_m - origin[k]);
    j.row(1).setZero();  // tangential part only (world x and z)
    d.noalias() += slope * j.transpose() * j;
  }
  return d;
}

}  // namespace legbench::plant
