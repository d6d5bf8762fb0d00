#pragma once
// Each subcommand lives in its own file and registers itself on the top-level CLI11 app.
// A command's callback stores its exit code in the shared CommandContext.

#include <CLI/CLI.hpp>

namespace legbench::commands {

// Exit codes shared by every command (docs/commands.md, "Exit codes").
enum ExitCode : int {
  kExitOk = 0,
  kExitAcceptanceFailed = 1,
  kExitBadInput = 2,
  kExitSafeStop = 3,
};

struct CommandContext {
  int exit_code = kExitOk;
};

void register_plant_command(CLI::App& app, CommandContext& context);
// `legbench bus serve|record|replay` (bus_command.cpp).
void register_bus_command(CLI::App& app, CommandContext& context);
// `legbench emulate` (emulate_command.cpp).
void register_emulate_command(CLI::App& app, CommandContext& context);
// `legbench run` (run_command.cpp): the bench daemon.
void register_run_command(CLI::App& app, CommandContext& context);
// `legbench bench latency|lockstep` (bench_command.cpp): benchmarks of the bench, as tables.
void register_bench_command(CLI::App& app, CommandContext& context);
// `legbench record` (record_command.cpp) and `legbench check` (check_command.cpp): a run's DDS recording, judged again.
void register_record_command(CLI::App& app, CommandContext& context);
void register_check_command(CLI::App& app, CommandContext& context);
// `legbench dashboard` (dashboard_command.cpp): the lab's live web page over DDS, and Foxglove WebSocket.
void register_dashboard_command(CLI::App& app, CommandContext& context);
// `legbench report` (report_command.cpp): a run folder's self-contained HTML report.
void register_report_command(CLI::App& app, CommandContext& context);
// `legbench sweep` (sweep_command.cpp): a scenario's lockstep runs over combinations of its values, as one table.
void register_sweep_command(CLI::App& app, CommandContext& context);
// `legbench serve`, `submit`, `status` (serve_command.cpp, submit_command.cpp, status_command.cpp): the
// bench as a service, its CI client, and its state (bench/service/).
void register_serve_command(CLI::App& app, CommandContext& context);
void register_submit_command(CLI::App& app, CommandContext& context);
void register_status_command(CLI::App& app, CommandContext& context);
// `legbench arm` (arm_command.cpp): an operator on the bench host arms a requested run.
void register_arm_command(CLI::App& app, CommandContext& context);
// `legbench security init` (security_command.cpp): a lab's DDS Security files (docs/security.md).
void register_security_command(CLI::App& app, CommandContext& context);

}  // namespace legbench::commands
