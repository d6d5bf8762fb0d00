#include <legbench/drivers/cia402/controlword.h>

#include <ostream>

namespace legbench::cia402 {

std::string_view to_string(Command command) {
  switch (command) {
    case Command::none:
      return "none";
    case Command::shutdown:
      return "shutdown";
    case Command::switch_on:  // = disable_operation
      return "switch on / disable operation";
    case Command::enable_operation:  // = switch_on_and_enable_operation
      return "enable operation";
    case Command::disable_voltage:
      return "disable voltage";
    case Command::quick_stop:
      return "quick stop";
    case Command::fault_reset:
      return "fault reset";
  }
  return "?";
}

std::ostream& operator<<(std::ostream& out, Command command) { return out << to_string(command); }

}  // namespace legbench::cia402
