// contact_joint_torques against the Simbody plant: with the foot pressed into the ground and sliding
// (so both the normal and the friction forces act), the joint torques the drives apply equal the
// inverse dynamics of the state the plant reaches minus the contact's joint torques, to 1e-6 N m.
// This is the stance half of the daemon's model check (bench/report/model_check.h).

#include <legbench/plant/contact_torque.h>

#include <iostream>
#include <numbers>

#include <gtest/gtest.h>

#include <legbench/plant/kinematics.h>
#include <legbench/plant/leg_simulation.h>
#include <legbench/plant/newton_euler.h>

namespace legbench::plant {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(ContactTorque, InverseDynamicsMinusContactIsTheDriveTorqueInStance) {
  LegParameters parameters;
  parameters.viscous_friction_Nms_per_rad = {0.12, 0.08, 0.03};
  parameters.reflected_inertia_kgm2 = {0.167, 0.167, 0.041};
  const LegModel model = LegModel::build(parameters);
  const FixedHip hip;
  const JointVector q(10 * kDeg, -5 * kDeg, 3 * kDeg);
  // The ground 2 mm above the lower sphere's lowest point: a firm contact.
  const LegFrames frames = forward_kinematics(model, q, hip.at(0.0).pose());
  const double r = parameters.contact.sphere_radius_m;
  const double heel_y = (frames.world_from[3] * parameters.contact.heel_center_frame3_m).y() - r;
  const double toe_y = (frames.world_from[3] * parameters.contact.toe_center_frame3_m).y() - r;
  SimulationOptions options;
  options.ground = true;
  options.ground_y_m = std::min(heel_y, toe_y) + 0.002;
  options.treadmill_speed_mps = 0.5;  // the belt drags the foot: friction along x
  options.friction_implicitness = 0.0;  // accelerations() then solves the exact equations of motion
  LegSimulation simulation(model, options, hip);
  simulation.reset(q, JointVector(0.4, -0.3, 0.2));
  const JointVector tau(3.0, -1.5, 0.4);
  (void)simulation.step(tau);  // realizes the contact of a state in the ground
  const PlantState& state = simulation.state();
  ASSERT_TRUE(state.contact.heel_in_contact || state.contact.toe_in_contact);
  ASSERT_GT(std::abs(state.contact.total_N().x()), 1.0) << "no friction force to test";
  const JointVector qdd = simulation.accelerations(tau);
  const HipState hip_state = hip.at(state.t_s);
  const JointVector contact = contact_joint_torques(model, state.q, hip_state.pose(), state.contact.heel_N, state.contact.toe_N);
  const JointVector drives = newton_euler_torques(model, state.q, state.qd, qdd, hip_state) - contact;
  std::cout << "[ report ] stance: contact forces heel " << state.contact.heel_N.transpose() << " toe "
            << state.contact.toe_N.transpose() << " N, their joint torques " << contact.transpose() << " N m\n";
  EXPECT_GT(contact.cwiseAbs().maxCoeff(), 1.0);  // the contact matters
  for (int j = 0; j < kJointCount; ++j) EXPECT_NEAR(drives[j], tau[j], 1e-6) << j;
}

}  // namespace
}  // namespace legbench::plant
