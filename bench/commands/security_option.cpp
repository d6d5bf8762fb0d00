// --security DIR: see security_option.h.

#include <legbench/bench/commands/security_option.h>

namespace legbench::commands {

CLI::Option* add_security_option(CLI::App* command, std::string& dir, std::string_view role, bool check_now) {
  CLI::Option* option = command->add_option(
      "--security", dir,
      "DDS Security: the lab's folder made by `legbench security init DIR`; the participant authenticates as " +
          std::string(role) + ", and reads and writes only what the role's permissions allow, encrypted (docs/security.md)");
  option->type_name("DIR");
  if (check_now) {
    const std::string fixed_role(role);
    option->check(
        [fixed_role](const std::string& value) -> std::string {
          try {
            telemetry::load_security_identity(value, fixed_role);
            return {};
          } catch (const telemetry::SecurityError& error) {
            return error.what();
          }
        },
        "DIR");
  }
  return option;
}

std::optional<telemetry::SecurityIdentity> security_identity(const std::string& dir, std::string_view role) {
  if (dir.empty()) return std::nullopt;
  return telemetry::load_security_identity(dir, role);
}

}  // namespace legbench::commands
