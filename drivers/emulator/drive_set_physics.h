#pragma once
// The physics of the emulated drive set: three DriveAxis (knee, ankle_pf, ankle_ie) moving ONE
// plant::LegSimulation, stepped exactly one interpolation period per SYNC. The CANopen slave (object
// dictionary, PDOs, CiA 402 state machine) sits on top of this and is not part of it.
//
// step(commands), one interpolation period T:
//   1. every axis latches its set-points (begin_period);
//   2. the period is cut into P plant steps of T / P; for each, every axis runs its loops for the
//      current-loop ticks of the step against the plant's joint state at the step's start, and the plant
//      integrates the step with the three mean joint torques held (LegSimulation::step);
//   3. every axis reads its encoder at the new state and forms its actual values (end_period).
//
// Why P plant steps per period and not one (the plant stepped once per period with the period's mean
// torque): the EPOS4 closes its velocity loop at several kHz on a shaft that moves between its samples.
// Holding the joint state for a whole 1-2 ms period makes the position and velocity loops, tuned for a
// 2 kHz loop, act on a measurement up to a period old while the csp demand ramps on: on the leg, a 1 Hz
// sine with full feed-forward then leaves 117 / 65 / 33 increments of following error (knee / ankle_pf /
// ankle_ie) instead of 4 / 3 / 1 (tests/drivers/emulator/drive_set_physics_test.cpp), and the emulator
// would need softer gains than a real drive has. So by default P = the velocity-loop ticks per period
// (LoopTiming::plant_steps_per_period = 0): the plant is stepped at the velocity-loop rate (2 kHz; 4
// steps per 2 ms period, ~80 us each with the three axes on the reference VM, i.e. ~0.33 ms of CPU per
// 2 ms period), the current loop runs its ticks (5 at 10 kHz) against a state held for 0.5 ms, and the
// plant gets the mean of the torque those ticks produced. P may be set lower (down to 1) to trade
// fidelity for speed.
//
// The rotor and gearhead inertia of each drive belong to the drive but move with the joint: the set puts
// them into the plant as the armature, LegParameters::reflected_inertia_kgm2 = AxisConfig::gear.
// rotor_inertia_kgm2, whatever the parameters given say. model() is that leg model: what a master's
// inverse dynamics (plant::newton_euler_torques) should use to match this plant.
//
// Deterministic: the same commands from the same reset give the same states, bit for bit. No heap
// allocation per step (the LegSimulation's composite solver, the default, allocates nothing per step;
// tests/drivers/emulator/no_allocation_test.cpp counts).

#include <array>
#include <optional>
#include <string>

#include <legbench/drivers/emulator/drive_axis.h>
#include <legbench/plant/drive_parameters.h>
#include <legbench/plant/hip_motion.h>
#include <legbench/plant/leg_model.h>
#include <legbench/plant/leg_simulation.h>

namespace legbench::emulator {

inline constexpr int kAxisCount = plant::kJointCount;
using AxisConfigs = std::array<AxisConfig, kAxisCount>;
using AxisCommands = std::array<AxisCommand, kAxisCount>;
using AxisFeedbacks = std::array<AxisFeedback, kAxisCount>;

struct DriveSetOptions {
  LoopTiming timing;
  // Hip mode, ground, solver...; dt_s is replaced by the plant step T / P (reported by simulation()).
  plant::SimulationOptions simulation;
  // Holding brakes (EPOS4 holding brake control): an axis whose power stage is off is clamped where it
  // stood when it went off (the JointBrake below), and freed when it is enabled. Without them an
  // unpowered leg falls under gravity, so that a pose taken before the drives are enabled (homing on the
  // current position) depends on how long the bring-up took. Off in the bare physics, on in the
  // emulated drives (EmulatorOptions).
  bool holding_brakes = false;
};

// The axes for the three drives of `drives` on the leg of `leg`: make_axis_config with each joint's own
// inertia taken from the leg's joint-space mass matrix at q = 0 (its diagonal, by Newton-Euler, without
// the drives' armature): knee 0.716, ankle_pf 0.056, ankle_ie 0.00027 kg m^2 for the default leg.
AxisConfigs make_axis_configs(const plant::DriveSet& drives, const plant::LegParameters& leg,
                              const LoopBandwidths& bandwidths = {}, const MotorThermalData& thermal = {});

// The diagonal of the leg's joint-space mass matrix at q (hip fixed), without armature.
plant::JointVector joint_inertias_kgm2(const plant::LegParameters& leg, const plant::JointVector& q);

// Fault injection (drive_emulator.h, following-error): a brake that blocks a joint, a stiff damped
// spring to the angle it held when applied, acting with the drive's torque on the plant. Stiffness and
// damping are chosen from the joint's inertia (with the armature) for a 300 rad/s critically damped
// clamp: stiff enough that the drive's peak torque moves the joint by a few tens of increments, soft
// enough for the plant's step (omega dt = 0.15 at 2 kHz).
struct JointBrake {
  double hold_q_rad = 0.0;
  double stiffness_Nm_per_rad = 0.0;
  double damping_Nms_per_rad = 0.0;
};

class DriveSetPhysics {
 public:
  // hip is referenced and must outlive the set. Throws std::invalid_argument from the parts (timing,
  // configurations, simulation options). Starts as after reset(0, 0): at rest, all axes disabled.
  DriveSetPhysics(const plant::LegParameters& leg, const AxisConfigs& axes, const plant::HipMotionSource& hip,
                  const DriveSetOptions& options = {});

  // Joint state at t0, axes disabled with no current and their windings at ambient, faults cleared.
  void reset(const plant::JointVector& q, const plant::JointVector& qd, double t0_s = 0.0);

  // Advances one interpolation period under these commands; the actual values at its end.
  const AxisFeedbacks& step(const AxisCommands& commands);

  // Fault injection: block joint `index` where it stands now (see JointBrake), or release it.
  void apply_brake(int index);
  void release_brake(int index) { brakes_[index].reset(); }
  bool brake_applied(int index) const { return brakes_[index].has_value(); }
  // Fault injection (drive_emulator.h, plant-divergence): from the next step on, the plant is handed a
  // non-finite torque at joint `index`, the input a diverging simulation feeds itself; divergence() follows.
  void inject_non_finite_torque(int index) { non_finite_torque_[index] = true; }
  // The holding brake of an axis (DriveSetOptions::holding_brakes) is closed.
  bool holding_brake_closed(int index) const { return holding_[index].has_value(); }

  const AxisFeedbacks& feedback() const { return feedback_; }
  // The plant failed (Simbody threw, or its state stopped being finite, e.g. a ground far above the
  // foot): from then on the plant no longer moves, the feedback holds its last finite state and every
  // axis reports AxisFaults::position_sensor, so the drives trip and the master stops safely. Empty: it
  // did not; else what failed.
  const std::string& divergence() const { return divergence_; }
  const plant::PlantState& plant_state() const { return simulation_.state(); }
  // The torques applied in the latest plant step (mean over its current-loop ticks).
  const plant::JointVector& joint_torques_Nm() const { return torques_; }
  const plant::LegModel& model() const { return model_; }
  const plant::LegSimulation& simulation() const { return simulation_; }
  void set_treadmill_speed(double speed_mps) { simulation_.set_treadmill_speed(speed_mps); }
  const TickCounts& ticks() const { return ticks_; }
  const DriveAxis& axis(int index) const { return axes_[index]; }
  DriveAxis& axis(int index) { return axes_[index]; }

 private:
  static JointSample sample(const plant::PlantState& state, int joint);
  JointBrake brake_here(int index) const;
  void update_holding_brakes(const AxisCommands& commands);

  TickCounts ticks_;
  plant::LegModel model_;
  plant::LegSimulation simulation_;
  plant::PlantState last_finite_{};  // the plant's state before the step that failed
  std::string divergence_;
  std::array<DriveAxis, kAxisCount> axes_;
  AxisFeedbacks feedback_{};
  plant::JointVector torques_ = plant::JointVector::Zero();
  std::array<std::optional<JointBrake>, kAxisCount> brakes_{};
  std::array<bool, kAxisCount> non_finite_torque_{};
  bool holding_brakes_ = false;
  std::array<std::optional<JointBrake>, kAxisCount> holding_{};
  plant::JointVector joint_inertia_kgm2_ = plant::JointVector::Zero();  // with armature, at q = 0
};

}  // namespace legbench::emulator
