#pragma once
// `--security DIR` of the commands with a DDS participant (run, record, dashboard; the service and
// its clients): the lab's DDS Security folder made by `legbench security init` (docs/security.md).
// Without it the participant is a plain one, as before.

#include <optional>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include <legbench/bench/telemetry/security_identity.h>

namespace legbench::commands {

// Adds --security DIR to `command`, the participant taking `role` (its help says which). When the role
// is fixed (`check_now`), the folder is checked while parsing: a missing or unusable file is a usage
// error (exit 2) naming it, before anything starts.
CLI::Option* add_security_option(CLI::App* command, std::string& dir, std::string_view role, bool check_now = true);

// The identity of `role` in `dir`; none when `dir` is empty (no --security). SecurityError naming
// the file that is missing or unusable.
std::optional<telemetry::SecurityIdentity> security_identity(const std::string& dir, std::string_view role);

}  // namespace legbench::commands
