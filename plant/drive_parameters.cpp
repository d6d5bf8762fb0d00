#include <legbench/plant/drive_parameters.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace legbench::plant {

namespace {

// Divide by eta when power flows from the motor to the joint, multiply when it flows back.
double through_efficiency(double torque, double speed, double efficiency) {
  return torque * speed >= 0.0 ? torque / efficiency : torque * efficiency;
}

}  // namespace

double linkage_ratio(const LinkageParameters& linkage) {
  switch (linkage.type) {
    case LinkageType::ball_screw_lever:
      return 2.0 * std::numbers::pi * linkage.lever_arm_m / linkage.lead_m;
    case LinkageType::gear_stage:
      return linkage.ratio;
  }
  return linkage.ratio;
}

double total_ratio(const DriveParameters& drive) { return drive.gearhead.ratio * linkage_ratio(drive.linkage); }

double factory_output_current_limit_A(const MotorParameters& motor) { return 2.0 * motor.nominal_current_A; }

double output_current_limit_A(const DriveParameters& drive) {
  return drive.output_current_limit_A > 0.0 ? drive.output_current_limit_A : factory_output_current_limit_A(drive.motor);
}

double total_efficiency(const DriveParameters& drive) {
  return drive.gearhead.efficiency * drive.linkage.efficiency;
}

double reflected_inertia_kgm2(const DriveParameters& drive) {
  const double n = total_ratio(drive);
  return (drive.motor.rotor_inertia_kgm2 + drive.gearhead.mass_inertia_kgm2) * n * n;
}

JointVector reflected_inertias_kgm2(const DriveSet& drives) {
  JointVector out;
  for (int i = 0; i < kJointCount; ++i) out[i] = reflected_inertia_kgm2(drives[i]);
  return out;
}

double motor_speed_radps(const DriveParameters& drive, double joint_speed_radps) {
  return total_ratio(drive) * joint_speed_radps;
}

double motor_torque_Nm(const DriveParameters& drive, double joint_torque_Nm, double joint_speed_radps) {
  return through_efficiency(joint_torque_Nm, joint_speed_radps, total_efficiency(drive)) / total_ratio(drive);
}

double power_flow_exponent(double torque, double joint_speed_radps, double blend_speed_radps) {
  if (torque == 0.0) return 0.0;
  const double sign = torque > 0.0 ? 1.0 : -1.0;
  if (blend_speed_radps <= 0.0) return joint_speed_radps * sign >= 0.0 ? 1.0 : -1.0;
  return sign * std::tanh(joint_speed_radps / blend_speed_radps);
}

double blended_motor_torque_Nm(const DriveParameters& drive, double joint_torque_Nm, double joint_speed_radps,
                               double blend_speed_radps) {
  const double s = power_flow_exponent(joint_torque_Nm, joint_speed_radps, blend_speed_radps);
  return joint_torque_Nm / (total_ratio(drive) * std::pow(total_efficiency(drive), s));
}

double gearhead_output_torque_Nm(const DriveParameters& drive, double joint_torque_Nm, double joint_speed_radps) {
  return through_efficiency(joint_torque_Nm, joint_speed_radps, drive.linkage.efficiency) /
         linkage_ratio(drive.linkage);
}

double motor_voltage_V(const MotorParameters& motor, double motor_torque_Nm, double motor_speed_radps) {
  return motor.terminal_resistance_ohm * motor_torque_Nm / motor.torque_constant_Nm_per_A +
         motor_speed_radps / motor.speed_constant_radps_per_V;
}

double drive_speed_limit_radps(const DriveParameters& drive) {
  const double motor = drive.motor.max_speed_radps;
  const double gear = drive.gearhead.max_input_speed_radps;
  if (motor <= 0.0) return gear;
  if (gear <= 0.0) return motor;
  return std::min(motor, gear);
}

double joint_counts_per_rad(const DriveParameters& drive) {
  return drive.encoder.quadrature_counts_per_turn * total_ratio(drive) / (2.0 * std::numbers::pi);
}

}  // namespace legbench::plant
