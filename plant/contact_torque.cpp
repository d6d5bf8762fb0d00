#include <legbench/plant/contact_torque.h>

#include <legbench/plant/kinematics.h>

namespace legbench::plant {

JointVector contact_joint_torques(const LegModel& model, const JointVector& q, const HipPose& hip,
                                  const Eigen::Vector3d& heel_force_N, const Eigen::Vector3d& toe_force_N) {
  const LegFrames frames = forward_kinematics(model, q, hip);
  const ContactParameters& contact = model.parameters.contact;
  const Eigen::Isometry3d& foot = frames.world_from[3];
  // The lowest point of each sphere: the world's -y from its centre (the ground's normal is +y).
  const Eigen::Vector3d down(0.0, -contact.sphere_radius_m, 0.0);
  const Eigen::Vector3d heel_point = foot * contact.heel_center_frame3_m + down;
  const Eigen::Vector3d toe_point = foot * contact.toe_center_frame3_m + down;
  JointVector torque;
  for (int j = 0; j < kJointCount; ++j) {
    const Eigen::Isometry3d& frame = frames.world_from[j + 1];
    const Eigen::Vector3d axis = frame.linear().col(2);
    const Eigen::Vector3d origin = frame.translation();
    torque[j] = axis.dot((heel_point - origin).cross(heel_force_N) + (toe_point - origin).cross(toe_force_N));
  }
  return torque;
}

}  // namespace legbench::plant
