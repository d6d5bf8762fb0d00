#pragma once
// The drives of the three joints: DC motor, planetary gearhead, final linkage (ball screw + lever, or a
// fixed gear stage) and motor encoder, in SI units. The numbers live in plant/params/drives.yaml (read by
// bench/config/drive_data.h); this header holds the data and the drive-train arithmetic only.
//
// Conventions: N_total = N_gearhead x N_linkage is the speed ratio motor : joint (qd_motor = N qd).
// Efficiencies apply in the direction of power flow: when the motor drives the joint (tau qd >= 0) the
// motor supplies tau / (N eta); when the joint back-drives the motor (tau qd < 0) it needs only
// tau eta / N.

#include <array>
#include <string>

#include <legbench/plant/leg_parameters.h>

namespace legbench::plant {

struct MotorParameters {
  std::string id;    // key in drives.yaml
  std::string name;  // maker, model and winding
  double nominal_voltage_V = 0.0;
  double nominal_torque_Nm = 0.0;  // max. continuous torque
  double stall_torque_Nm = 0.0;    // at nominal voltage
  double torque_constant_Nm_per_A = 0.0;
  double speed_constant_radps_per_V = 0.0;
  double terminal_resistance_ohm = 0.0;
  double terminal_inductance_H = 0.0;
  double rotor_inertia_kgm2 = 0.0;
  double nominal_current_A = 0.0;  // max. continuous current
  double max_speed_radps = 0.0;    // max. permissible speed
};

struct GearheadParameters {
  std::string id;
  std::string name;
  double ratio = 1.0;  // input speed / output speed
  int stages = 1;
  double efficiency = 1.0;
  double mass_inertia_kgm2 = 0.0;  // referred to the input (motor) shaft
  double max_continuous_torque_Nm = 0.0;    // at the output
  double max_intermittent_torque_Nm = 0.0;  // at the output
  double max_input_speed_radps = 0.0;
};

enum class LinkageType {
  ball_screw_lever,  // ratio 2 pi lever_arm / lead
  gear_stage,        // a fixed ratio
};

struct LinkageParameters {
  std::string id;
  LinkageType type = LinkageType::gear_stage;
  double lead_m = 0.0;       // ball_screw_lever
  double lever_arm_m = 0.0;  // ball_screw_lever: effective arm about the joint axis
  double ratio = 1.0;        // gear_stage
  double efficiency = 1.0;
};

struct EncoderParameters {
  std::string id;
  std::string name;
  int counts_per_turn = 0;             // lines (cpt)
  int quadrature_counts_per_turn = 0;  // edges per motor turn, usually 4 x cpt
};

struct DriveParameters {
  std::string joint;  // "knee", "ankle_pf", "ankle_ie"
  MotorParameters motor;
  GearheadParameters gearhead;
  LinkageParameters linkage;
  EncoderParameters encoder;
  // The servo amplifier's output current limit (EPOS4: 3001h:02): the most current it ever drives. The
  // motor's short peaks need more than its nominal (continuous) current; the drive's thermal protection
  // and the bench's duty check keep the average within the nominal. 0 = twice the nominal current.
  double output_current_limit_A = 0.0;
};

// The EPOS4's factory output current limit for a motor: twice its nominal current.
double factory_output_current_limit_A(const MotorParameters& motor);
// The output current limit in force: drive.output_current_limit_A, or the factory one when it is 0.
double output_current_limit_A(const DriveParameters& drive);

// In joint order (knee, ankle_pf, ankle_ie).
using DriveSet = std::array<DriveParameters, kJointCount>;

// Speed ratio gearhead output : joint of the linkage alone.
double linkage_ratio(const LinkageParameters& linkage);
// Speed ratio motor : joint, gearhead x linkage.
double total_ratio(const DriveParameters& drive);
// Gearhead x linkage efficiency.
double total_efficiency(const DriveParameters& drive);

// Joint-side inertia of the rotor and gearhead: (J_rotor + J_gear) N_total^2, kg m^2.
double reflected_inertia_kgm2(const DriveParameters& drive);
JointVector reflected_inertias_kgm2(const DriveSet& drives);

// Motor shaft speed for a joint speed, rad/s (signed).
double motor_speed_radps(const DriveParameters& drive, double joint_speed_radps);
// Motor torque needed for a joint torque at a joint speed, N m (signed; efficiency by power flow).
double motor_torque_Nm(const DriveParameters& drive, double joint_torque_Nm, double joint_speed_radps);

// The efficiency by power flow near standstill. The hard switch above jumps by 1/eta^2 (1.9 at the knee)
// as the joint's speed changes sign under load; a stepped simulation holding a joint still would
// chatter on it, so the emulator's gear model blends it: eta^s with s = sign(torque) tanh(qd / v_s),
// 1 when the motor drives, -1 when the joint back-drives it, 0 (no loss counted) at standstill. Whatever
// compares a drive with that emulator (the model check) must count the losses the same way.
inline constexpr double kEfficiencyBlendSpeed_radps = 0.05;  // v_s, joint side
// s above; blend_speed_radps = 0 gives the hard switch (qd = 0 counts as the motor driving).
double power_flow_exponent(double torque, double joint_speed_radps, double blend_speed_radps);
// motor_torque_Nm with the blended factor: joint torque / (N eta^s).
double blended_motor_torque_Nm(const DriveParameters& drive, double joint_torque_Nm, double joint_speed_radps,
                               double blend_speed_radps = kEfficiencyBlendSpeed_radps);
// Torque at the gearhead output for a joint torque (through the linkage, efficiency by power flow).
double gearhead_output_torque_Nm(const DriveParameters& drive, double joint_torque_Nm, double joint_speed_radps);
// Terminal voltage the motor needs at a motor torque and speed, steady state: R tau / k_M + omega / k_n.
double motor_voltage_V(const MotorParameters& motor, double motor_torque_Nm, double motor_speed_radps);

// Top motor speed of the drive train: the lower of the motor's max. permissible speed and the gearhead's
// max. input speed (a zero limit counts as "no limit").
double drive_speed_limit_radps(const DriveParameters& drive);

// Encoder resolution at the joint, counts per radian.
double joint_counts_per_rad(const DriveParameters& drive);

}  // namespace legbench::plant
