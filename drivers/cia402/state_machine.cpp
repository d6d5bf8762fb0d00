#include <legbench/drivers/cia402/state_machine.h>

#include <ostream>

namespace legbench::cia402 {

// Every number of the spec's transitions 1-16 has a rule (0 is kPowerOn), and every rule leaves the
// state it starts from.
static_assert([] {
  for (int number = 1; number <= 16; ++number) {
    bool found = false;
    for (const TransitionRule& rule : kTransitionTable) found = found || rule.number == number;
    if (!found) return false;
  }
  for (const TransitionRule& rule : kTransitionTable) {
    if (rule.from == rule.to) return false;
    if ((rule.event == Event::none) == (rule.command == Command::none)) return false;  // one trigger each
  }
  return true;
}());

std::string_view to_string(State state) {
  switch (state) {
    case State::not_ready_to_switch_on:
      return "Not ready to switch on";
    case State::switch_on_disabled:
      return "Switch on disabled";
    case State::ready_to_switch_on:
      return "Ready to switch on";
    case State::switched_on:
      return "Switched on";
    case State::operation_enabled:
      return "Operation enabled";
    case State::quick_stop_active:
      return "Quick stop active";
    case State::fault_reaction_active:
      return "Fault reaction active";
    case State::fault:
      return "Fault";
  }
  return "?";
}

std::ostream& operator<<(std::ostream& out, State state) { return out << to_string(state); }

std::ostream& operator<<(std::ostream& out, const Step& step) {
  out << step.state;
  if (step.changed()) return out << " (transition " << step.transition << ")";
  return out << " (no transition)";
}

std::string_view to_string(TargetState target) {
  switch (target) {
    case TargetState::switch_on_disabled:
      return "switch on disabled";
    case TargetState::ready_to_switch_on:
      return "ready to switch on";
    case TargetState::switched_on:
      return "switched on";
    case TargetState::operation_enabled:
      return "operation enabled";
    case TargetState::quick_stop:
      return "quick stop";
  }
  return "?";
}

std::ostream& operator<<(std::ostream& out, TargetState target) { return out << to_string(target); }

}  // namespace legbench::cia402
