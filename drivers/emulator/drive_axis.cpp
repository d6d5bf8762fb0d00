#include <legbench/drivers/emulator/drive_axis.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace legbench::emulator {

namespace {

CascadeConfig cascade_config(const AxisConfig& config) {
  CascadeConfig c;
  c.units = config.units;
  c.torque_constant_Nm_per_A = config.motor.torque_constant_Nm_per_A;
  c.max_motor_speed_radps = config.max_motor_speed_radps;
  c.gains = config.gains;
  c.following_error = config.following_error;
  c.interpolate_position = config.interpolate_position;
  c.second_order_interpolation = config.second_order_interpolation;
  c.interpolate_velocity = config.interpolate_velocity;
  c.back_emf_feedforward = config.back_emf_feedforward;
  c.demand_velocity_feedforward = config.demand_velocity_feedforward;
  return c;
}

const GearTrainConfig& checked(const GearTrainConfig& gear) {
  if (!(gear.ratio > 0.0) || !(gear.efficiency > 0.0 && gear.efficiency <= 1.0) ||
      !(gear.efficiency_speed_scale_radps >= 0.0) || !(gear.backlash_rad >= 0.0) ||
      !(gear.rotor_inertia_kgm2 >= 0.0)) {
    std::ostringstream message;
    message << "drive axis: gear train needs ratio > 0 (got " << gear.ratio << "), efficiency in (0, 1] (got "
            << gear.efficiency << "), and a non-negative speed scale, backlash and rotor inertia (got "
            << gear.efficiency_speed_scale_radps << ", " << gear.backlash_rad << ", " << gear.rotor_inertia_kgm2
            << ")";
    throw std::invalid_argument(message.str());
  }
  if (gear.backlash_rad > 0.0 && !(gear.rotor_inertia_kgm2 > 0.0)) {
    throw std::invalid_argument("drive axis: a backlash needs the rotor inertia that crosses it (rotor_inertia_kgm2 > 0)");
  }
  return gear;
}

}  // namespace

AxisConfig make_axis_config(const plant::DriveParameters& drive, double joint_load_inertia_kgm2,
                            const LoopBandwidths& bandwidths, const MotorThermalData& thermal) {
  if (!(joint_load_inertia_kgm2 >= 0.0)) {
    std::ostringstream message;
    message << "drive '" << drive.joint << "': the joint's load inertia must be zero or positive (got "
            << joint_load_inertia_kgm2 << " kg m^2)";
    throw std::invalid_argument(message.str());
  }
  AxisConfig config;
  config.units = cia402::make_drive_units(
      {.joint = drive.joint,
       .quadrature_counts_per_motor_turn = static_cast<double>(drive.encoder.quadrature_counts_per_turn),
       .total_ratio = plant::total_ratio(drive),
       .rated_torque_Nm = drive.motor.nominal_torque_Nm});
  config.motor = make_motor_config(drive.motor, thermal, plant::output_current_limit_A(drive));
  config.gear = make_gear_train_config(drive);
  config.max_motor_speed_radps = plant::drive_speed_limit_radps(drive);
  if (!(config.max_motor_speed_radps > 0.0)) {
    std::ostringstream message;
    message << "drive '" << drive.joint << "': no speed limit (motor max. speed and gearhead max. input speed "
            << "are both zero); check plant/params/drives.yaml";
    throw std::invalid_argument(message.str());
  }
  const double n = config.gear.ratio;
  const double motor_side_inertia = (config.gear.rotor_inertia_kgm2 + joint_load_inertia_kgm2) / (n * n);
  config.gains = design_gains(config.motor, motor_side_inertia, bandwidths);
  return config;
}

DriveAxis::DriveAxis(const AxisConfig& config, const LoopTiming& timing)
    : config_(config),
      ticks_(resolve_timing(timing)),
      motor_(config.motor),
      controller_(cascade_config(config), ticks_) {
  checked(config.gear);
  reset(JointSample{});
}

std::int32_t DriveAxis::encoder_count(double joint_angle_rad) const {
  return cia402::position_to_drive(config_.units, joint_angle_rad + backlash_.gap_rad()).value;
}

void DriveAxis::reset(const JointSample& joint, int backlash_side) {
  motor_.reset();
  backlash_.reset_in_contact(config_.gear, backlash_side);
  command_ = AxisCommand{};
  over_temperature_ = false;
  bridge_fault_ticks_ = 0;
  controller_.clear_faults();
  const std::int32_t count = encoder_count(joint.q_rad);
  controller_.reset(count);
  tick_in_period_ = 0;
  current_sum_A_ = 0.0;
  period_start_angle_rad_ = joint.q_rad + backlash_.gap_rad();
  feedback_ = AxisFeedback{};
  feedback_.position_actual = count;
  feedback_.winding_C = motor_.winding_C();
  feedback_.housing_C = motor_.housing_C();
}

void DriveAxis::begin_period(const AxisCommand& command) {
  command_ = command;
  if (command.output_current_limit_A > 0.0) motor_.set_peak_current_A(command.output_current_limit_A);
  controller_.set_following_error_limits(command.following_error.value_or(config_.following_error));
  if (command.enabled) {
    controller_.begin_period(command.set_points, feedback_.position_actual);
  } else {
    controller_.reset(feedback_.position_actual);
  }
  tick_in_period_ = 0;
  current_sum_A_ = 0.0;
}

double DriveAxis::advance(const JointSample& joint) {
  const double dt = ticks_.current_dt_s;
  double torque_sum = 0.0;
  double current_demand = controller_.current_demand_A();
  for (int k = 0; k < ticks_.current_per_plant_step; ++k, ++tick_in_period_) {
    const double motor_speed = motor_speed_radps(joint.qd_radps);
    if (command_.enabled) {
      if (tick_in_period_ % ticks_.current_per_velocity == 0) {
        current_demand = controller_.update_motion_loops(encoder_count(joint.q_rad), motor_speed, current_limit_A());
      }
      double voltage = controller_.update_current_loop(current_demand, motor_.current_A(),
                                                       motor_.back_emf_V(motor_speed),
                                                       motor_.config().supply_voltage_V);
      if (bridge_fault_ticks_ > 0) {
        voltage = motor_.config().supply_voltage_V;  // injected: the bridge stuck at full voltage
        --bridge_fault_ticks_;
      }
      motor_.step(voltage, motor_speed, dt);
    } else {
      motor_.step_disabled(dt);
    }
    torque_sum += backlash_.transmit(config_.gear, motor_.mean_torque_Nm(), joint.qd_radps, joint.qdd_radps2, dt);
    current_sum_A_ += motor_.mean_current_A();
  }
  if (motor_.over_temperature()) over_temperature_ = true;
  return torque_sum / ticks_.current_per_plant_step;
}

double DriveAxis::current_limit_A() const {
  const double limit = motor_.current_limit_A();
  if (!command_.max_torque_permille) return limit;
  const double torque_limit_A = static_cast<double>(*command_.max_torque_permille) / cia402::kPerMille *
                                config_.units.rated_torque_Nm / config_.motor.torque_constant_Nm_per_A;
  return std::min(limit, torque_limit_A);
}

const AxisFeedback& DriveAxis::end_period(const JointSample& joint) {
  const double ticks = tick_in_period_ > 0 ? static_cast<double>(tick_in_period_) : 1.0;
  const double mean_current = current_sum_A_ / ticks;
  const double angle = joint.q_rad + backlash_.gap_rad();
  const double elapsed = ticks_.current_dt_s * ticks;
  AxisFeedback& f = feedback_;
  f.position_actual = encoder_count(joint.q_rad);
  f.velocity_actual = cia402::velocity_to_drive(config_.units, (angle - period_start_angle_rad_) / elapsed).value;
  f.torque_actual =
      cia402::motor_torque_to_drive(config_.units, config_.motor.torque_constant_Nm_per_A * mean_current).value;
  f.current_actual_mA = cia402::current_to_drive(mean_current).value;
  f.current_instant_mA = cia402::current_to_drive(motor_.current_A()).value;
  f.following_error = command_.enabled ? controller_.following_error_at_period_end(f.position_actual) : 0;
  f.winding_C = motor_.winding_C();
  f.housing_C = motor_.housing_C();
  f.derated = motor_.derated();
  f.faults.following_error = controller_.following_error_fault();
  f.faults.over_current = motor_.over_current();
  f.faults.over_temperature = over_temperature_;
  period_start_angle_rad_ = angle;
  return f;
}

void DriveAxis::clear_faults() {
  controller_.clear_faults();
  motor_.clear_flags();
  over_temperature_ = motor_.over_temperature();
  feedback_.faults = AxisFaults{controller_.following_error_fault(), motor_.over_current(), over_temperature_};
}

}  // namespace legbench::emulator
