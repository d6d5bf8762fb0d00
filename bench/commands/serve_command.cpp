// `legbench serve`: the bench as a service (bench/service/bench_service.h, docs/service.md).

#include <cstdio>
#include <memory>
#include <string>

#include <spdlog/spdlog.h>

#include <legbench/bench/commands/command.h>
#include <legbench/bench/commands/security_option.h>
#include <legbench/bench/commands/stop_signals.h>
#include <legbench/bench/config/bench_config.h>
#include <legbench/bench/config/config_error.h>
#include <legbench/bench/config/data_paths.h>
#include <legbench/bench/engine/bench_name.h>
#include <legbench/bench/service/arm_socket.h>
#include <legbench/bench/service/bench_service.h>
#include <legbench/bench/service/systemd_notify.h>

namespace legbench::commands {

namespace {

struct ServeOptions {
  std::string config;
  std::string bus;
  int domain = 0;
  std::string out = "runs";
  bool insecure = false;
  std::string idle_scenario;
  bool require_arm = false;
  std::string arm_socket;
  std::string arm_group;
  std::string security;
};

int serve(const ServeOptions& o) {
  StopSignals stop_signals;  // before any thread
  service::ServiceOptions options;
  options.bench = o.config.empty() ? config::default_bench_config() : config::load_bench_config(o.config);
  if (!o.bus.empty()) options.bench.bus = o.bus;
  if (options.bench.bench.empty()) options.bench.bench = engine::host_bench_name();
  const bool real_bus = options.bench.bus.rfind("socketcan:", 0) == 0;
  options.security = security_identity(o.security, "service");
  if (real_bus && !options.security && !o.insecure) {
    throw config::ConfigError("legbench serve: " + options.bench.bus +
                              " moves a real leg: without DDS Security (--security DIR) anyone on the domain could start a "
                              "run; give --insecure to serve it anyway (every BenchStatus then says so)");
  }
  options.insecure = real_bus && !options.security;
  options.domain = o.domain;
  options.out = o.out;
  if (options.bench.embedded()) {
    options.idle_scenario = o.idle_scenario.empty() ? config::data_path("scenarios/acceptance_gait.yaml").string() : o.idle_scenario;
    if (options.idle_scenario.empty()) {
      throw config::ConfigError("legbench serve: no shipped scenarios found for the embedded bench's idle pose; "
                                "give --idle-scenario FILE");
    }
  }
  // A real bench moves a real leg: each requested run waits for an operator on the bench host.
  options.require_arm = real_bus || o.require_arm;
  options.arm_socket = o.arm_socket.empty() ? service::default_arm_socket() : o.arm_socket;
  options.arm_group = o.arm_group;
  options.notify = [](std::string_view message) { service::systemd_notify(message); };
  options.watchdog_interval = service::systemd_watchdog_interval();
  spdlog::info("serving bench {} on {} (DDS domain {}), runs under {}{}", options.bench.bench,
               options.bench.embedded() ? "the embedded emulator" : options.bench.bus, options.domain, options.out,
               options.insecure ? "; INSECURE: no DDS Security" : options.security ? "; DDS Security on" : "");
  return service::run_bench_service(options, stop_signals.fd());
}

}  // namespace

void register_serve_command(CLI::App& app, CommandContext& context) {
  auto options = std::make_shared<ServeOptions>();
  CLI::App* serve_app = app.add_subcommand(
      "serve", "Run the bench as a service: own the bus, watch the drives between runs (NMT pre-operational, never "
               "enabled), publish legbench/BenchStatus, and run the scenarios that `legbench submit` requests over DDS, "
               "one at a time, first come first served. With no --bus (and no bench file naming one) the service "
               "hosts the embedded emulator. SIGINT/SIGTERM: the running run ends in a safe stop, queued requests are "
               "refused, exit 0.");
  serve_app->add_option("--config", options->config, "Bench configuration (bus, node-ids, drive data, limits, real time)")
      ->type_name("BENCH.yaml");
  serve_app->add_option("--bus", options->bus, "Bus URL instead of the bench file's: socketcan:IFACE, virtual:PATH, or embedded")
      ->type_name("URL");
  serve_app->add_option("--domain", options->domain, "DDS domain of the requests, the status and the runs' telemetry")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  serve_app->add_option("--out", options->out, "Where the run folders are made (OUT/RUN/)")->capture_default_str()->type_name("DIR");
  serve_app->add_flag("--insecure", options->insecure,
                      "Serve a real bus (SocketCAN) without DDS Security: anyone on the domain may then start a run");
  serve_app->add_option("--idle-scenario", options->idle_scenario,
                        "Embedded emulator: the scenario whose start pose the emulated leg stands in between runs "
                        "(default: the shipped acceptance gait)")
      ->type_name("SCENARIO.yaml");
  add_security_option(serve_app, options->security, "service");
  serve_app->add_flag("--require-arm", options->require_arm,
                      "Every requested run waits until an operator arms it on this host (`legbench arm REQUEST_ID`); "
                      "always so on a real bus (socketcan:)");
  serve_app->add_option("--arm-socket", options->arm_socket,
                        "The arm socket (default /run/legbench/arm.sock as root, else /tmp/legbench-arm-UID.sock)")
      ->type_name("PATH");
  serve_app->add_option("--arm-group", options->arm_group, "The group whose members may arm a run (default: the service's own)")
      ->type_name("GROUP");
  serve_app->footer(
      "Examples:\n"
      "  legbench serve --domain 7 --out /tmp/runs\n"
      "      the embedded emulator as a service (CI); `legbench submit SCENARIO.yaml --domain 7` asks it for a run\n"
      "  systemctl start legbench-serve\n"
      "      the real bench under systemd (Type=notify: READY=1 once every drive is seen, WATCHDOG=1)\n"
      "Exit status: 0 stopped by a signal, 2 a configuration it cannot serve.");
  serve_app->callback([options, &context] { context.exit_code = serve(*options); });
}

}  // namespace legbench::commands
