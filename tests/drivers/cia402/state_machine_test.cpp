// The PDS finite state automaton of CiA 402-2 from both ends of the bus: the statusword coding of every
// state (every one of the 65536 statuswords), every (state, controlword) pair on the drive side, the
// events, and the master walking a drive from every state to every target.

#include <legbench/drivers/cia402/state_machine.h>

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "tests/drivers/cia402/spec_tables.h"

namespace legbench::cia402 {
namespace {

using enum State;
using testing::kSpecStates;
using testing::spec_command;

constexpr std::array<Command, 7> kCommands{
    Command::none,       Command::shutdown,   Command::switch_on,  Command::enable_operation,
    Command::disable_voltage, Command::quick_stop, Command::fault_reset};

// ------------------------------------------------------------------------------------------------
// Statusword coding

TEST(DecodeState, EveryStatuswordDecodesAsTheSpecsStateCodingSays) {
  int coding_a_state = 0;
  for (std::uint32_t word = 0; word <= 0xFFFF; ++word) {
    const auto statusword = static_cast<Statusword>(word);
    std::optional<State> expected;
    int matches = 0;
    for (const testing::SpecState& row : kSpecStates) {
      if (row.pattern.matches(statusword)) {
        ++matches;
        expected = row.state;
      }
    }
    ASSERT_LE(matches, 1) << "the spec's patterns overlap at 0x" << std::hex << word;
    ASSERT_EQ(decode_state(statusword), expected) << "statusword 0x" << std::hex << word;
    if (expected) ++coding_a_state;
  }
  // Four patterns fix 5 of the 16 bits (2^11 statuswords each), four fix 6 (2^10 each); the rest of the
  // statuswords code no state.
  EXPECT_EQ(coding_a_state, 4 * 2048 + 4 * 1024);
}

TEST(DecodeState, TypicalStatuswordsOfADrive) {
  EXPECT_EQ(decode_state(0x0000), not_ready_to_switch_on);
  EXPECT_EQ(decode_state(0x0040), switch_on_disabled);
  EXPECT_EQ(decode_state(0x0060), switch_on_disabled);  // quick stop bit is x here
  EXPECT_EQ(decode_state(0x0240), switch_on_disabled);  // remote
  EXPECT_EQ(decode_state(0x0021), ready_to_switch_on);
  EXPECT_EQ(decode_state(0x0231), ready_to_switch_on);  // voltage enabled, remote
  EXPECT_EQ(decode_state(0x0233), switched_on);
  EXPECT_EQ(decode_state(0x0237), operation_enabled);
  EXPECT_EQ(decode_state(0x1637), operation_enabled);  // + target reached, set-point acknowledge
  EXPECT_EQ(decode_state(0x0217), quick_stop_active);
  EXPECT_EQ(decode_state(0x021F), fault_reaction_active);
  EXPECT_EQ(decode_state(0x0218), fault);
  EXPECT_EQ(decode_state(0x0298), fault);  // + warning
  EXPECT_EQ(decode_state(0x0001), std::nullopt);  // ready to switch on without quick stop: no state
  EXPECT_EQ(decode_state(0x0048), std::nullopt);  // fault and switch on disabled together
}

// Given any state and any bits in the free positions, the statusword still decodes to that state, and
// the free bits come through unchanged.
TEST(EncodeStatusword, DontCareBitsNeverChangeTheState) {
  for (const State state : kAllStates) {
    const StatePattern& pattern = pattern_of(state);
    for (std::uint32_t other = 0; other <= 0xFFFF; ++other) {
      const Statusword statusword = encode_statusword(state, static_cast<Statusword>(other));
      ASSERT_EQ(decode_state(statusword), state) << state << " with 0x" << std::hex << other;
      ASSERT_EQ(statusword & ~pattern.mask, other & ~pattern.mask) << state;
    }
  }
  EXPECT_EQ(encode_statusword(operation_enabled), 0x0027);
  EXPECT_EQ(encode_statusword(operation_enabled, statusword::kVoltageEnabledBit | statusword::kRemoteBit),
            0x0237);
  // The pattern wins over the other bits: no quick stop bit in Quick stop active, whatever is asked.
  EXPECT_EQ(encode_statusword(quick_stop_active, 0xFFFF) & statusword::kQuickStopBit, 0);
}

// ------------------------------------------------------------------------------------------------
// The drive side: every (state, command) pair

// The spec's transitions that a command triggers (the table in state_machine.h's header, written out
// again here from CiA 402-2), with 605Ah at its EPOS4 default and no fault present. Every pair not
// listed leaves the state as it is.
struct SpecMove {
  State from;
  Command command;
  State to;
  int transition;
};
constexpr std::array<SpecMove, 15> kSpecMoves{{
    {switch_on_disabled, Command::shutdown, ready_to_switch_on, 2},
    {ready_to_switch_on, Command::switch_on, switched_on, 3},
    {ready_to_switch_on, Command::switch_on_and_enable_operation, switched_on, 3},
    {switched_on, Command::enable_operation, operation_enabled, 4},
    {operation_enabled, Command::disable_operation, switched_on, 5},
    {switched_on, Command::shutdown, ready_to_switch_on, 6},
    {ready_to_switch_on, Command::quick_stop, switch_on_disabled, 7},
    {ready_to_switch_on, Command::disable_voltage, switch_on_disabled, 7},
    {operation_enabled, Command::shutdown, ready_to_switch_on, 8},
    {operation_enabled, Command::disable_voltage, switch_on_disabled, 9},
    {switched_on, Command::quick_stop, switch_on_disabled, 10},
    {switched_on, Command::disable_voltage, switch_on_disabled, 10},
    {operation_enabled, Command::quick_stop, quick_stop_active, 11},
    {quick_stop_active, Command::disable_voltage, switch_on_disabled, 12},
    {fault, Command::fault_reset, switch_on_disabled, 15},
}};

Step spec_step(State from, Command command) {
  for (const SpecMove& move : kSpecMoves) {
    if (move.from == from && move.command == command) return {move.to, move.transition};
  }
  return {from, kNoTransition};
}

// Events that hold every automatic transition (1, 12 on completion, 14), so that only commands act.
constexpr DriveEvents kOnlyCommandsAct{.initialising = true,
                                       .fault = false,
                                       .fault_reaction_running = true,
                                       .quick_stop_ramp_running = true};

TEST(DriveSide, EveryStateAndCommandLeadsWhereTheSpecSays) {
  for (const State state : kAllStates) {
    for (const Command command : kCommands) {
      EXPECT_EQ(next_state(state, command, kOnlyCommandsAct), spec_step(state, command))
          << "from " << state << " on " << command;
    }
  }
}

// The same from every raw controlword, decoded the spec's way, after a controlword with bit 7 clear
// (so that bit 7 set is a fault reset edge) and after one with bit 7 set (no edge).
TEST(DriveSide, EveryStateAndControlwordLeadsWhereTheSpecSays) {
  for (const State state : kAllStates) {
    for (const Controlword previous : {Controlword{0x0000}, Controlword{0x0080}}) {
      for (std::uint32_t word = 0; word <= 0xFFFF; ++word) {
        const auto controlword = static_cast<Controlword>(word);
        ASSERT_EQ(next_state(state, previous, controlword, kOnlyCommandsAct),
                  spec_step(state, spec_command(previous, controlword)))
            << "from " << state << " on 0x" << std::hex << word << " after 0x" << previous;
      }
    }
  }
}

TEST(DriveSide, IllegalCommandsLeaveTheState) {
  // Commands a master might get wrong: enable operation or switch on from Switch on disabled (shutdown
  // comes first), a fault reset outside Fault, shutdown or switch on while quick-stopping, anything
  // with bit 7 held high.
  const DriveEvents events = kOnlyCommandsAct;
  EXPECT_EQ(next_state(switch_on_disabled, 0x0000, 0x000F, events), (Step{switch_on_disabled}));
  EXPECT_EQ(next_state(switch_on_disabled, 0x0000, 0x0007, events), (Step{switch_on_disabled}));
  EXPECT_EQ(next_state(operation_enabled, 0x000F, 0x008F, events), (Step{operation_enabled}));
  EXPECT_EQ(next_state(operation_enabled, 0x008F, 0x008F, events), (Step{operation_enabled}));
  EXPECT_EQ(next_state(quick_stop_active, 0x0002, 0x0006, events), (Step{quick_stop_active}));
  EXPECT_EQ(next_state(quick_stop_active, 0x0002, 0x000F, events), (Step{quick_stop_active}));
  EXPECT_EQ(next_state(fault, 0x0000, 0x000F, events), (Step{fault}));
  EXPECT_EQ(next_state(fault_reaction_active, 0x0000, 0x0080, events), (Step{fault_reaction_active}));
}

// ------------------------------------------------------------------------------------------------
// The drive side: events

TEST(DriveSide, PowerOnIsTransition0AndInitialisationTransition1) {
  EXPECT_EQ(kPowerOn, (Step{not_ready_to_switch_on, 0}));
  EXPECT_EQ(DriveStateMachine{}.state, not_ready_to_switch_on);
  for (const Command command : kCommands) {
    EXPECT_EQ(next_state(not_ready_to_switch_on, command, {.initialising = true}),
              (Step{not_ready_to_switch_on}));
    EXPECT_EQ(next_state(not_ready_to_switch_on, command, {}), (Step{switch_on_disabled, 1})) << command;
  }
}

TEST(DriveSide, AFaultInAnyStateButTheFaultStatesStartsTheFaultReaction) {
  for (const State state : {not_ready_to_switch_on, switch_on_disabled, ready_to_switch_on, switched_on,
                            operation_enabled, quick_stop_active}) {
    for (const Command command : kCommands) {
      // Even an enable operation or a fault reset cannot override it.
      EXPECT_EQ(next_state(state, command, {.fault = true}), (Step{fault_reaction_active, 13}))
          << state << " " << command;
    }
  }
  for (const Command command : kCommands) {
    EXPECT_EQ(next_state(fault_reaction_active, command, {.fault = true, .fault_reaction_running = true}),
              (Step{fault_reaction_active}));
    EXPECT_EQ(next_state(fault, command, {.fault = true}), (Step{fault})) << command;
  }
}

TEST(DriveSide, FaultReactionEndsInFaultOnceComplete) {
  for (const Command command : kCommands) {
    EXPECT_EQ(next_state(fault_reaction_active, command, {.fault_reaction_running = true}),
              (Step{fault_reaction_active}));
    // The fault may well still be present: the reaction is over, the drive is in Fault.
    EXPECT_EQ(next_state(fault_reaction_active, command, {.fault = true}), (Step{fault, 14})) << command;
  }
}

TEST(DriveSide, FaultResetNeedsTheFaultGoneAndARisingEdge) {
  EXPECT_EQ(next_state(fault, 0x0000, 0x0080, {.fault = true}), (Step{fault}));
  EXPECT_EQ(next_state(fault, 0x0080, 0x0080, {}), (Step{fault}));  // held high: no edge
  EXPECT_EQ(next_state(fault, 0x0000, 0x0080, {}), (Step{switch_on_disabled, 15}));
  EXPECT_EQ(next_state(fault, 0x000F, 0x008F, {}), (Step{switch_on_disabled, 15}));  // other bits x
}

TEST(DriveSide, SwitchOnNeedsPowerStageVoltage) {
  EXPECT_EQ(next_state(ready_to_switch_on, Command::switch_on, {.voltage_ok = false}),
            (Step{ready_to_switch_on}));
  EXPECT_EQ(next_state(ready_to_switch_on, Command::switch_on_and_enable_operation, {.voltage_ok = false}),
            (Step{ready_to_switch_on}));
  EXPECT_EQ(next_state(ready_to_switch_on, Command::switch_on, {}), (Step{switched_on, 3}));
  // Only transition 3 depends on it.
  EXPECT_EQ(next_state(switch_on_disabled, Command::shutdown, {.voltage_ok = false}),
            (Step{ready_to_switch_on, 2}));
}

TEST(DriveSide, SwitchOnAndEnableOperationTakesTwoEvaluations) {
  DriveStateMachine drive{ready_to_switch_on, controlword::kShutdown};
  EXPECT_EQ(drive.step(controlword::kSwitchOnAndEnableOperation, {}), (Step{switched_on, 3}));
  EXPECT_EQ(drive.step(controlword::kSwitchOnAndEnableOperation, {}), (Step{operation_enabled, 4}));
}

// 605Ah 0-4: the drive leaves Quick stop active by itself once stopped (12); 5-8: it stays, and only
// enable operation (16) or disable voltage (12) move it.
TEST(DriveSide, QuickStopOptionDecidesWhereTheQuickStopEnds) {
  for (std::int16_t raw = 0; raw <= 8; ++raw) {
    const QuickStopOption option = *quick_stop_option_from_raw(raw);
    const bool leaves = raw <= 4;
    EXPECT_EQ(leaves_quick_stop_active(option), leaves);
    // Stopped: 0-4 go on to Switch on disabled whatever the command.
    for (const Command command : kCommands) {
      const Step step = next_state(quick_stop_active, command, {.quick_stop_option = option});
      if (leaves) {
        EXPECT_EQ(step, (Step{switch_on_disabled, 12})) << "605Ah = " << raw << ", " << command;
      } else if (command == Command::enable_operation) {
        EXPECT_EQ(step, (Step{operation_enabled, 16})) << "605Ah = " << raw;
      } else if (command == Command::disable_voltage) {
        EXPECT_EQ(step, (Step{switch_on_disabled, 12})) << "605Ah = " << raw;
      } else {
        EXPECT_EQ(step, (Step{quick_stop_active})) << "605Ah = " << raw << ", " << command;
      }
    }
    // Still ramping down: only option 0 (no ramp, the motor coasts) leaves at once.
    const Step ramping = next_state(quick_stop_active, Command::quick_stop,
                                    {.quick_stop_ramp_running = true, .quick_stop_option = option});
    EXPECT_EQ(ramping, (raw == 0 ? Step{switch_on_disabled, 12} : Step{quick_stop_active})) << raw;
  }
  EXPECT_EQ(quick_stop_option_from_raw(-1), std::nullopt);  // manufacturer-specific
  EXPECT_EQ(quick_stop_option_from_raw(9), std::nullopt);   // reserved
  EXPECT_EQ(static_cast<int>(kEpos4DefaultQuickStopOption), 2);
}

// ------------------------------------------------------------------------------------------------
// The master side

// Every bit the statusword may carry besides the state: the master must decode through them.
constexpr Statusword kAllOtherBits = 0xFFFF;

struct Walk {
  int cycles = 0;
  bool reached = false;
  State final_state = not_ready_to_switch_on;
  std::array<int, 8> transitions{};
  int transition_count = 0;
};

// The master and one drive in lockstep: each cycle the master reads the statusword, and unless the
// target is reached sends command_toward(...); the drive evaluates it once.
constexpr Walk walk(State start, TargetState target, DriveEvents events = {}, Controlword previous = 0,
                    int max_cycles = 12) {
  DriveStateMachine drive{start, previous};
  Walk result;
  Controlword sent = previous;
  for (; result.cycles < max_cycles; ++result.cycles) {
    const std::optional<State> seen = decode_state(drive.statusword(kAllOtherBits));
    if (!seen) break;
    if (has_reached(*seen, target)) {
      result.reached = true;
      break;
    }
    sent = command_toward(*seen, target, sent);
    const Step step = drive.step(sent, events);
    if (step.changed() && result.transition_count < 8) {
      result.transitions[static_cast<std::size_t>(result.transition_count++)] = step.transition;
    }
  }
  result.final_state = drive.state;
  return result;
}

// The walk is pure: it runs at compile time.
static_assert(walk(switch_on_disabled, TargetState::operation_enabled).cycles == 3);
static_assert(walk(fault, TargetState::operation_enabled).reached);

std::vector<int> transitions_of(const Walk& w) {
  return {w.transitions.begin(), w.transitions.begin() + w.transition_count};
}

// Given a drive in each state (an ideal drive: it initialises, reacts and stops at once; 605Ah at the
// EPOS4 default), when the master walks it to each target, then it gets there in this many cycles.
TEST(MasterSide, ReachesEveryTargetFromEveryStateInTheExpectedNumberOfCycles) {
  struct Row {
    State start;
    std::array<int, 4> cycles;  // to Switch on disabled, Ready to switch on, Switched on, Operation enabled
  };
  constexpr std::array<Row, 8> kExpected{{
      {not_ready_to_switch_on, {1, 2, 3, 4}},  // 1 by itself, then up the ladder
      {switch_on_disabled, {0, 1, 2, 3}},
      {ready_to_switch_on, {1, 0, 1, 2}},
      {switched_on, {2, 1, 0, 1}},
      {operation_enabled, {3, 2, 1, 0}},   // down one rung per cycle: 5, 6, 7
      {quick_stop_active, {1, 2, 3, 4}},   // 12 (stop completed, or disable voltage), then up
      {fault_reaction_active, {2, 3, 4, 5}},  // 14, fault reset 15, then up
      {fault, {1, 2, 3, 4}},                  // fault reset 15, then up
  }};
  constexpr std::array<TargetState, 4> kTargets{
      TargetState::switch_on_disabled, TargetState::ready_to_switch_on, TargetState::switched_on,
      TargetState::operation_enabled};
  for (const Row& row : kExpected) {
    for (std::size_t t = 0; t < kTargets.size(); ++t) {
      const Walk w = walk(row.start, kTargets[t]);
      EXPECT_TRUE(w.reached) << row.start << " -> " << kTargets[t];
      EXPECT_EQ(w.cycles, row.cycles[t]) << row.start << " -> " << kTargets[t];
    }
  }
}

TEST(MasterSide, WalksThroughTheSpecsTransitions) {
  EXPECT_EQ(transitions_of(walk(not_ready_to_switch_on, TargetState::operation_enabled)),
            (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(transitions_of(walk(operation_enabled, TargetState::switch_on_disabled)),
            (std::vector<int>{5, 6, 7}));
  EXPECT_EQ(transitions_of(walk(fault_reaction_active, TargetState::operation_enabled)),
            (std::vector<int>{14, 15, 2, 3, 4}));
  EXPECT_EQ(transitions_of(walk(quick_stop_active, TargetState::operation_enabled)),
            (std::vector<int>{12, 2, 3, 4}));
  // With 605Ah 5-8 the drive waits in Quick stop active, and enable operation takes it straight back.
  EXPECT_EQ(transitions_of(walk(quick_stop_active, TargetState::operation_enabled,
                                {.quick_stop_option = QuickStopOption::quick_stop_ramp_stay})),
            (std::vector<int>{16}));
  EXPECT_EQ(transitions_of(walk(quick_stop_active, TargetState::switch_on_disabled,
                                {.quick_stop_option = QuickStopOption::quick_stop_ramp_stay})),
            (std::vector<int>{12}));
}

TEST(MasterSide, QuickStopTargetStopsEveryDriveButNeverResetsAFault) {
  EXPECT_EQ(transitions_of(walk(operation_enabled, TargetState::quick_stop)), (std::vector<int>{11}));
  EXPECT_EQ(transitions_of(walk(switched_on, TargetState::quick_stop)), (std::vector<int>{10}));
  EXPECT_EQ(transitions_of(walk(ready_to_switch_on, TargetState::quick_stop)), (std::vector<int>{7}));
  EXPECT_EQ(walk(switch_on_disabled, TargetState::quick_stop).cycles, 0);
  EXPECT_EQ(walk(quick_stop_active, TargetState::quick_stop).cycles, 0);
  EXPECT_EQ(transitions_of(walk(not_ready_to_switch_on, TargetState::quick_stop)), (std::vector<int>{1}));
  for (const State start : {fault_reaction_active, fault}) {
    const Walk w = walk(start, TargetState::quick_stop);
    EXPECT_FALSE(w.reached) << start;
    EXPECT_EQ(w.final_state, fault) << start;
  }
}

TEST(MasterSide, CommandsAreTheSpecsValues) {
  EXPECT_EQ(command_toward(switch_on_disabled, TargetState::operation_enabled, 0), 0x0006);
  EXPECT_EQ(command_toward(ready_to_switch_on, TargetState::operation_enabled, 0), 0x0007);
  EXPECT_EQ(command_toward(switched_on, TargetState::operation_enabled, 0), 0x000F);
  EXPECT_EQ(command_toward(operation_enabled, TargetState::operation_enabled, 0), 0x000F);
  EXPECT_EQ(command_toward(operation_enabled, TargetState::switched_on, 0), 0x0007);
  EXPECT_EQ(command_toward(switched_on, TargetState::ready_to_switch_on, 0), 0x0006);
  EXPECT_EQ(command_toward(ready_to_switch_on, TargetState::switch_on_disabled, 0), 0x0000);
  EXPECT_EQ(command_toward(switch_on_disabled, TargetState::switch_on_disabled, 0), 0x0000);
  EXPECT_EQ(command_toward(quick_stop_active, TargetState::operation_enabled, 0), 0x000F);
  EXPECT_EQ(command_toward(quick_stop_active, TargetState::switched_on, 0), 0x0000);
  for (const State state : kAllStates) {
    EXPECT_EQ(command_toward(state, TargetState::quick_stop, 0x000F), 0x0002) << state;
  }
  // The fault reset edge: 0x0080 after a controlword with bit 7 clear, else 0x0000 first.
  EXPECT_EQ(command_toward(fault, TargetState::operation_enabled, 0x000F), 0x0080);
  EXPECT_EQ(command_toward(fault, TargetState::operation_enabled, 0x0080), 0x0000);
  EXPECT_EQ(command_toward(fault_reaction_active, TargetState::operation_enabled, 0x000F), 0x0000);
}

// ------------------------------------------------------------------------------------------------
// Scenarios, master and drive together

// Given a drive in Operation enabled with the EPOS4's 605Ah, when the master asks for a quick stop,
// then the drive enters Quick stop active (11), stays there while it ramps down, and goes on to Switch
// on disabled by itself once stopped (12); from there the master brings it back up.
TEST(Scenario, QuickStopFromOperationEnabledEndsInSwitchOnDisabled) {
  DriveStateMachine drive{operation_enabled, controlword::kEnableOperation};
  DriveEvents events;  // kEpos4DefaultQuickStopOption
  Controlword sent = controlword::kEnableOperation;
  const auto cycle = [&](TargetState target) {
    sent = command_toward(*decode_state(drive.statusword(statusword::kVoltageEnabledBit)), target, sent);
    return drive.step(sent, events);
  };

  events.quick_stop_ramp_running = true;
  EXPECT_EQ(cycle(TargetState::quick_stop), (Step{quick_stop_active, 11}));
  EXPECT_EQ(sent, 0x0002);
  EXPECT_EQ(drive.statusword() & statusword::kQuickStopBit, 0);  // active low
  for (int ramp_cycle = 0; ramp_cycle < 3; ++ramp_cycle) {
    EXPECT_EQ(cycle(TargetState::quick_stop), (Step{quick_stop_active})) << ramp_cycle;
  }
  events.quick_stop_ramp_running = false;  // standstill
  EXPECT_EQ(cycle(TargetState::quick_stop), (Step{switch_on_disabled, 12}));
  EXPECT_EQ(decode_state(drive.statusword()), switch_on_disabled);

  EXPECT_EQ(cycle(TargetState::operation_enabled), (Step{ready_to_switch_on, 2}));
  EXPECT_EQ(cycle(TargetState::operation_enabled), (Step{switched_on, 3}));
  EXPECT_EQ(cycle(TargetState::operation_enabled), (Step{operation_enabled, 4}));
}

// Given a drive in Operation enabled, when a fault occurs, then it reacts (13), enters Fault (14), and
// leaves Fault only on a rising edge of bit 7 once the fault is gone (15), with the master alternating
// 0x0080 and 0x0000 meanwhile.
TEST(Scenario, FaultReactionFaultAndFaultReset) {
  DriveStateMachine drive{operation_enabled, controlword::kEnableOperation};
  DriveEvents events{.fault = true, .fault_reaction_running = true};
  Controlword sent = controlword::kEnableOperation;
  const auto cycle = [&] {
    sent = command_toward(*decode_state(drive.statusword()), TargetState::operation_enabled, sent);
    return drive.step(sent, events);
  };

  EXPECT_EQ(cycle(), (Step{fault_reaction_active, 13}));  // the master still sent 0x000F
  EXPECT_EQ(cycle(), (Step{fault_reaction_active}));
  EXPECT_EQ(sent, 0x0000);  // nothing to command; bit 7 low for the edge to come
  events.fault_reaction_running = false;
  EXPECT_EQ(cycle(), (Step{fault, 14}));
  EXPECT_NE(drive.statusword() & statusword::kFaultBit, 0);

  // The fault is still present: the resets go unanswered, the master keeps alternating.
  std::vector<Controlword> sent_in_fault;
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(cycle(), (Step{fault}));
    sent_in_fault.push_back(sent);
  }
  EXPECT_EQ(sent_in_fault, (std::vector<Controlword>{0x0080, 0x0000, 0x0080, 0x0000}));

  events.fault = false;
  EXPECT_EQ(cycle(), (Step{switch_on_disabled, 15}));
  EXPECT_EQ(sent, 0x0080);
  EXPECT_EQ(cycle(), (Step{ready_to_switch_on, 2}));
  EXPECT_EQ(sent, 0x0006);
}

TEST(Scenario, AFaultResetHeldHighDoesNotReset) {
  DriveStateMachine drive{fault, 0x0000};
  EXPECT_EQ(drive.step(0x0080, {.fault = true}), (Step{fault}));  // edge, but the fault is present
  EXPECT_EQ(drive.step(0x0080, {}), (Step{fault}));               // gone, but no edge
  EXPECT_EQ(drive.step(0x0000, {}), (Step{fault}));
  EXPECT_EQ(drive.step(0x0080, {}), (Step{switch_on_disabled, 15}));
}

}  // namespace
}  // namespace legbench::cia402
