#pragma once
// The safety supervisor of the bench loop: one pure function of what the loop observed in a cycle,
// checked every cycle (unit-testable with no bus, no clock, no drives). Any finding means a safe stop
// (safe_stop.h), with the reason recorded in the report and the Event topic.
//
// Checks, in this order (the first finding is the reason; the order puts causes before symptoms: a
// bus-off makes every TPDO go missing, a drive fault makes the following error grow):
//   operator_stop      SIGINT / SIGTERM
//   bus_off            the CAN controller is bus-off (nothing reaches the drives)
//   foreign_master     a frame only a master sends, not sent by this daemon: NMT, SYNC, an RPDO to a drive
//   duplicate_node     two nodes with one node-id (a drive's, or this daemon's own)
//   drive_fault        a drive reports CiA 402 Fault or Fault reaction active
//   drive_emcy         an EMCY with an error code (not 0000h "error reset") arrived
//   unexpected_boot_up a drive's boot-up the daemon did not cause (no reset sent)
//   unexpected_nmt_state  a drive's heartbeat reports an NMT state the daemon did not command
//   drive_left_enabled a drive left Operation enabled while the daemon held it there (not a fault)
//   tpdo_length        a drive's TPDO of another length than its mapping
//   heartbeat_lost     a drive's heartbeat did not arrive within its consumer time (not a host-late one)
//   tpdo_missing       no TPDO1 from a drive for missing_tpdo_cycles cycles in a row (a drive emulated on
//                      this host that answers SYNCs is not blamed for it: host_stall below)
//   host_stall         the host has not run its emulated drives for host_stall_cycles: the run cannot go
//                      on, and the cause is this machine's timing, not a drive
//   hard_limit         a joint's measured angle is outside its hard range
//   following_error    |target - actual| above the stop limit (while tracking)
//   soft_limit         a commanded target is outside the soft range (never command it)
//   recording_failed   a file of the run's recording could not be written (a full disk, a size limit):
//                      a bench that cannot record what it does must not go on moving the leg
//   bus_error_passive  the controller is error-passive (the bus is failing: stop while it still works)
//   loop_overruns      overruns_in_a_row consecutive cycles overran their period
// No allocation; noexcept.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <legbench/plant/leg_parameters.h>

namespace legbench::bench {

enum class StopReason : std::uint8_t {
  none,
  operator_stop,
  bus_off,
  drive_fault,
  drive_emcy,
  heartbeat_lost,
  tpdo_missing,
  hard_limit,
  following_error,
  soft_limit,
  recording_failed,
  bus_error_passive,
  loop_overruns,
  // Appended, so that the codes above keep their values in the Event topic.
  foreign_master,
  duplicate_node,
  unexpected_boot_up,
  unexpected_nmt_state,
  drive_left_enabled,
  tpdo_length,
  host_stall,
};

std::string_view to_string(StopReason reason);

enum class BusCondition : std::uint8_t { error_active, error_warning, error_passive, bus_off };

struct DriveObservation {
  int cycles_since_tpdo = 0;    // 0: this cycle's TPDO1 arrived
  // Emulated on this host, answering SYNCs and lately late (host_timed_drives.h): a missing TPDO1 or a
  // lost heartbeat is the host's timing, bounded by host_stall_cycles.
  bool host_late = false;
  bool fault = false;           // CiA 402 Fault or Fault reaction active
  std::uint16_t emcy_code = 0;  // an EMCY this cycle (0: none, or "error reset")
  // The drive's latest EMCY error code, from any cycle (0: none, or reset since): a Fault names it.
  std::uint16_t last_error_code = 0;
  bool heartbeat_lost = false;
  std::uint8_t node = 0;  // its node-id, for the reports
  bool unexpected_boot_up = false;
  std::optional<std::uint8_t> unexpected_nmt_state{};  // the NMT state byte its heartbeat reported
  std::optional<std::uint8_t> left_enabled_for{};      // left Operation enabled: the cia402::State now (0xFF unknown)
  bool duplicate = false;                              // another node uses its node-id
  std::uint16_t duplicate_cob_id = 0;                  // the frame that showed it (heartbeat or TPDO1)
  // A TPDO of another length than mapped: its number, its length and the mapped one (bytes).
  std::uint8_t tpdo_length_pdo = 0, tpdo_length_bytes = 0, tpdo_mapped_bytes = 0;
};

// A frame only a master sends that this daemon did not send (NMT 000h, SYNC 080h, an RPDO).
struct ForeignMasterFrame {
  std::uint16_t cob_id = 0;
  std::uint8_t nmt_command = 0;  // NMT: the command specifier
  std::uint8_t node = 0;         // NMT: the addressed node (0 = all); RPDO: the drive
};

struct CycleObservation {
  // Per joint: its position is a joint angle (homed). Hard and soft limits judge only such positions
  // and targets: before homing a drive's raw count means nothing (an encoder that was not power-cycled
  // at the home pose), and the target is the hold at that count. The following error needs tracking,
  // which starts after homing.
  std::uint64_t cycle = 0;
  plant::JointVector target_rad = plant::JointVector::Zero();
  plant::JointVector actual_rad = plant::JointVector::Zero();
  bool tracking = false;  // set-points are being followed (Operation enabled, after the first exchange)
  std::array<DriveObservation, plant::kJointCount> drives{};
  BusCondition bus = BusCondition::error_active;
  int overruns_in_a_row = 0;
  bool stop_requested = false;
  std::optional<ForeignMasterFrame> foreign_master{};
  std::uint8_t duplicate_master_node = 0;  // a heartbeat with this daemon's own node-id (0: none)
  bool recording_failed = false;  // RecordingHealth::failed()
  std::array<bool, plant::kJointCount> position_homed{true, true, true};
};

struct JointRange {
  double min_rad = 0.0;
  double max_rad = 0.0;
  bool contains(double q) const { return q >= min_rad && q <= max_rad; }
};

struct SupervisorLimits {
  std::array<JointRange, plant::kJointCount> soft{};  // targets
  std::array<JointRange, plant::kJointCount> hard{};  // measured angles
  plant::JointVector following_error_stop_rad = plant::JointVector::Constant(0.05);
  int missing_tpdo_cycles = 3;
  int host_stall_cycles = 250;  // set from kHostStallLimit_s and the period by the loop
  int overruns_in_a_row = 5;
};

// How long the host may leave emulated drives unrun before the run stops (host_stall): long beside any
// stall a VM shows (a few ms), short beside the gait, so that a thread that died is still found.
inline constexpr double kHostStallLimit_s = 0.5;

// soft = the scenario's joint ranges (config::kJointRangesDeg), hard = soft widened by hard_margin_rad.
SupervisorLimits default_supervisor_limits(double hard_margin_rad = 0.05);

struct Finding {
  StopReason reason = StopReason::none;
  int joint = -1;            // the joint (drive) concerned, or -1
  // drive_emcy, drive_fault: the EMCY error code (0: none known); foreign_master, duplicate_node: the
  // CAN id; unexpected_nmt_state: the NMT state byte; drive_left_enabled: the cia402::State now.
  std::uint16_t code = 0;
  double value = 0.0;        // the measured quantity (rad, cycles, bytes, an NMT command, ...)
  double limit = 0.0;
  std::uint8_t node = 0;     // the node-id concerned (foreign and NMT findings), or 0
  explicit operator bool() const { return reason != StopReason::none; }
};

Finding supervise(const SupervisorLimits& limits, const CycleObservation& observation) noexcept;

// One sentence for reports and events, e.g. "knee following error 0.061 rad exceeds 0.05 rad", or
// "knee drive is in CiA 402 Fault: EMCY 8611h following error".
std::string describe(const Finding& finding);

}  // namespace legbench::bench
