#include <legbench/drivers/emulator/drive_set_physics.h>

#include <exception>
#include <limits>
#include <string>

#include <legbench/plant/newton_euler.h>

namespace legbench::emulator {

namespace {

plant::LegModel model_with_armature(plant::LegParameters leg, const AxisConfigs& axes) {
  for (int i = 0; i < kAxisCount; ++i) leg.reflected_inertia_kgm2[i] = axes[i].gear.rotor_inertia_kgm2;
  return plant::LegModel::build(leg);
}

plant::SimulationOptions plant_options(plant::SimulationOptions options, const TickCounts& ticks) {
  options.dt_s = ticks.plant_dt_s;
  return options;
}

}  // namespace

plant::JointVector joint_inertias_kgm2(const plant::LegParameters& leg, const plant::JointVector& q) {
  plant::LegParameters bare = leg;
  bare.reflected_inertia_kgm2.setZero();
  const plant::LegModel model = plant::LegModel::build(bare);
  const plant::JointVector qd = plant::JointVector::Zero();
  const plant::JointVector bias = plant::newton_euler_torques(model, q, qd, plant::JointVector::Zero());
  plant::JointVector diagonal;
  for (int i = 0; i < plant::kJointCount; ++i) {
    const plant::JointVector unit = plant::JointVector::Unit(i);
    diagonal[i] = plant::newton_euler_torques(model, q, qd, unit)[i] - bias[i];
  }
  return diagonal;
}

AxisConfigs make_axis_configs(const plant::DriveSet& drives, const plant::LegParameters& leg,
                              const LoopBandwidths& bandwidths, const MotorThermalData& thermal) {
  const plant::JointVector inertia = joint_inertias_kgm2(leg, plant::JointVector::Zero());
  AxisConfigs configs;
  for (int i = 0; i < kAxisCount; ++i) configs[i] = make_axis_config(drives[i], inertia[i], bandwidths, thermal);
  return configs;
}

DriveSetPhysics::DriveSetPhysics(const plant::LegParameters& leg, const AxisConfigs& axes,
                                 const plant::HipMotionSource& hip, const DriveSetOptions& options)
    : ticks_(resolve_timing(options.timing)),
      model_(model_with_armature(leg, axes)),
      simulation_(model_, plant_options(options.simulation, ticks_), hip),
      axes_{DriveAxis(axes[0], options.timing), DriveAxis(axes[1], options.timing),
            DriveAxis(axes[2], options.timing)},
      holding_brakes_(options.holding_brakes) {
  joint_inertia_kgm2_ = joint_inertias_kgm2(leg, plant::JointVector::Zero());
  for (int i = 0; i < kAxisCount; ++i) joint_inertia_kgm2_[i] += axes[i].gear.rotor_inertia_kgm2;
  reset(plant::JointVector::Zero(), plant::JointVector::Zero());
}

JointSample DriveSetPhysics::sample(const plant::PlantState& state, int joint) {
  return JointSample{state.q[joint], state.qd[joint], state.qdd[joint]};
}

void DriveSetPhysics::reset(const plant::JointVector& q, const plant::JointVector& qd, double t0_s) {
  simulation_.reset(q, qd, t0_s);
  divergence_.clear();
  const plant::PlantState& state = simulation_.state();
  for (int i = 0; i < kAxisCount; ++i) {
    axes_[i].reset(sample(state, i));
    feedback_[i] = axes_[i].feedback();
  }
  torques_.setZero();
  for (auto& brake : brakes_) brake.reset();
  for (auto& brake : holding_) brake.reset();
  non_finite_torque_.fill(false);
}

JointBrake DriveSetPhysics::brake_here(int index) const {
  constexpr double kClampRadps = 300.0;  // the clamp's natural frequency (JointBrake)
  const double inertia = joint_inertia_kgm2_[index];
  return JointBrake{simulation_.state().q[index], inertia * kClampRadps * kClampRadps, 2.0 * inertia * kClampRadps};
}

void DriveSetPhysics::apply_brake(int index) { brakes_[index] = brake_here(index); }

void DriveSetPhysics::update_holding_brakes(const AxisCommands& commands) {
  if (!holding_brakes_) return;
  for (int i = 0; i < kAxisCount; ++i) {
    if (commands[i].enabled) {
      holding_[i].reset();
    } else if (!holding_[i]) {
      holding_[i] = brake_here(i);
    }
  }
}

namespace {

bool finite(const plant::PlantState& state) { return state.q.allFinite() && state.qd.allFinite(); }

}  // namespace

const AxisFeedbacks& DriveSetPhysics::step(const AxisCommands& commands) {
  for (int i = 0; i < kAxisCount; ++i) axes_[i].begin_period(commands[i]);
  update_holding_brakes(commands);
  for (int s = 0; s < ticks_.plant_steps_per_period && divergence_.empty(); ++s) {
    const plant::PlantState& state = simulation_.state();
    for (int i = 0; i < kAxisCount; ++i) {
      torques_[i] = axes_[i].advance(sample(state, i));
      for (const auto* brake : {&brakes_[i], &holding_[i]}) {
        if (*brake) {
          torques_[i] -= (*brake)->stiffness_Nm_per_rad * (state.q[i] - (*brake)->hold_q_rad) +
                         (*brake)->damping_Nms_per_rad * state.qd[i];
        }
      }
      if (non_finite_torque_[i]) torques_[i] = std::numeric_limits<double>::quiet_NaN();
    }
    last_finite_ = state;
    // Simbody throws on a state it cannot realize (a NaN in the mass matrix): an emulated drive must
    // trip on that as on a broken sensor, never take the process down.
    try {
      simulation_.step(torques_);
      if (!finite(simulation_.state())) divergence_ = "the plant's state is no longer finite";
    } catch (const std::exception& error) {
      divergence_ = std::string("the plant's simulation failed: ") + error.what();
    }
  }
  const plant::PlantState& state = divergence_.empty() ? simulation_.state() : last_finite_;
  for (int i = 0; i < kAxisCount; ++i) {
    feedback_[i] = axes_[i].end_period(sample(state, i));
    if (!divergence_.empty()) feedback_[i].faults.position_sensor = true;
  }
  return feedback_;
}

}  // namespace legbench::emulator
