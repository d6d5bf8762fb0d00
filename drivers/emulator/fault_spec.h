#pragma once
// FaultSpec: one fault to inject into the drive emulator, from text (the `--fault` option of
// `legbench emulate`, or a `fault SPEC` line through the hub's control channel):
//
//   JOINT_OR_NODE:KIND[@TIME_s]
//     JOINT_OR_NODE  knee | ankle_pf | ankle_ie, or a node-id 1..127 (one of the emulated nodes)
//     KIND           following-error   the joint is blocked by a brake (DriveSetPhysics::apply_brake) until the
//                                      drive's following-error check trips (needs a csp move against it)
//                    heartbeat-loss    the drive stops hearing the master's heartbeat: 1016h times out, EMCY 8130h
//                    rpdo-timeout      the drive stops taking RPDOs: RPDO1's event timer 1400h:05 runs out, 8250h
//                    over-current      the bridge sticks at full voltage with the power stage on: the current
//                                      trips the over-current check, 2310h
//                    over-temperature  heat into the winding, 2 K beyond its limit: the thermal check trips, 4210h;
//                                      the winding then cools, so a fault reset succeeds a moment later
//                    silent            the node leaves the bus: sends nothing, hears nothing, from then on
//                    bus-off[=MS]      the node is bus-off for MS ms (default 100), then EMCY 81FDh and Fault
//                    host-stall[=MS]   the host does not run the emulator's thread for MS ms (default 20): all
//                                      its drives answer late, as on a starved machine (JOINT_OR_NODE: any of
//                                      them). A rehearsal of the host's timing, not a drive fault: in real
//                                      time their TPDOs come late; in lockstep the master waits, nothing moves
//                    plant-divergence  the plant is handed a non-finite torque at the joint from then on, as a
//                                      diverging simulation makes one: its state stops being finite, and every
//                                      drive trips with 7320h (DriveSetPhysics::divergence)
//     TIME_s         emulator time in seconds since the first SYNC (virtual time in lockstep), 0..kMaxFaultTime_s;
//                    without it the fault applies at once (at start: before the boot-up message)
//
// e.g. `knee:following-error@1.5`, `2:silent`, `ankle_ie:over-temperature@0.2`, `3:bus-off=250@0.5`.
// A bad spec is FaultSpecError naming the spec and what is wrong with it.

#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace legbench::emulator {

enum class FaultKind {
  following_error,
  heartbeat_loss,
  rpdo_timeout,
  over_current,
  over_temperature,
  silent,
  bus_off,
  plant_divergence,
  host_stall,
};

std::string_view to_string(FaultKind kind);

inline constexpr std::chrono::milliseconds kDefaultBusOff{100};
inline constexpr std::chrono::milliseconds kDefaultHostStall{20};
// The latest fault time accepted: a day. A run lasts minutes; beyond it the number is surely a typo.
inline constexpr double kMaxFaultTime_s = 86'400.0;

struct FaultSpec {
  std::string text;                 // as given
  std::optional<int> joint;         // 0..2 when named by joint
  std::optional<unsigned> node;     // when named by node-id
  FaultKind kind = FaultKind::silent;
  std::optional<double> at_s;       // none: at once
  std::chrono::milliseconds duration = kDefaultBusOff;  // bus-off's, host-stall's (its default when parsed)
};

class FaultSpecError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

FaultSpec parse_fault_spec(std::string_view text);

}  // namespace legbench::emulator
