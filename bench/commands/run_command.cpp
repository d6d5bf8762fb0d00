// `legbench run SCENARIO.yaml`: the bench daemon for one run. Reads the scenario and the bench
// configuration, and hands them to the run engine (bench/engine/run_engine.h), which `legbench serve`
// shares; Ctrl-C / SIGTERM become a safe stop.

#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>

#include <legbench/bench/commands/command.h>
#include <legbench/bench/commands/security_option.h>
#include <legbench/bench/commands/stop_signals.h>
#include <legbench/bench/config/bench_config.h>
#include <legbench/bench/config/yaml_location.h>
#include <legbench/bench/engine/bench_name.h>
#include <legbench/bench/engine/run_engine.h>

namespace legbench::commands {

namespace {

struct RunOptions {
  std::string scenario;
  std::string config;
  std::string bus;
  bool lockstep = false;
  int cycles = 0;  // 0: the scenario's
  std::string out = "runs";
  int domain = 0;
  bool quiet = false;
  bool no_dds = false;
  std::vector<std::string> faults;
  std::string plant;  // leg overrides for the embedded emulator
  std::string security;  // --security DIR: the telemetry participant is the lab's service
};

// SIGINT / SIGTERM (StopSignals, made before the first thread) become a stop request for the run,
// taken by a thread of their own.
class SignalWatcher {
 public:
  SignalWatcher(StopSignals& signals, engine::RunControl& control) {
    thread_ = std::thread([this, &signals, &control] {
      while (!done_.load()) {
        pollfd fd{signals.fd(), POLLIN, 0};
        if (::poll(&fd, 1, 100) > 0 && signals.take() != 0) control.request_stop();
      }
    });
  }
  ~SignalWatcher() {
    done_.store(true);
    thread_.join();
  }

 private:
  std::atomic<bool> done_{false};
  std::thread thread_;
};

int run_daemon(const RunOptions& options) {
  StopSignals stop_signals;  // before any thread
  engine::RunSpec spec;
  // Read once: the text that is parsed is the text RunInfo carries and the run folder keeps.
  spec.scenario_text = config::read_config_file(options.scenario, options.scenario);
  spec.scenario_source = options.scenario;
  spec.bench = options.config.empty() ? config::default_bench_config() : config::load_bench_config(options.config);
  if (!options.bus.empty()) spec.bench.bus = options.bus;
  if (spec.bench.bench.empty()) spec.bench.bench = engine::host_bench_name();
  spec.lockstep = options.lockstep;
  spec.cycles = options.cycles;
  spec.out = options.out;
  spec.domain = options.domain;
  spec.dds = !options.no_dds;
  spec.progress = !options.quiet;
  spec.faults = options.faults;
  spec.security = security_identity(options.security, "service");
  if (!options.plant.empty()) {
    spec.plant_text = config::read_config_file(options.plant, options.plant);
    spec.plant_source = options.plant;
  }
  engine::RunEngine engine(std::move(spec));
  engine::RunControl control;
  engine::RunResult result;
  {
    SignalWatcher signals(stop_signals, control);
    result = engine.run(control);
  }
  if (!result.error.empty()) std::fprintf(stderr, "legbench run: %s\n", result.error.c_str());
  if (!options.quiet) std::fprintf(stdout, "%s", result.summary_text.c_str());
  return result.exit_code;
}

}  // namespace

void register_run_command(CLI::App& app, CommandContext& context) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand(
      "run", "Run a scenario on the bench: bring the drives up, ramp to the start pose, run the gait, stop, and judge "
             "the run against the scenario's acceptance limits. With no --bus (and no bench file naming one) the "
             "daemon hosts a virtual CAN bus and three emulated drives itself.");
  run->add_option("scenario", options->scenario, "Scenario file (YAML), e.g. scenarios/acceptance_gait.yaml")
      ->required()
      ->type_name("SCENARIO.yaml");
  run->add_option("--config", options->config, "Bench configuration (bus, node-ids, drive data, limits, real time); "
                                                "schema in bench/config/bench_config.h")
      ->type_name("BENCH.yaml");
  run->add_option("--bus", options->bus, "Bus URL instead of the bench file's: socketcan:IFACE, virtual:PATH, or embedded")
      ->type_name("URL");
  run->add_flag("--lockstep", options->lockstep,
                "Virtual time: each SYNC answered by every drive before the next, as fast as the CPU allows, "
                "deterministic (emulated drives only)");
  run->add_option("--cycles", options->cycles, "Gait cycles to run instead of the scenario's")
      ->check(CLI::Range(1, 100000))
      ->type_name("N");
  run->add_option("--out", options->out, "Where the run folder is made (OUT/RUN_ID/)")->capture_default_str()->type_name("DIR");
  run->add_option("--domain", options->domain, "DDS domain of the telemetry")->check(CLI::Range(0, 232))->capture_default_str();
  run->add_flag("--quiet", options->quiet, "No progress and no summary on the terminal (the logs and the report stay)");
  run->add_flag("--no-dds", options->no_dds, "Publish no telemetry");
  add_security_option(run, options->security, "service");
  run->add_option("--fault", options->faults,
                  "Inject a fault into the embedded emulator (repeatable), as `legbench emulate --fault`: "
                  "JOINT_OR_NODE:KIND[@TIME_s], e.g. knee:following-error@2.5")
      ->type_name("SPEC");
  run->add_option("--plant", options->plant,
                  "Embedded emulator only: a YAML file whose `parameters:` map (keys as in a scenario's) changes the "
                  "emulated leg, while the daemon keeps the scenario's model (rehearses a failing model check), "
                  "e.g. `parameters: {masses_kg: [2.26, 1.34, 1.34]}`")
      ->type_name("LEG.yaml");
  run->footer(
      "Examples:\n"
      "  legbench run scenarios/acceptance_gait.yaml\n"
      "      the embedded emulator in real time; progress on the terminal, the verdict at the end\n"
      "  legbench run scenarios/acceptance_gait.yaml --lockstep --cycles 2 --out /tmp/runs\n"
      "      two gait cycles on virtual time, as fast as the CPU allows (CI)\n"
      "  legbench run scenarios/acceptance_gait.yaml --lockstep --fault knee:following-error@3\n"
      "      rehearse a fault: the supervisor stops the leg safely and the report says why\n"
      "  sudo legbench run /etc/legbench/acceptance_gait.yaml --config /etc/legbench/bench.yaml\n"
      "      the real bench (bus and node-ids from the bench file; SCHED_FIFO needs root or LimitRTPRIO)\n"
      "\n"
      "Phases: connect, configure, home, enable, ramp, gait, rest, disable, report. Each joint's drive runs\n"
      "csp, or the mode the scenario's control block picks (csv, cst: the daemon then closes the position\n"
      "loop; docs/scenarios.md, Control modes). The run folder holds\n"
      "scenario.yaml, samples.csv, events.log, bus.log (candump), model_check.csv, the figures (PNG),\n"
      "summary.json, report.md and report.html (self-contained); by default under runs/<UTC time>-<scenario>/.\n"
      "Exit status: 0 pass, 1 the run completed but failed a check, 2 bad input or a configuration the bench\n"
      "refused (bus load, identity, a drive that does not come up), 3 safe stop (the report says why).");
  run->callback([options, &context] { context.exit_code = run_daemon(*options); });
}

}  // namespace legbench::commands
