#pragma once
// The safety supervisor of the bench loop: one pure function of what the loop observed in a cycle,
// checked every cycle (unit-testable with no bus, no clock, no drives). Any finding means a safe stop
// (safe_stop.h), with the reason recorded in the report and the Event topic.
//
// Checks, in this order (the first finding is the reason; the order puts causes before symptoms: a
// bus-off makes every TPDO go missing, a drive fault makes the following error grow):
//   operator_stop      SIGINT / SIGTERM
//   bus_off            the CAN controller is bus-off (nothing reaches the drives)
//   drive_fault        a drive reports CiA 402 Fault or Fault reaction active
//   drive_emcy         an EMCY with an error code (not 0000h "error reset") arrived
//   heartbeat_lost     a drive's heartbeat did not arrive within its consumer time
//   tpdo_missing       no TPDO1 from a drive for missing_tpdo_cycles cycles in a row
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
#include <string>
#include <string_view>

#include "plant/leg_parameters.h"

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
};

std::string_view to_string(StopReason reason);

enum class BusCondition : std::uint8_t { error_active, error_warning, error_passive, bus_off };

struct DriveObservation {
  int cycles_since_tpdo = 0;    // 0: this cycle's TPDO1 arrived
  bool fault = false;           // CiA 402 Fault or Fault reaction active
  std::uint16_t emcy_code = 0;  // an EMCY this cycle (0: none, or "error reset")
  // The drive's latest EMCY error code, from any cycle (0: none, or reset since): a Fault names it.
  std::uint16_t last_error_code = 0;
  bool heartbeat_lost = false;
};

struct CycleObservation {
  std::uint64_t cycle = 0;
  plant::JointVector target_rad = plant::JointVector::Zero();
  plant::JointVector actual_rad = plant::JointVector::Zero();
  bool tracking = false;  // set-points are being followed (Operation enabled, after the first exchange)
  std::array<DriveObservation, plant::kJointCount> drives{};
  BusCondition bus = BusCondition::error_active;
  int overruns_in_a_row = 0;
  bool stop_requested = false;
  bool recording_failed = false;  // RecordingHealth::failed()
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
  int overruns_in_a_row = 5;
};

// soft = the scenario's joint ranges (config::kJointRangesDeg), hard = soft widened by hard_margin_rad.
SupervisorLimits default_supervisor_limits(double hard_margin_rad = 0.05);

struct Finding {
  StopReason reason = StopReason::none;
  int joint = -1;            // the joint (drive) concerned, or -1
  std::uint16_t code = 0;    // drive_emcy, drive_fault: the EMCY error code (0: none known)
  double value = 0.0;        // the measured quantity (rad, cycles, ...)
  double limit = 0.0;
  explicit operator bool() const { return reason != StopReason::none; }
};

Finding supervise(const SupervisorLimits& limits, const CycleObservation& observation) noexcept;

// One sentence for reports and events, e.g. "knee following error 0.061 rad exceeds 0.05 rad", or
// "knee drive is in CiA 402 Fault: EMCY 8611h following error".
std::string describe(const Finding& finding);

}  // namespace legbench::bench
