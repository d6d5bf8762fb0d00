// Heel/toe contact: the pure Hunt-Crossley + friction function (sign, magnitude, zero when clear, belt
// drag), and the plant standing on the ground: settling to body weight, the unloaded hip lifting the
// foot, a drop without blow-up at the 1 ms step, and a foot held still on a running belt.

#include <legbench/plant/contact_force.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include <legbench/plant/leg_simulation.h>

namespace legbench::plant {
namespace {

constexpr double kG = 9.81;

ContactParameters defaults() { return ContactParameters{}; }

// Sphere centre placing the sphere's lowest point `depth` below the plane y = 0.
Eigen::Vector3d center_at_depth(const ContactParameters& p, double depth) {
  return {0.3, p.sphere_radius_m - depth, -0.1};
}

TEST(ContactForce, ZeroWhenClearOfTheGround) {
  const ContactParameters p = defaults();
  const GroundPlane ground{0.0, 0.0};
  for (double depth : {-0.05, -1e-6, 0.0}) {
    const SphereContact c =
        sphere_ground_contact(p, ground, center_at_depth(p, depth), Eigen::Vector3d(0.4, -2.0, 0.3));
    EXPECT_FALSE(c.in_contact) << depth;
    EXPECT_EQ(c.force_N, Eigen::Vector3d::Zero()) << depth;
    EXPECT_NEAR(c.penetration_m, depth, 1e-15);
  }
}

TEST(ContactForce, HuntCrossleyNormalForce) {
  const ContactParameters p = defaults();
  const GroundPlane ground{-0.95, 0.0};
  const double x = 1.5e-3;
  const Eigen::Vector3d center(0.0, -0.95 + p.sphere_radius_m - x, 0.0);

  const SphereContact still = sphere_ground_contact(p, ground, center, Eigen::Vector3d::Zero());
  const double elastic = p.stiffness_N_per_m1_5 * std::pow(x, 1.5);
  EXPECT_TRUE(still.in_contact);
  EXPECT_NEAR(still.normal_force_N, elastic, 1e-9 * elastic);
  EXPECT_NEAR(still.force_N.y(), elastic, 1e-9 * elastic);
  EXPECT_EQ(still.force_N.x(), 0.0);
  EXPECT_EQ(still.force_N.z(), 0.0);
  EXPECT_NEAR(still.point_m.y(), -0.95 - x, 1e-15);

  // Moving deeper at 0.2 m/s: f = k x^1.5 (1 + 1.5 c xdot).
  const SphereContact pressing = sphere_ground_contact(p, ground, center, Eigen::Vector3d(0.0, -0.2, 0.0));
  EXPECT_NEAR(pressing.penetration_rate_mps, 0.2, 1e-15);
  EXPECT_NEAR(pressing.normal_force_N, elastic * (1.0 + 1.5 * p.dissipation_s_per_m * 0.2), 1e-9 * elastic);

  // Separating faster than 1 / (1.5 c): the dissipation would pull; clamped to zero instead.
  const SphereContact leaving = sphere_ground_contact(p, ground, center, Eigen::Vector3d(0.0, 1.0, 0.0));
  EXPECT_FALSE(leaving.in_contact);
  EXPECT_EQ(leaving.force_N, Eigen::Vector3d::Zero());
}

TEST(ContactForce, FrictionCoefficientIsSimbodysStribeckCurve) {
  ContactParameters p = defaults();
  EXPECT_EQ(friction_coefficient(p, 0.0), 0.0);
  EXPECT_NEAR(friction_coefficient(p, p.transition_velocity_mps), p.static_friction, 1e-15);
  EXPECT_NEAR(friction_coefficient(p, 100.0), p.dynamic_friction, 1e-6);
  // Below vt it rises linearly toward the peak (with the Stribeck bump shaping it).
  const double v = 0.5 * p.transition_velocity_mps;
  EXPECT_NEAR(friction_coefficient(p, v),
              0.5 * (p.dynamic_friction + 2.0 * (p.static_friction - p.dynamic_friction) / 1.25), 1e-15);
  p.viscous_friction_s_per_m = 0.1;
  EXPECT_NEAR(friction_coefficient(p, 2.0),
              p.dynamic_friction + 2.0 * (p.static_friction - p.dynamic_friction) / (1.0 + 1600.0) + 0.2, 1e-15);
}

TEST(ContactForce, FrictionOpposesSlipWithTheCoulombMagnitude) {
  ContactParameters p = defaults();
  p.viscous_friction_s_per_m = 0.05;
  const GroundPlane ground{0.0, 0.0};
  const Eigen::Vector3d center = center_at_depth(p, 1e-3);
  const Eigen::Vector3d velocity(0.6, 0.0, -0.8);  // |slip| = 1 m/s
  const SphereContact c = sphere_ground_contact(p, ground, center, velocity);
  ASSERT_TRUE(c.in_contact);
  const double mu = friction_coefficient(p, 1.0);
  EXPECT_NEAR(mu, p.dynamic_friction + 2.0 * 0.2 / 401.0 + 0.05, 1e-15);
  const Eigen::Vector3d expected_tangential = -mu * c.normal_force_N * velocity;
  EXPECT_NEAR(c.force_N.x(), expected_tangential.x(), 1e-9);
  EXPECT_NEAR(c.force_N.z(), expected_tangential.z(), 1e-9);
  EXPECT_LT(c.force_N.x(), 0.0);
  EXPECT_GT(c.force_N.z(), 0.0);
  EXPECT_NEAR(c.slip_velocity_mps.y(), 0.0, 0.0);
}

TEST(ContactForce, SpinOfTheSphereAddsToTheSlip) {
  const ContactParameters p = defaults();
  const GroundPlane ground{0.0, 0.0};
  // Rolling: centre moving +x at v, spinning about -Z at v / r: the contact point is at rest.
  const double v = 0.3;
  const SphereContact rolling = sphere_ground_contact(p, ground, center_at_depth(p, 1e-3), Eigen::Vector3d(v, 0, 0),
                                                      Eigen::Vector3d(0, 0, -v / p.sphere_radius_m));
  EXPECT_NEAR(rolling.slip_velocity_mps.norm(), 0.0, 1e-15);
  EXPECT_EQ(rolling.force_N.x(), 0.0);
  // Spinning in place about +Z: omega x (-r Y) = +omega r X.
  const SphereContact spinning = sphere_ground_contact(p, ground, center_at_depth(p, 1e-3), Eigen::Vector3d::Zero(),
                                                       Eigen::Vector3d(0, 0, 10.0));
  EXPECT_NEAR(spinning.slip_velocity_mps.x(), 10.0 * p.sphere_radius_m, 1e-15);
  EXPECT_LT(spinning.force_N.x(), 0.0);
}

TEST(ContactForce, BeltDragsAStillFootBackwardAndCarriesAFootMovingWithIt) {
  const ContactParameters p = defaults();
  const GroundPlane belt{0.0, 1.0};  // surface moves toward -X at 1 m/s
  const Eigen::Vector3d center = center_at_depth(p, 1.2e-3);

  const SphereContact held = sphere_ground_contact(p, belt, center, Eigen::Vector3d::Zero());
  ASSERT_TRUE(held.in_contact);
  EXPECT_NEAR(held.slip_velocity_mps.x(), 1.0, 1e-15);  // foot relative to belt: +1 m/s
  EXPECT_LT(held.force_N.x(), 0.0);                     // friction on the foot: toward -X
  EXPECT_NEAR(-held.force_N.x(), friction_coefficient(p, 1.0) * held.normal_force_N, 1e-9);
  EXPECT_NEAR(-held.force_N.x() / held.normal_force_N, p.dynamic_friction, 1e-3);
  EXPECT_EQ(held.force_N.z(), 0.0);

  const SphereContact carried = sphere_ground_contact(p, belt, center, Eigen::Vector3d(-1.0, 0.0, 0.0));
  ASSERT_TRUE(carried.in_contact);
  EXPECT_NEAR(carried.slip_velocity_mps.norm(), 0.0, 1e-15);
  EXPECT_EQ(carried.force_N.x(), 0.0);
  EXPECT_EQ(carried.force_N.z(), 0.0);
  EXPECT_NEAR(carried.normal_force_N, held.normal_force_N, 1e-12);
}

// ---------------------------------------------------------------------------------------------------
// The plant on the ground. Leg straight: the sole spheres' lowest points are 0.95 m below the hip.

// Joint PD holding q_ref, computed once per 1 ms step (zero-order hold, as a drive would). The gains keep
// the discrete loop stable on each joint's inertia (the inversion joint has only 2.7e-4 kg m^2).
struct JointPd {
  JointVector kp{2000.0, 2000.0, 20.0};
  JointVector kd{20.0, 20.0, 0.05};
  JointVector q_ref = JointVector::Zero();
  JointVector operator()(const PlantState& s) const { return -(kp.cwiseProduct(s.q - q_ref) + kd.cwiseProduct(s.qd)); }
};

SimulationOptions stance_options(double load_kg) {
  SimulationOptions o;
  o.hip_mode = HipMode::loaded;
  o.load_mass_kg = load_kg;
  o.ground = true;
  o.ground_y_m = -0.95;
  return o;
}

bool finite(const PlantState& s) {
  return s.q.allFinite() && s.qd.allFinite() && s.contact.total_N().allFinite() && std::isfinite(s.hip.position_m.y());
}

TEST(ContactStance, LoadedStandingSettlesToBodyWeight) {
  const LegModel model = LegModel::build(LegParameters{});
  const FixedHip hip;  // w = 1 throughout: the load rests on the leg
  const double load = 60.0;
  LegSimulation sim(model, stance_options(load), hip);
  sim.reset(JointVector::Zero(), JointVector::Zero(), 0.0, 0.0);  // spheres just touching
  const JointPd pd;
  double max_penetration = 0.0;
  for (int i = 0; i < 5000; ++i) {
    const PlantState& s = sim.step(pd(sim.state()));
    ASSERT_TRUE(finite(s)) << "step " << i;
    max_penetration = std::max({max_penetration, s.contact.heel_penetration_m, s.contact.toe_penetration_m});
  }
  const PlantState& s = sim.state();
  const double weight = (load + model.leg_mass_kg()) * kG;
  std::cout << "[ stance ] Fy = " << s.contact.total_N().y() << " N (weight " << weight << " N), heel "
            << s.contact.heel_N.transpose() << ", toe " << s.contact.toe_N.transpose() << ", penetration "
            << s.contact.heel_penetration_m * 1e3 << " / " << s.contact.toe_penetration_m * 1e3
            << " mm, max " << max_penetration * 1e3 << " mm, hip y " << s.hip.position_m.y() << " m\n";
  EXPECT_TRUE(s.contact.heel_in_contact);
  EXPECT_TRUE(s.contact.toe_in_contact);
  EXPECT_NEAR(s.contact.total_N().y(), weight, 0.01 * weight);
  EXPECT_NEAR(s.contact.total_N().y(), weight, 1e-3);  // in fact settled to a fraction of a mN
  EXPECT_LT(std::abs(s.contact.total_N().x()), 1.0);
  EXPECT_LT(std::abs(s.contact.total_N().z()), 1e-6);
  EXPECT_LT(max_penetration, 4e-3);
  EXPECT_GT(s.contact.heel_penetration_m, 0.0);
  EXPECT_LT(std::abs(s.hip.velocity_mps.y()), 1e-5);
}

// w = 0: the vertical axis carries the load and tracks y_m; raising y_m 5 cm lifts the foot off.
class RaisedHip final : public HipMotionSource {
 public:
  HipState at(double t) const override {
    HipState h;
    const double lift = 0.05;
    if (t <= 1.0) return h;
    if (t >= 1.5) {
      h.position_m.y() = lift;
      return h;
    }
    const double s = (t - 1.0) / 0.5;  // smoothstep 3s^2 - 2s^3 over 0.5 s
    h.position_m.y() = lift * (3 * s * s - 2 * s * s * s);
    h.velocity_mps.y() = lift * (6 * s - 6 * s * s) / 0.5;
    h.acceleration_mps2.y() = lift * (6 - 12 * s) / 0.25;
    return h;
  }
  double weight_fraction(double) const override { return 0.0; }
};

TEST(ContactStance, UnloadedHipTracksTheAxisAndLiftsTheFoot) {
  const LegModel model = LegModel::build(LegParameters{});
  const RaisedHip hip;
  const SimulationOptions o = stance_options(60.0);
  LegSimulation sim(model, o, hip);
  sim.reset(JointVector::Zero(), JointVector::Zero(), 0.0, 0.0);
  const JointPd pd;
  for (int i = 0; i < 1000; ++i) ASSERT_TRUE(finite(sim.step(pd(sim.state()))));
  // Before the lift: the axis carries M g plus its spring's k (y_m - y); the ground the rest.
  const double leg_weight = model.leg_mass_kg() * kG;
  const PlantState& before = sim.state();
  EXPECT_TRUE(before.contact.heel_in_contact);
  EXPECT_NEAR(before.contact.total_N().y() + o.axis_stiffness_N_per_m * (0.0 - before.hip.position_m.y()),
              leg_weight, 1e-3 * leg_weight);
  for (int i = 1000; i < 3000; ++i) ASSERT_TRUE(finite(sim.step(pd(sim.state()))));
  const PlantState& s = sim.state();
  // The leg hangs on the axis spring: y = y_m - m_leg g / k.
  const double y_expected = 0.05 - leg_weight / o.axis_stiffness_N_per_m;
  std::cout << "[ lift ] hip y " << s.hip.position_m.y() << " m (expected " << y_expected << "), sole "
            << -s.contact.heel_penetration_m * 1e3 << " mm above the ground\n";
  EXPECT_NEAR(s.hip.position_m.y(), y_expected, 1e-5);
  EXPECT_FALSE(s.contact.heel_in_contact);
  EXPECT_FALSE(s.contact.toe_in_contact);
  EXPECT_EQ(s.contact.total_N(), Eigen::Vector3d::Zero());
  EXPECT_NEAR(s.axis_force_N, 60.0 * kG + leg_weight, 0.5);
}

TEST(ContactStance, DropOntoTheGroundStaysBoundedAtOneMillisecond) {
  const LegModel model = LegModel::build(LegParameters{});
  const FixedHip hip;
  LegSimulation sim(model, stance_options(60.0), hip);
  sim.reset(JointVector::Zero(), JointVector::Zero(), 0.0, 0.03);  // 3 cm drop, 0.77 m/s at impact
  const JointPd pd;
  double max_penetration = 0.0, max_force = 0.0;
  for (int i = 0; i < 5000; ++i) {
    const PlantState& s = sim.step(pd(sim.state()));
    ASSERT_TRUE(finite(s)) << "step " << i;
    max_penetration = std::max({max_penetration, s.contact.heel_penetration_m, s.contact.toe_penetration_m});
    max_force = std::max(max_force, s.contact.total_N().y());
  }
  const double weight = (60.0 + model.leg_mass_kg()) * kG;
  std::cout << "[ drop ] max penetration " << max_penetration * 1e3 << " mm, peak force " << max_force
            << " N, final " << sim.state().contact.total_N().y() << " N\n";
  EXPECT_LT(max_penetration, 1e-2);
  EXPECT_NEAR(sim.state().contact.total_N().y(), weight, 0.01 * weight);
}

TEST(ContactTreadmill, BeltDragsTheHeldFootBackward) {
  // The socket held 1.5 mm low (prescribed hip) presses the straight leg onto the belt; the joints are
  // held stiffly, so the foot stays (nearly) still in the world while the belt runs at 1 m/s.
  const LegModel model = LegModel::build(LegParameters{});
  HipState held;
  held.position_m = {0.0, -1.5e-3};
  const FixedHip hip(held);
  SimulationOptions o;
  o.ground = true;
  o.treadmill_speed_mps = 1.0;
  LegSimulation sim(model, o, hip);
  sim.reset(JointVector::Zero(), JointVector::Zero());
  JointPd pd;
  pd.kp = {10000.0, 3000.0, 20.0};
  pd.kd = {30.0, 10.0, 0.05};
  double max_speed = 0.0;
  for (int i = 0; i < 2000; ++i) {
    ASSERT_TRUE(finite(sim.step(pd(sim.state()))));
    if (i >= 1000) max_speed = std::max(max_speed, sim.state().qd.cwiseAbs().maxCoeff());
  }
  const PlantState& s = sim.state();
  const ContactParameters& cp = model.parameters.contact;
  ASSERT_TRUE(s.contact.heel_in_contact);
  ASSERT_TRUE(s.contact.toe_in_contact);
  EXPECT_LT(max_speed, 1e-3);  // settled: the foot is still
  // The foot slips +1 m/s relative to the belt ...
  EXPECT_NEAR(s.contact.heel_slip_mps.x(), 1.0, 1e-3);
  EXPECT_NEAR(s.contact.toe_slip_mps.x(), 1.0, 1e-3);
  // ... and each sphere's friction opposes the slip (toward -X) with mu(v_slip) f_n, mu(1 m/s) ~ mu_d.
  for (const auto& [force, slip] : {std::pair{s.contact.heel_N, s.contact.heel_slip_mps},
                                    std::pair{s.contact.toe_N, s.contact.toe_slip_mps}}) {
    EXPECT_LT(force.x(), 0.0);
    EXPECT_NEAR(-force.x(), friction_coefficient(cp, slip.norm()) * force.y() * slip.x() / slip.norm(),
                1e-9 * force.y());
  }
  const Eigen::Vector3d total = s.contact.total_N();
  std::cout << "[ belt ] total " << total.transpose() << " N, -Fx/Fy = " << -total.x() / total.y() << "\n";
  EXPECT_GT(total.y(), 100.0);
  EXPECT_NEAR(-total.x() / total.y(), cp.dynamic_friction, 0.01 * cp.dynamic_friction);
  EXPECT_NEAR(total.z(), 0.0, 1e-3);
}

}  // namespace
}  // namespace legbench::plant
