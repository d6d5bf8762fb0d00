#pragma once
// DriveEmulator: the three emulated drives of the prosthesis (knee, ankle_pf, ankle_ie), each an
// EmulatedDrive (the CANopen / CiA 402 side) on its DriveAxis of ONE DriveSetPhysics (the Simbody leg).
// This is what the master's integration tests and `legbench emulate` run. Pure: frames in, frames out,
// `now` passed in, no I/O (EmulatorRunner, emulator_runner.h, puts it on a bus).
//
// On a SYNC (1005h of the drives, 080h by default):
//   1. every drive on the bus latches its RPDOs and sends its TPDOs due, with the CURRENT actual values (the
//      state at this SYNC), so that the TPDOs go out at once and the master computes meanwhile;
//   2. faults due by now are injected;
//   3. the physics steps one interpolation period with the latched set-points; an axis is powered when its
//      drive is in Operation enabled (or braking in Quick stop active);
//   4. every drive takes its actual values at the period's end, and reacts to the physics' faults.
// A drive that is off the bus (silent, bus-off) hears no SYNC: its axis keeps the command it had.
//
// Clock. Real-time mode: `now` is what the caller passes (the runner: steady_clock). Lockstep mode
// (EmulatorOptions::lockstep): the `now` passed is ignored; virtual time is the SYNC count x the SYNC period,
// 0 before the first SYNC, so a lockstep run is deterministic whatever the host does. The SYNC period is the
// interpolation period of the first drive's 60C2h; when the master changes it (before its first SYNC, in
// pre-operational), the physics is rebuilt for the new period on the next SYNC, keeping the leg's state (a
// period the physics cannot tick, e.g. not a whole number of its 0.5 ms velocity ticks, is ignored, and the
// physics keeps its period).
//
// Fault injection (fault_spec.h): the specs of EmulatorOptions::faults and of inject(); a spec with a time
// fires once emulator time (since the first SYNC; virtual in lockstep) reaches it, one without at once.
//
// Allocation: none per SYNC cycle after configuration (tests/drivers/emulator/no_allocation_test.cpp).

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include <legbench/drivers/can/can_frame.h>
#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/drivers/emulator/drive_set_physics.h>
#include <legbench/drivers/emulator/emulated_drive.h>
#include <legbench/drivers/emulator/fault_spec.h>
#include <legbench/drivers/emulator/frame_sink.h>
#include <legbench/plant/drive_parameters.h>
#include <legbench/plant/hip_motion.h>
#include <legbench/plant/leg_parameters.h>
#include <legbench/plant/warped_motion.h>
#include <legbench/drivers/hip/hip_bring_up_pdo.h>
#include <legbench/drivers/hip/hip_time_pdo.h>

namespace legbench::emulator {

struct EmulatorOptions {
  std::array<canopen::NodeId, kAxisCount> nodes{1, 2, 3};  // knee, ankle_pf, ankle_ie
  std::vector<FaultSpec> faults;                           // from --fault
  bool lockstep = false;
  // Physics: timing.period is the default of 60C2h; hip mode, ground and solver in simulation.
  DriveSetOptions physics;
  // The drives' holding brakes close while their power stage is off (DriveSetOptions::holding_brakes;
  // this setting wins over physics.holding_brakes).
  bool holding_brakes = true;
  plant::JointVector start_q = plant::JointVector::Zero();  // the leg's pose at start, rad
  LoopBandwidths bandwidths;
  // The csp velocity feed-forward from the demand's slope (CascadeConfig::demand_velocity_feedforward):
  // on, as an EPOS4 tuned by its auto-tuning has it, since the default RPDO1 carries no 60B1h.
  double demand_velocity_feedforward = 1.0;
  // The hip-motion robot: scenario clock RPDOs to this node (drivers/hip/hip_time_pdo.h) set hip_clock,
  // which must be the hip source the emulator was given, at the next SYNC, as the drives latch theirs.
  // Empty or null: the hip follows its source on the plant's own time. The robot's bring-up set-points
  // (drivers/hip/hip_bring_up_pdo.h) to the same node set hip_clock's offset and the belt's speed at the
  // next SYNC too; until the first, the offset is whatever hip_clock was given and the belt runs at
  // physics.simulation.treadmill_speed_mps.
  std::optional<canopen::NodeId> hip_clock_node;
  plant::WarpedHipMotion* hip_clock = nullptr;
  // After every physics step: the plant's state and the bus time of the SYNC it ran on (SYNCs counted x
  // the period, in lockstep and real time alike, so that the daemon can match the state to its cycle;
  // for contact telemetry). Capture a pointer at most, so that std::function does not allocate.
  std::function<void(const plant::PlantState&, std::chrono::nanoseconds)> on_step;
};

// What the emulator reports for logs: a drive's event, or an injected fault.
struct EmulatorEvent {
  enum class Source : std::uint8_t { drive, injection };
  Source source = Source::drive;
  int axis = 0;
  canopen::NodeId node = 1;
  DriveEvent drive;                      // Source::drive
  FaultKind injected = FaultKind::silent;  // Source::injection
  std::chrono::nanoseconds at{};
};

class DriveEmulator {
 public:
  // `hip` is referenced and must outlive the emulator. Throws std::invalid_argument (FaultSpecError for a
  // fault that names a node not emulated; from the physics for unusable options; for duplicate node-ids).
  DriveEmulator(const plant::LegParameters& leg, const plant::DriveSet& drives, const plant::HipMotionSource& hip,
                EmulatorOptions options);
  DriveEmulator(const DriveEmulator&) = delete;
  DriveEmulator& operator=(const DriveEmulator&) = delete;

  void start(std::chrono::nanoseconds now, FrameSink& out);  // power on: boot-up messages
  void on_frame(const can::CanFrame& frame, std::chrono::nanoseconds now, FrameSink& out);
  void on_time(std::chrono::nanoseconds now, FrameSink& out);  // heartbeats, timeouts, faults due
  // The earliest time on_time has something to do (real-time mode; in lockstep, in virtual time).
  std::optional<std::chrono::nanoseconds> next_deadline() const;

  // A fault now (at its time, if it has one). FaultSpecError when it names a node not emulated.
  void inject(const FaultSpec& spec);

  // Inspection.
  EmulatedDrive& drive(int axis) { return *drives_[static_cast<std::size_t>(axis)]; }
  const EmulatedDrive& drive(int axis) const { return *drives_[static_cast<std::size_t>(axis)]; }
  const DriveSetPhysics& physics() const { return *physics_; }
  DriveSetPhysics& physics() { return *physics_; }
  const EmulatorOptions& options() const { return options_; }
  bool lockstep() const { return options_.lockstep; }
  std::uint64_t sync_count() const { return sync_count_; }
  std::chrono::nanoseconds sync_period() const { return period_; }
  // Lockstep: SYNC count x period. Real-time: the latest `now` passed.
  std::chrono::nanoseconds virtual_time() const { return now_; }
  // Since the first SYNC; nullopt before it.
  std::optional<std::chrono::nanoseconds> emulator_time() const;
  // The axis a spec addresses (by joint, or by node-id among options().nodes); FaultSpecError otherwise.
  int axis_of(const FaultSpec& spec) const;

  // A host-stall fault applied since the last call: how long the thread that runs the emulator should
  // not run (the runner sleeps it off), once.
  std::optional<std::chrono::milliseconds> take_stall() { return std::exchange(stall_requested_, std::nullopt); }

  // Hands every event since the last call to `sink`, oldest first, and forgets them.
  void drain_events(const std::function<void(const EmulatorEvent&)>& sink);

 private:
  struct PendingFault {
    FaultSpec spec;
    int axis = 0;
    bool done = false;
  };

  std::chrono::nanoseconds effective_now(std::chrono::nanoseconds now) const { return options_.lockstep ? now_ : now; }
  void on_sync(FrameSink& out);
  void apply_due_faults();
  void apply(const FaultSpec& spec, int axis);
  void maybe_rebuild_physics();

  EmulatorOptions options_;
  plant::LegParameters leg_;
  AxisConfigs axis_configs_;
  const plant::HipMotionSource& hip_;
  std::unique_ptr<DriveSetPhysics> physics_;
  std::array<std::unique_ptr<EmulatedDrive>, kAxisCount> drives_;
  AxisCommands commands_{};
  std::chrono::nanoseconds period_{};
  std::chrono::nanoseconds now_{};
  std::uint64_t sync_count_ = 0;
  std::optional<std::chrono::nanoseconds> first_sync_;
  std::vector<PendingFault> faults_;
  std::optional<hip::ScenarioClock> pending_clock_;  // the hip robot's latest scenario clock, until the SYNC
  std::optional<hip::BringUpSetPoint> pending_bring_up_;  // its latest bring-up set-point, until the SYNC
  std::optional<double> belt_mps_;                        // the belt's speed as last set (kept over a rebuild)
  std::array<bool, kAxisCount> brake_until_fault_{};
  std::optional<std::chrono::milliseconds> stall_requested_;
  // Lockstep: the EMCYs the drives send after the physics step of a SYNC or from a timer (a fault the
  // step found, a heartbeat consumer's timeout) go out at the start of the next SYNC, before its TPDOs. Sent at once, it would race the
  // master's next look at the bus (the exchange waits for TPDOs, not for EMCYs), and the cycle that
  // sees the EMCY would differ from run to run.
  FrameList after_step_;

  static constexpr std::size_t kInjectionEventCapacity = 32;
  std::array<EmulatorEvent, kInjectionEventCapacity> injection_events_{};
  std::size_t injection_event_count_ = 0;
};

}  // namespace legbench::emulator
