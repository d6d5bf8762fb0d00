#pragma once
// BenchLoop: the daemon's cyclic loop, one period per SYNC, through every phase of a run:
//
//   connect    NMT reset communication; wait for every drive's boot-up
//   configure  first every object of each node's drive profile read once (drive_probe.h): a required one
//              missing ends the run here (setup error, exit 2), an optional one turns its feature off
//              (LoopOutcome::features_off); then identity, heartbeat and PDOs (master), then the drive's
//              CiA 402 objects (mode, 60C2h, 6065h, limits); NMT start; wait for every drive's first TPDO1
//   home       each drive's units are homed at the bench's home angle (homing on the current position,
//              in the master: cia402::homed); a drive with an absolute encoder is not: its stored offset
//              holds from its first TPDO1 (bench file, absolute_encoder)
//   enable     CiA 402 walk to Operation enabled, the target held at the measured pose
//   ramp       a rest-to-rest move from the measured pose to the scenario's start pose (bench/run/pose_ramp.h),
//              the hip robot holding the hip lifted (the foot clear), the weight off and the belt still
//   load       the start pose held while the hip robot blends into the scenario's state at t = 0 (the foot
//              down, then the weight on) and the belt speeds up (bench/run/bring_up.h)
//   gait       the scenario on the warped clock (plant/time_warp.h): it starts and ends at rest
//   rest       the end pose held for a moment, so the leg settles before the power goes off
//   disable    CiA 402 walk down to Switch on disabled
// and `report` (the caller writes it). Any supervisor finding (bench/run/supervisor.h) ends the run in
// a safe stop: quick stop on every drive at once, disable the cycle after, then the report.
//
// Time: cycle k of the run is the k-th SYNC (run time k T, T the SYNC period): the drives interpolate
// one period per SYNC, so an overrun stretches a period rather than making the reference jump.
// Each cycle: wait for the period (LoopClock: real time or lockstep, the loop does not know which),
// read the drives (TPDOs of the latest SYNC), supervise, compute the phase's reference and the model
// feed-forward, write the set-points and the hip robot's scenario clock, then one bus exchange
// (master.cycle(), or lockstep_cycle() when the bus clock is the lockstep one: send, then wait for
// every answer). Timing of the set-points: the drive interpolates from its previous target to the
// new one over the period after the SYNC that latches it, so a target reaches the motor two periods
// after it was computed; the loop therefore computes the reference for t + 2 T (and the feed-forward
// for the middle of the period it acts in, t + 1.5 T), and the following error compares the actual
// angle with the reference for now.
//
// After the exchange the loop reads the drives' temperatures at a low rate by SDO (temperature_poll.h:
// it queues a read and takes the answer cycles later, never waiting for it); they go to the telemetry
// (JointState, DriveStatus) and the recording.
//
// Modes: each joint's set-points are those of the cyclic synchronous mode the scenario's control block
// chose (csp by default; bench/run/mode_control.h): a position, a velocity or a torque, from the same
// reference and feed-forward. The following error, the supervisor and the recording are the same in
// every mode: target (the reference for the measurement's SYNC) minus actual.
//
// What the loop itself does not do: allocate (after configure), block (besides the clock and the
// lockstep exchange), lock, or log. Its rows and events go to the RunRecorder and the telemetry
// queue through lock-free rings; the progress thread reads its atomics. A test counts the heap
// allocations on the loop's thread from entering the gait to entering rest, in every mode: none
// (tests/bench/run/bench_loop_allocation_test.cpp, through LoopParts::phase_observer).

#include <array>
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <legbench/bench/config/bench_config.h>
#include <legbench/bench/config/scenario.h>
#include <legbench/bench/timing/cycle_stats.h>
#include <legbench/bench/timing/loop_clock.h>
#include <legbench/bench/run/acceptance.h>
#include <legbench/bench/run/drive_probe.h>
#include <legbench/bench/run/bring_up.h>
#include <legbench/bench/run/feedforward_model.h>
#include <legbench/bench/run/host_timed_drives.h>
#include <legbench/bench/run/mode_control.h>
#include <legbench/bench/run/phase_observer.h>
#include <legbench/bench/run/pose_ramp.h>
#include <legbench/bench/run/run_phase.h>
#include <legbench/bench/run/run_recorder.h>
#include <legbench/bench/run/safe_stop.h>
#include <legbench/bench/run/supervisor.h>
#include <legbench/bench/run/temperature_poll.h>
#include <legbench/bench/telemetry/spsc_ring.h>
#include <legbench/bench/telemetry/telemetry_queue.h>
#include <legbench/drivers/can/bus.h>
#include <legbench/drivers/master/canopen_master.h>
#include <legbench/drivers/master/drive_control.h>
#include <legbench/plant/hip_trajectory.h>
#include <legbench/plant/time_warp.h>

namespace legbench::bench {

// Contact forces from an emulated plant, pushed by the emulator's thread (the loop forwards them).
using ContactFeed = telemetry::SpscRing<telemetry::ContactSample>;

struct LoopParts {
  master::CanopenMaster& master;
  std::array<master::Cia402Drive*, plant::kJointCount> drives;
  timing::LoopClock& clock;
  can::Bus& bus;  // the master's: the hip robot's scenario clock goes out on it
  RunRecorder& recorder;
  telemetry::TelemetryQueue* telemetry = nullptr;  // none: no DDS
  ContactFeed* contact = nullptr;                  // none: no plant to read (a real bench)
  PhaseObserver* phase_observer = nullptr;         // none: nobody watches (tests only)
  const HostTimedDrives* host_timed = nullptr;      // none: drives on a real bus (host_timed_drives.h)
};

struct LoopSettings {
  const config::Scenario* scenario = nullptr;
  const config::BenchConfig* bench = nullptr;
  std::optional<int> gait_cycles;           // --cycles: gait cycles instead of the scenario's
  plant::JointVector home_angles_rad = plant::JointVector::Zero();
  double connect_timeout_s = 5.0;           // bus time (lockstep: cycles x period)
  double configure_timeout_s = 10.0;
  double enable_timeout_s = 2.0;
  double disable_timeout_s = 2.0;
  double rest_s = 0.25;
  int drive_status_every = 5;               // DriveStatus telemetry every Nth cycle
  double temperature_read_period_s = 0.5;   // each drive's 3201h:02 read by SDO this often (temperature_poll.h)
};

struct LoopOutcome {
  RunStatistics statistics;
  std::optional<Finding> stop;            // the safe stop's cause
  std::string setup_error;                // a configuration the bench refused (bus load, identity): exit 2
  // Optional objects a drive lacks, one line each: what went off and what replaces it (the run report).
  std::vector<std::string> features_off;
  std::vector<PhaseSpan> phases;
  std::uint64_t cycles = 0;
  std::uint64_t planned_gait_cycles = 0;  // loop cycles of the gait phase
  std::uint64_t clamped_torque_set_points = 0;  // cst: set-points limited to the drive's max torque
  bool completed = false;                 // reached the end of disable without a stop
};

class BenchLoop {
 public:
  // Throws std::invalid_argument when the settings are incomplete, the scenario cannot be run at the
  // bench's period (e.g. a gait shorter than the lead-in), or a drive is not configured for the mode the
  // scenario's control block gives its joint (the drives' DriveConfig::mode and RPDO1 are the caller's).
  BenchLoop(const LoopParts& parts, const LoopSettings& settings);

  // Runs to the end (or the safe stop); on the calling thread, which should be the real-time one.
  LoopOutcome run();

  // From any thread (a signal handler's thread, the progress thread).
  void request_stop() noexcept { stop_requested_.store(true, std::memory_order_relaxed); }
  RunPhase phase() const { return phase_.load(std::memory_order_relaxed); }
  std::uint64_t cycle() const { return cycle_.load(std::memory_order_relaxed); }
  const BringUpPlan& bring_up() const { return bring_up_; }
  // 0..1 over the whole run as planned (connect .. disable).
  double progress() const { return progress_.load(std::memory_order_relaxed); }
  const timing::CycleStats& cycle_stats() const { return cycle_stats_; }
  double period_s() const { return period_s_; }
  // The run's cycles as planned (connect .. disable): known once the drives are enabled; the disable
  // phase takes what the drives take, so while it lasts the plan grows with it (cycle() <= this).
  std::uint64_t planned_cycles() const { return planned_cycles_.load(std::memory_order_relaxed); }
  // The gait phase's loop cycles: fixed in the constructor (the scenario, --cycles, the period) and never
  // written again, so any thread may read it from the start, long before the outcome is returned.
  std::uint64_t planned_gait_cycles() const { return outcome_.planned_gait_cycles; }

 private:
  struct Observation;

  void enter(RunPhase phase);
  bool step_phase();  // false: the run is over
  void observe(CycleObservation& observation);
  void forward_master_events(CycleObservation& observation);
  void note_foreign_traffic(const master::MasterEvent& event, int joint, CycleObservation& observation) const;
  void write_set_points(const plant::JointTrajectorySample& target, const plant::JointTrajectorySample& torque_at,
                        const plant::HipState& hip, bool feedforward);
  void hold_measured();
  void disable_by_sdo_too();
  void wait_for_boot_ups();
  void start_probe();
  bool finish_probe();  // false: a required object is missing (setup_error says which)
  void send_scenario_clock(const plant::WarpSample& warp);
  void send_bring_up(const hip::BringUpSetPoint& set_point);
  void record_cycle(const timing::CycleTiming& timing, double compute_us);
  void push_telemetry(std::int64_t run_time_ns);
  std::int64_t plant_time_ns(std::int64_t run_time_ns) const;
  void post_event(telemetry::Severity severity, const char* source, std::uint32_t code, std::string_view text) noexcept;
  plant::JointVector measured() const;
  bool all_drives(bool (master::Cia402Drive::*predicate)() const) const;
  double phase_time_s() const { return static_cast<double>(cycle_index_ - phase_start_) * period_s_; }
  std::uint64_t cycles_for(double seconds) const;

  LoopParts parts_;
  LoopSettings settings_;
  const config::Scenario& scenario_;
  const config::BenchConfig& bench_;
  double period_s_;
  FeedforwardModel feedforward_;
  ModeControl control_;
  plant::HipTrajectory hip_;
  plant::TimeWarp warp_;
  BringUpPlan bring_up_;
  SupervisorLimits limits_;
  SafeStop safe_stop_;
  timing::CycleStats cycle_stats_;
  TemperaturePoll temperature_poll_;
  std::optional<PoseRamp> ramp_;
  std::optional<DriveProbe> probe_;
  bool probed_ = false;
  LoopOutcome outcome_;

  RunPhase current_ = RunPhase::connect;
  std::uint64_t cycle_index_ = 0;
  std::uint64_t phase_start_ = 0;
  std::uint64_t gait_start_ = 0;
  std::atomic<std::uint64_t> planned_cycles_{0};  // read by the progress thread
  bool phase_started_ = false;
  bool nodes_started_ = false;
  plant::JointVector rest_pose_ = plant::JointVector::Zero();
  // The references computed for the next two cycles (the drives reach a target two periods later).
  std::array<plant::JointVector, 3> target_history_{};
  std::array<bool, 3> tracking_history_{};
  // The references "for now" of the last cycles, newest first: a TPDO that came a cycle late carries
  // the angle of the SYNC before, and is compared with that SYNC's reference, not with today's (a late
  // measurement is not a following error). matched_target_ is the one each joint's measurement meets.
  static constexpr std::size_t kMeasurementAgeLimit = 8;
  std::array<plant::JointVector, kMeasurementAgeLimit> reference_for_now_history_{};
  std::array<bool, kMeasurementAgeLimit> tracking_for_now_history_{};
  plant::JointVector matched_target_ = plant::JointVector::Zero();
  int measurement_age_ = 0;  // the row's CycleRecord::measurement_age_cycles
  std::array<std::uint64_t, plant::kJointCount> host_late_until_{};  // cycle index (host_timed drives)
  std::uint64_t host_late_grace_cycles_ = 0;
  plant::JointTrajectorySample reference_{};
  plant::WarpSample warp_now_{};   // the hip robot's scenario time at this cycle
  plant::WarpSample warp_sent_{};  // the clock sent this cycle (for the next)
  Feedforward feedforward_now_{};
  std::array<std::uint16_t, plant::kJointCount> emcy_this_cycle_{};
  std::array<bool, plant::kJointCount> drive_fault_event_{};
  std::array<bool, plant::kJointCount> booted_{};
  std::array<bool, plant::kJointCount> position_was_homed_{};  // observe(): the cycle before  // boot-up seen since the connect phase's reset
  telemetry::ContactSample latest_contact_{};
  telemetry::ContactSample pending_contact_{};
  bool have_pending_contact_ = false;
  bool have_contact_ = false;

  std::atomic<bool> stop_requested_{false};
  std::atomic<RunPhase> phase_{RunPhase::connect};
  std::atomic<std::uint64_t> cycle_{0};
  std::atomic<double> progress_{0.0};
};

}  // namespace legbench::bench
