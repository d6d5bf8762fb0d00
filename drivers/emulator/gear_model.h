#pragma once
// The drive train between motor and joint, gearhead x final linkage, as the emulator transmits it:
// the total ratio N (qd_motor = N qd), the efficiency applied by the direction of power flow, and an
// optional backlash (a dead band: play in the transmission).
//
// Efficiency, the convention of plant/drive_parameters.h (plant::motor_torque_Nm), seen from the motor:
//   motor drives the joint (tau_motor and qd of one sign):  tau_joint = eta N tau_motor
//   joint back-drives the motor (opposite signs):           tau_joint = N tau_motor / eta
// so that joint_torque_Nm(motor_torque_for_joint_Nm(tau, qd), qd) = tau and motor_torque_for_joint_Nm
// equals plant::motor_torque_Nm away from standstill. The switch at qd = 0 is a Coulomb-like jump (the
// transmitted torque changes by 1/eta^2 = 1.9 for the knee), which would chatter in a stepped simulation
// holding a joint still; the factor is therefore blended: tau_joint = N tau_motor eta^s with
// s = tanh(qd / v_s) sign(tau_motor), v_s = efficiency_speed_scale_radps (joint side). Beyond ~5 v_s it
// is the plant's convention to better than 1e-4 (3 v_s: 0.2 %); v_s = 0 restores the hard switch, with
// the plant's tie rule (qd = 0 counts as the motor driving). The blend is as stiff as a damper of
// N |tau_motor| |ln eta| / v_s at the joint, evaluated once per plant step: stable while that damping
// times the step stays below 2 J (J the joint's inertia).
//
// Backlash: a total play b at the joint. The rotor and gearhead (inertia J_r = (J_rotor + J_gear) N^2 at
// the joint) sit on one side, the joint on the other; gap g in [-b/2, b/2] is the motor's angle (referred
// to the joint) minus the joint's. In contact (|g| = b/2, pushing into it) the train transmits as above
// and the rotor moves with the joint, its inertia carried by the plant as the drive's armature
// (LegParameters::reflected_inertia_kgm2). When the motor torque turns away from the contact, the rotor
// flies free across the gap: J_r (qdd + gdd) = N tau_motor, nothing is transmitted; on arrival the impact
// is plastic and the rotor's relative momentum J_r gd is handed to the joint as an impulse (spread over
// the tick). The plant still counts J_r in the joint's inertia during the flight (it has one coordinate
// per joint): an approximation for the few milliseconds of a crossing. b = 0 (the default): none of this.

#include <algorithm>
#include <cmath>

#include <legbench/plant/drive_parameters.h>

namespace legbench::emulator {

struct GearTrainConfig {
  double ratio = 1.0;       // N = gearhead x linkage, motor : joint
  double efficiency = 1.0;  // eta = gearhead x linkage, in (0, 1]
  // v_s above (joint side). chosen: 0.05 rad/s, five times the leg's friction velocity scale (0.01 rad/s).
  // With 0.5 ms plant steps its damping times the step stays below 0.05 J for the knee holding gravity
  // and below 0.9 J in the worst case (ankle_ie, peak current, J = 0.042 kg m^2).
  double efficiency_speed_scale_radps = plant::kEfficiencyBlendSpeed_radps;
  double backlash_rad = 0.0;        // total play b at the joint
  double rotor_inertia_kgm2 = 0.0;  // J_r = (J_rotor + J_gear) N^2 at the joint
};

// Ratio, efficiency and rotor inertia of a drive (plant::total_ratio, total_efficiency,
// reflected_inertia_kgm2); no backlash.
inline GearTrainConfig make_gear_train_config(const plant::DriveParameters& drive) {
  GearTrainConfig config;
  config.ratio = plant::total_ratio(drive);
  config.efficiency = plant::total_efficiency(drive);
  config.rotor_inertia_kgm2 = plant::reflected_inertia_kgm2(drive);
  return config;
}

// s of the efficiency factor eta^s: +1 the motor drives, -1 the joint back-drives, blended near qd = 0
// (plant::power_flow_exponent, which the model check shares).
inline double power_flow_exponent(const GearTrainConfig& gear, double torque_sign_source, double joint_speed_radps) {
  return plant::power_flow_exponent(torque_sign_source, joint_speed_radps, gear.efficiency_speed_scale_radps);
}

// The torque on the joint from a motor torque, through ratio and efficiency.
inline double joint_torque_Nm(const GearTrainConfig& gear, double motor_torque_Nm, double joint_speed_radps) {
  const double s = power_flow_exponent(gear, motor_torque_Nm, joint_speed_radps);
  return gear.ratio * motor_torque_Nm * std::pow(gear.efficiency, s);
}

// The motor torque that gives a joint torque: the inverse of joint_torque_Nm (the same sign, so the same
// power-flow factor).
inline double motor_torque_for_joint_Nm(const GearTrainConfig& gear, double joint_torque_Nm,
                                        double joint_speed_radps) {
  const double s = power_flow_exponent(gear, joint_torque_Nm, joint_speed_radps);
  return joint_torque_Nm / (gear.ratio * std::pow(gear.efficiency, s));
}

// The state of the play. Without backlash it only forwards joint_torque_Nm.
class Backlash {
 public:
  // Contact on the side the first torque pushes into (side 0 = not yet decided: the rotor starts in the
  // middle of the play, at rest relative to the joint).
  void reset(int side = 0) {
    side_ = side;
    gap_rad_ = 0.0;
    gap_rate_radps_ = 0.0;
  }
  void reset_in_contact(const GearTrainConfig& gear, int side) {
    side_ = side > 0 ? 1 : (side < 0 ? -1 : 0);
    gap_rad_ = 0.5 * gear.backlash_rad * side_;
    gap_rate_radps_ = 0.0;
  }

  // One tick of dt under a (mean) motor torque, the joint's speed and acceleration held: returns the mean
  // torque on the joint over the tick (an impact's impulse divided by dt).
  double transmit(const GearTrainConfig& gear, double motor_torque_Nm, double joint_speed_radps,
                  double joint_accel_radps2, double dt_s) {
    if (gear.backlash_rad <= 0.0 || gear.rotor_inertia_kgm2 <= 0.0) {
      return joint_torque_Nm(gear, motor_torque_Nm, joint_speed_radps);
    }
    const double half = 0.5 * gear.backlash_rad;
    const double drive = gear.ratio * motor_torque_Nm;  // lossless at the joint; the flight has no load
    if (side_ != 0) {
      // Contact force on the joint: what the motor gives minus what accelerates the rotor with the joint.
      const double force = drive - gear.rotor_inertia_kgm2 * joint_accel_radps2;
      if (force * side_ >= 0.0) return joint_torque_Nm(gear, motor_torque_Nm, joint_speed_radps);
      side_ = 0;  // separates; flies from rest relative to the joint
      gap_rate_radps_ = 0.0;
    }
    // Free flight (semi-implicit Euler at the tick).
    gap_rate_radps_ += (drive / gear.rotor_inertia_kgm2 - joint_accel_radps2) * dt_s;
    gap_rad_ += gap_rate_radps_ * dt_s;
    if (gap_rad_ >= half || gap_rad_ <= -half) {
      side_ = gap_rad_ > 0.0 ? 1 : -1;
      gap_rad_ = half * side_;
      const double impulse = gear.rotor_inertia_kgm2 * gap_rate_radps_;
      gap_rate_radps_ = 0.0;
      return impulse / dt_s;
    }
    return 0.0;
  }

  double gap_rad() const { return gap_rad_; }              // motor (at the joint) minus joint
  double gap_rate_radps() const { return gap_rate_radps_; }
  int contact_side() const { return side_; }  // +1, -1, or 0 in flight
  bool in_contact() const { return side_ != 0; }

 private:
  int side_ = 0;
  double gap_rad_ = 0.0;
  double gap_rate_radps_ = 0.0;
};

}  // namespace legbench::emulator
