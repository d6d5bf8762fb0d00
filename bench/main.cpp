// legbench: the command-line entry point. Parses the top-level options, sets up logging and
// dispatches to one subcommand (bench/commands/*_command.cpp).

#include <cstdio>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <legbench/bench/commands/command.h>
#include <legbench/bench/config/config_error.h>

namespace {

void set_up_logging(const std::string& level_name) {
  auto logger = spdlog::stderr_color_mt("legbench");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  spdlog::set_level(spdlog::level::from_str(level_name));
}

}  // namespace

int main(int argc, char** argv) {
  using namespace legbench::commands;
  CLI::App app{"legbench: a hardware-in-the-loop test bench for a powered above-knee prosthesis.\n"
               "Run `legbench COMMAND --help` for the manual of each command.",
               "legbench"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(LEGBENCH_VERSION));
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "Logging to stderr: trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}))
      ->capture_default_str();
  app.parse_complete_callback([&] { set_up_logging(log_level); });

  CommandContext context;
  register_plant_command(app, context);
  register_bus_command(app, context);
  register_emulate_command(app, context);
  register_run_command(app, context);
  register_bench_command(app, context);
  register_record_command(app, context);
  register_check_command(app, context);
  register_dashboard_command(app, context);
  register_report_command(app, context);
  register_sweep_command(app, context);
  register_serve_command(app, context);
  register_submit_command(app, context);
  register_status_command(app, context);
  register_arm_command(app, context);
  register_security_command(app, context);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int rc = app.exit(error);
    // CLI11 returns 0 for --help/--version; every real usage error is exit 2.
    return rc == 0 ? kExitOk : kExitBadInput;
  } catch (const legbench::config::ConfigError& error) {
    std::fprintf(stderr, "%s\n", error.what());
    return kExitBadInput;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "legbench: %s\n", error.what());
    return kExitBadInput;
  }
  return context.exit_code;
}
