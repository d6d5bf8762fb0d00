#pragma once
// The power drive system finite state automaton (PDS FSA) of CiA 402-2 / IEC 61800-7-201 (the figure
// "PDS FSA" and the table of its transitions' events and actions), from both ends of the bus:
//   - the drive (slave): next_state(state, command, events) looks the transition up in
//     kTransitionTable, pure data with the spec's transition numbers;
//   - the master: command_toward(state, target, previous controlword) gives the controlword to send
//     next, walking the drive one state per cycle;
// and the statusword coding of the states (decode_state, encode_statusword over kStatePatterns).
//
//   #   from                     to                       event (command from controlword.h)
//   0   power on / reset         Not ready to switch on   automatic
//   1   Not ready to switch on   Switch on disabled       automatic, once initialisation is complete
//   2   Switch on disabled       Ready to switch on       Shutdown
//   3   Ready to switch on       Switched on              Switch on (or Switch on + enable operation)
//   4   Switched on              Operation enabled        Enable operation
//   5   Operation enabled        Switched on              Disable operation (stop per 605Ch)
//   6   Switched on              Ready to switch on       Shutdown
//   7   Ready to switch on       Switch on disabled       Quick stop or Disable voltage
//   8   Operation enabled        Ready to switch on       Shutdown (stop per 605Bh)
//   9   Operation enabled        Switch on disabled       Disable voltage (the motor coasts)
//   10  Switched on              Switch on disabled       Quick stop or Disable voltage
//   11  Operation enabled        Quick stop active        Quick stop (stop per 605Ah)
//   12  Quick stop active        Switch on disabled       stop completed and 605Ah in 0-4, or Disable voltage
//   13  any but the two below    Fault reaction active    a fault is detected (stop per 605Eh)
//   14  Fault reaction active    Fault                    automatic, once the fault reaction is complete
//   15  Fault                    Switch on disabled       Fault reset (rising edge) and no fault present
//   16  Quick stop active        Operation enabled        Enable operation, if 605Ah is 5-8
//
// Everything here is constexpr and allocation-free: the tests walk the master against the drive at
// compile time.

#include <array>
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string_view>

#include <legbench/drivers/cia402/controlword.h>
#include <legbench/drivers/cia402/statusword.h>

namespace legbench::cia402 {

enum class State : std::uint8_t {
  not_ready_to_switch_on,  // initialising; the drive function is disabled, brake applied
  switch_on_disabled,      // initialised; high voltage may be applied, drive function disabled
  ready_to_switch_on,      // high voltage may be applied, drive function disabled
  switched_on,             // power stage ready, drive function disabled
  operation_enabled,       // the drive function is enabled: set-points are followed
  quick_stop_active,       // stopping (or stopped) per 605Ah, drive function enabled
  fault_reaction_active,   // a fault occurred; the drive executes its fault reaction (605Eh)
  fault,                   // the drive function is disabled after a fault
};

inline constexpr std::array<State, 8> kAllStates{
    State::not_ready_to_switch_on, State::switch_on_disabled, State::ready_to_switch_on,
    State::switched_on,            State::operation_enabled,  State::quick_stop_active,
    State::fault_reaction_active,  State::fault,
};

std::string_view to_string(State state);
std::ostream& operator<<(std::ostream& out, State state);

// ------------------------------------------------------------------------------------------------
// Statusword coding of the states (CiA 402-2 table "State coding"; x = either value):
//   Not ready to switch on   xxxx xxxx x0xx 0000      Quick stop active       xxxx xxxx x00x 0111
//   Switch on disabled       xxxx xxxx x1xx 0000      Fault reaction active   xxxx xxxx x0xx 1111
//   Ready to switch on       xxxx xxxx x01x 0001      Fault                   xxxx xxxx x0xx 1000
//   Switched on              xxxx xxxx x01x 0011
//   Operation enabled        xxxx xxxx x01x 0111

// The state is `state` when (statusword & mask) == value.
struct StatePattern {
  State state;
  Statusword mask;
  Statusword value;
};

inline constexpr std::array<StatePattern, 8> kStatePatterns{{
    {State::not_ready_to_switch_on, statusword::kStateMask, 0},
    {State::switch_on_disabled, statusword::kStateMask, statusword::kSwitchOnDisabledBit},
    {State::ready_to_switch_on, statusword::kStateMaskWithQuickStop,
     statusword::kQuickStopBit | statusword::kReadyToSwitchOnBit},
    {State::switched_on, statusword::kStateMaskWithQuickStop,
     statusword::kQuickStopBit | statusword::kSwitchedOnBit | statusword::kReadyToSwitchOnBit},
    {State::operation_enabled, statusword::kStateMaskWithQuickStop,
     statusword::kQuickStopBit | statusword::kOperationEnabledBit | statusword::kSwitchedOnBit |
         statusword::kReadyToSwitchOnBit},
    {State::quick_stop_active, statusword::kStateMaskWithQuickStop,
     statusword::kOperationEnabledBit | statusword::kSwitchedOnBit | statusword::kReadyToSwitchOnBit},
    {State::fault_reaction_active, statusword::kStateMask,
     statusword::kFaultBit | statusword::kOperationEnabledBit | statusword::kSwitchedOnBit |
         statusword::kReadyToSwitchOnBit},
    {State::fault, statusword::kStateMask, statusword::kFaultBit},
}};

constexpr const StatePattern& pattern_of(State state) {
  for (const StatePattern& pattern : kStatePatterns) {
    if (pattern.state == state) return pattern;
  }
  return kStatePatterns.front();  // unreachable: every state has a pattern
}

// The state a statusword reports; nullopt for a combination of state bits that codes no state
// (e.g. 0x0001: ready to switch on without the quick stop bit).
constexpr std::optional<State> decode_state(Statusword statusword) {
  for (const StatePattern& pattern : kStatePatterns) {
    if ((statusword & pattern.mask) == pattern.value) return pattern.state;
  }
  return std::nullopt;
}

// The statusword of `state`, with `other_bits` in every position the state's pattern leaves free (the
// pattern's own bits win): voltage enabled, warning, remote, target reached, ..., and the quick stop bit
// in the four states where it is "x".
constexpr Statusword encode_statusword(State state, Statusword other_bits = 0) {
  const StatePattern& pattern = pattern_of(state);
  return static_cast<Statusword>(pattern.value | (other_bits & ~pattern.mask));
}

// ------------------------------------------------------------------------------------------------
// Quick stop option code (605Ah): how the drive stops on a quick stop, and whether it then leaves Quick
// stop active by itself (0-4: transition 12) or stays there until commanded (5-8: transition 16 back to
// Operation enabled, or Disable voltage). Negative values are manufacturer-specific: not modelled.
enum class QuickStopOption : std::int16_t {
  disable_drive_function = 0,  // no ramp: the motor coasts, the drive goes to Switch on disabled at once
  slow_down_ramp = 1,          // slow down on the slow-down ramp, then Switch on disabled
  quick_stop_ramp = 2,         // ... on the quick stop ramp (6085h), then Switch on disabled
  current_limit = 3,           // ... on the current limit, then Switch on disabled
  voltage_limit = 4,           // ... on the voltage limit, then Switch on disabled
  slow_down_ramp_stay = 5,     // slow down on the slow-down ramp and stay in Quick stop active
  quick_stop_ramp_stay = 6,
  current_limit_stay = 7,
  voltage_limit_stay = 8,
};

// The EPOS4's factory setting, which is also the CiA 402 default: quick stop ramp, then Switch on
// disabled (verify against the firmware specification of the drive in use).
inline constexpr QuickStopOption kEpos4DefaultQuickStopOption = QuickStopOption::quick_stop_ramp;

// 0-4: the drive leaves Quick stop active on its own once stopped (transition 12).
constexpr bool leaves_quick_stop_active(QuickStopOption option) {
  const auto value = static_cast<std::int16_t>(option);
  return value >= 0 && value <= 4;
}

// The option a raw 605Ah value stands for; nullopt for manufacturer-specific (negative) or reserved
// (> 8) values.
constexpr std::optional<QuickStopOption> quick_stop_option_from_raw(std::int16_t raw) {
  if (raw < 0 || raw > 8) return std::nullopt;
  return static_cast<QuickStopOption>(raw);
}

// ------------------------------------------------------------------------------------------------
// The drive side.

// What the drive knows besides the controlword. The default is an ideal drive that initialises, reacts
// to faults and stops instantly, with power on and the EPOS4's quick stop option.
struct DriveEvents {
  bool initialising = false;             // self-test / initialisation still running: holds transition 1
  bool fault = false;                    // a fault condition is present: transition 13, and blocks 15
  bool fault_reaction_running = false;   // holds transition 14
  bool quick_stop_ramp_running = false;  // the quick stop has not reached standstill: holds 12
  // The power stage supply (DC link) is within range. Without it the drive refuses to switch on
  // (transition 3): the state stays Ready to switch on. Losing it in a powered state is a fault
  // (EPOS4: 3220h under-voltage), which the caller reports as `fault`.
  bool voltage_ok = true;
  QuickStopOption quick_stop_option = kEpos4DefaultQuickStopOption;
};

// The events of the table: the drive notices them itself, without a command.
enum class Event : std::uint8_t {
  none,                     // the rule fires on its command
  initialisation_complete,  // !initialising
  fault_detected,           // fault
  fault_reaction_complete,  // !fault_reaction_running
  quick_stop_complete,      // standstill reached, or no ramp at all (option 0)
};

// The conditions a transition needs besides its trigger.
enum class Guard : std::uint8_t {
  none,
  voltage_ok,                // transition 3
  no_fault,                  // transition 15: the fault must be gone
  quick_stop_option_0_to_4,  // transition 12 on completion
  quick_stop_option_5_to_8,  // transition 16
};

// One transition of the PDS FSA: from `from`, on `command` (when event is Event::none) or on `event`,
// if `guard` holds, go to `to`. The number is the spec's.
struct TransitionRule {
  std::uint8_t number;
  State from;
  Command command;
  Event event;
  Guard guard;
  State to;
};

inline constexpr int kNoTransition = -1;

// The outcome of one evaluation: the new state and the number of the transition taken (kNoTransition
// when the state stays).
struct Step {
  State state;
  int transition = kNoTransition;
  constexpr bool changed() const { return transition != kNoTransition; }
  friend constexpr bool operator==(const Step&, const Step&) = default;
};

std::ostream& operator<<(std::ostream& out, const Step& step);  // "Switched on (transition 3)"

// Transition 0: the state after power on or reset.
inline constexpr Step kPowerOn{State::not_ready_to_switch_on, 0};

// The PDS FSA as data. Rules are tried in order and the first that fires wins, so fault detection
// (13) comes first: a fault overrides every command. The command patterns are disjoint, so no other
// order matters within a state.
inline constexpr std::array<TransitionRule, 25> kTransitionTable = [] {
  using enum State;
  constexpr Command no_command = Command::none;
  return std::array<TransitionRule, 25>{{
      // 13: a fault in any state but Fault reaction active and Fault.
      {13, not_ready_to_switch_on, no_command, Event::fault_detected, Guard::none, fault_reaction_active},
      {13, switch_on_disabled, no_command, Event::fault_detected, Guard::none, fault_reaction_active},
      {13, ready_to_switch_on, no_command, Event::fault_detected, Guard::none, fault_reaction_active},
      {13, switched_on, no_command, Event::fault_detected, Guard::none, fault_reaction_active},
      {13, operation_enabled, no_command, Event::fault_detected, Guard::none, fault_reaction_active},
      {13, quick_stop_active, no_command, Event::fault_detected, Guard::none, fault_reaction_active},
      // Automatic transitions.
      {1, not_ready_to_switch_on, no_command, Event::initialisation_complete, Guard::none,
       switch_on_disabled},
      {14, fault_reaction_active, no_command, Event::fault_reaction_complete, Guard::none, fault},
      {12, quick_stop_active, no_command, Event::quick_stop_complete, Guard::quick_stop_option_0_to_4,
       switch_on_disabled},
      // Commands.
      {2, switch_on_disabled, Command::shutdown, Event::none, Guard::none, ready_to_switch_on},
      {3, ready_to_switch_on, Command::switch_on, Event::none, Guard::voltage_ok, switched_on},
      // "Switch on + enable operation": transition 3 now, 4 on the next evaluation.
      {3, ready_to_switch_on, Command::switch_on_and_enable_operation, Event::none, Guard::voltage_ok,
       switched_on},
      {4, switched_on, Command::enable_operation, Event::none, Guard::none, operation_enabled},
      {5, operation_enabled, Command::disable_operation, Event::none, Guard::none, switched_on},
      {6, switched_on, Command::shutdown, Event::none, Guard::none, ready_to_switch_on},
      {7, ready_to_switch_on, Command::quick_stop, Event::none, Guard::none, switch_on_disabled},
      {7, ready_to_switch_on, Command::disable_voltage, Event::none, Guard::none, switch_on_disabled},
      {8, operation_enabled, Command::shutdown, Event::none, Guard::none, ready_to_switch_on},
      {9, operation_enabled, Command::disable_voltage, Event::none, Guard::none, switch_on_disabled},
      {10, switched_on, Command::quick_stop, Event::none, Guard::none, switch_on_disabled},
      {10, switched_on, Command::disable_voltage, Event::none, Guard::none, switch_on_disabled},
      {11, operation_enabled, Command::quick_stop, Event::none, Guard::none, quick_stop_active},
      {12, quick_stop_active, Command::disable_voltage, Event::none, Guard::none, switch_on_disabled},
      {15, fault, Command::fault_reset, Event::none, Guard::no_fault, switch_on_disabled},
      {16, quick_stop_active, Command::enable_operation, Event::none, Guard::quick_stop_option_5_to_8,
       operation_enabled},
  }};
}();

constexpr bool is_active(Event event, const DriveEvents& events) {
  switch (event) {
    case Event::none:
      return false;
    case Event::initialisation_complete:
      return !events.initialising;
    case Event::fault_detected:
      return events.fault;
    case Event::fault_reaction_complete:
      return !events.fault_reaction_running;
    case Event::quick_stop_complete:
      return events.quick_stop_option == QuickStopOption::disable_drive_function ||
             !events.quick_stop_ramp_running;
  }
  return false;
}

constexpr bool holds(Guard guard, const DriveEvents& events) {
  switch (guard) {
    case Guard::none:
      return true;
    case Guard::voltage_ok:
      return events.voltage_ok;
    case Guard::no_fault:
      return !events.fault;
    case Guard::quick_stop_option_0_to_4:
      return leaves_quick_stop_active(events.quick_stop_option);
    case Guard::quick_stop_option_5_to_8:
      return !leaves_quick_stop_active(events.quick_stop_option);
  }
  return false;
}

// One evaluation of the drive's FSA: at most one transition. A compound command ("switch on + enable
// operation") therefore takes two evaluations, as it takes two of the drive's own cycles.
constexpr Step next_state(State state, Command command, const DriveEvents& events) {
  for (const TransitionRule& rule : kTransitionTable) {
    if (rule.from != state) continue;
    const bool triggered =
        rule.event != Event::none ? is_active(rule.event, events) : rule.command == command;
    if (triggered && holds(rule.guard, events)) return {rule.to, rule.number};
  }
  return {state, kNoTransition};
}

// The same from the raw controlwords (the previous one for the fault reset edge).
constexpr Step next_state(State state, Controlword previous, Controlword current, const DriveEvents& events) {
  return next_state(state, decode_command(previous, current), events);
}

// The drive side with its one word of memory, the last controlword received (for the fault reset
// edge). A value type: copy it to branch a scenario.
struct DriveStateMachine {
  State state = kPowerOn.state;
  Controlword last_controlword = 0;

  constexpr Step step(Controlword controlword, const DriveEvents& events) {
    const Step result = next_state(state, last_controlword, controlword, events);
    state = result.state;
    last_controlword = controlword;
    return result;
  }
  constexpr Statusword statusword(Statusword other_bits = 0) const {
    return encode_statusword(state, other_bits);
  }
};

// ------------------------------------------------------------------------------------------------
// The master side.

// Where the master wants a drive to be.
enum class TargetState : std::uint8_t {
  switch_on_disabled,  // off: no power to the motor
  ready_to_switch_on,
  switched_on,
  operation_enabled,  // following set-points
  // Stop now: quick stop from Operation enabled (transition 11). Reached in Quick stop active, or in
  // Switch on disabled once a quick stop with 605Ah 0-4 has finished (12) or when the drive was not
  // enabled (7, 10). Never resets a fault.
  quick_stop,
};

std::string_view to_string(TargetState target);
std::ostream& operator<<(std::ostream& out, TargetState target);

namespace detail {

// The enabling ladder Switch on disabled < Ready to switch on < Switched on < Operation enabled, one
// rung per cycle in either direction. Down the ladder the master disables operation first (5, the stop
// per 605Ch), then shuts down (6), then disables the voltage (7), so the motor is stopped before the
// power stage is off; the shortcuts 8, 9 and 10 are left to the quick stop and to faults.
struct LadderRung {
  State state;
  Controlword up;    // toward Operation enabled
  Controlword down;  // toward Switch on disabled
  Controlword hold;  // keeps the drive where it is
};

inline constexpr std::array<LadderRung, 4> kLadder{{
    {State::switch_on_disabled, controlword::kShutdown, controlword::kDisableVoltage,
     controlword::kDisableVoltage},
    {State::ready_to_switch_on, controlword::kSwitchOn, controlword::kDisableVoltage, controlword::kShutdown},
    {State::switched_on, controlword::kEnableOperation, controlword::kShutdown, controlword::kSwitchOn},
    {State::operation_enabled, controlword::kEnableOperation, controlword::kDisableOperation,
     controlword::kEnableOperation},
}};

static_assert(kLadder[0].state == State::switch_on_disabled &&
              kLadder[1].state == State::ready_to_switch_on && kLadder[2].state == State::switched_on &&
              kLadder[3].state == State::operation_enabled);

// The rung of a state on the ladder; -1 off it.
constexpr int rung_of(State state) {
  for (std::size_t i = 0; i < kLadder.size(); ++i) {
    if (kLadder[i].state == state) return static_cast<int>(i);
  }
  return -1;
}

constexpr int rung_of(TargetState target) {
  switch (target) {
    case TargetState::switch_on_disabled:
      return 0;
    case TargetState::ready_to_switch_on:
      return 1;
    case TargetState::switched_on:
      return 2;
    case TargetState::operation_enabled:
      return 3;
    case TargetState::quick_stop:
      return -1;
  }
  return -1;
}

// One rung up, one down, or hold, from rung `from` (0-3) toward `target` (not quick_stop).
constexpr Controlword climb(std::size_t from, TargetState target) {
  const LadderRung& rung = kLadder[from];
  const int to = rung_of(target);
  if (to > static_cast<int>(from)) return rung.up;
  if (to < static_cast<int>(from)) return rung.down;
  return rung.hold;
}

}  // namespace detail

// The controlword (command bits only; add halt and mode bits with controlword::with_command) that moves
// a drive in `current` one step toward `target`. `previous` is the controlword sent last cycle: a fault
// is reset by a rising edge of bit 7, so in Fault the master alternates 0x0080 and 0x0000 on successive
// cycles until the drive leaves Fault (it stays while the fault is still present).
//   Not ready to switch on, Fault reaction active: 0x0000 (the drive moves on by itself; bit 7 low
//     prepares the reset edge);
//   Quick stop active: toward Operation enabled 0x000F (transition 16 with 605Ah 5-8; with 0-4 the drive
//     finishes the stop, goes to Switch on disabled, and the walk goes on from there); toward the other
//     states 0x0000 (transition 12, the power stage goes off at once).
constexpr Controlword command_toward(State current, TargetState target, Controlword previous) {
  if (target == TargetState::quick_stop) return controlword::kQuickStop;
  switch (current) {
    case State::not_ready_to_switch_on:
    case State::fault_reaction_active:
      return controlword::kDisableVoltage;
    case State::fault:
      return (previous & controlword::kFaultResetBit) != 0 ? controlword::kDisableVoltage
                                                           : controlword::kFaultReset;
    case State::quick_stop_active:
      return target == TargetState::operation_enabled ? controlword::kEnableOperation
                                                      : controlword::kDisableVoltage;
    case State::switch_on_disabled:
      return detail::climb(0, target);
    case State::ready_to_switch_on:
      return detail::climb(1, target);
    case State::switched_on:
      return detail::climb(2, target);
    case State::operation_enabled:
      return detail::climb(3, target);
  }
  return controlword::kDisableVoltage;
}

// True when a drive in `current` is where `target` asks it to be.
constexpr bool has_reached(State current, TargetState target) {
  if (target == TargetState::quick_stop) {
    return current == State::quick_stop_active || current == State::switch_on_disabled;
  }
  return detail::rung_of(current) == detail::rung_of(target);
}

}  // namespace legbench::cia402
