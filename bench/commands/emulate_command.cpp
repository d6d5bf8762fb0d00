// `legbench emulate`: an emulated bench (bench/run/emulated_bench.h: the three prosthesis drives on the
// scenario's plant and the hip robot that follows the daemon's scenario clock, the same parts the daemon's
// embedded bench is made of) on a CAN bus: a virtual hub (its own, with --serve, or one that `legbench
// bus serve` runs) or SocketCAN. Node-ids, drive data and SYNC period are the bench file's (--config), as
// the daemon's. The leg stands in the home pose (all joints 0), where a daemon on any bus but the
// embedded one homes the drives, as on a real bench. It runs until SIGINT or SIGTERM and logs every NMT
// and CiA 402 state change, fault and injected fault.
//
// Stopping: SIGINT and SIGTERM are blocked before any thread starts and read from a signalfd in the main
// thread, which only waits for them (and notices a runner that ended because the bus went away); the
// emulator runs in the runner's thread (emulator_runner.h), the hub, with --serve, in its own.
//
// Exit codes (command.h): 0 stopped by a signal; 2 bad flags, scenario, fault spec or a bus that cannot be
// opened (nothing sent); 3 the bus went away while running.

#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <legbench/bench/commands/command.h>
#include <legbench/bench/commands/stop_signals.h>
#include <legbench/bench/config/bench_config.h>
#include <legbench/bench/config/scenario.h>
#include <legbench/bench/timing/realtime_setup.h>
#include <legbench/bench/run/emulated_bench.h>
#include <legbench/drivers/can/bus.h>
#include <legbench/drivers/can/bus_error.h>
#include <legbench/drivers/can/bus_url.h>
#include <legbench/drivers/can/file_descriptor.h>
#include <legbench/drivers/can/virtual_hub.h>
#include <legbench/drivers/canopen/emcy.h>
#include <legbench/drivers/canopen/nmt.h>
#include <legbench/drivers/cia402/state_machine.h>
#include <legbench/drivers/emulator/drive_emulator.h>
#include <legbench/drivers/emulator/emulator_runner.h>
#include <legbench/drivers/emulator/fault_spec.h>
#include <legbench/plant/leg_parameters.h>

namespace legbench::commands {

namespace {

using emulator::EmulatorEvent;

constexpr std::string_view kVirtualScheme = "virtual:";
constexpr int kWatchMs = 100;  // how often the main thread looks whether the runner ended by itself

struct EmulateOptions {
  std::string bus;
  std::string config;
  std::string nodes;
  std::string scenario;
  std::vector<std::string> faults;
  bool lockstep = false;
  bool serve = false;
};

class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// "knee=1,ankle_pf=2,ankle_ie=3" over the bench's node-ids; any subset, the rest keep the bench's. None
// may be the hip robot's: its scenario clock RPDO is 200h + its node-id, a drive's RPDO1 200h + the drive's.
std::array<int, plant::kJointCount> parse_nodes(const std::string& text, const config::BenchConfig& bench) {
  std::array<int, plant::kJointCount> nodes = bench.nodes;
  if (text.empty()) return nodes;
  std::string_view rest = text;
  while (!rest.empty()) {
    const std::size_t comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
    const std::size_t equals = item.find('=');
    if (equals == std::string_view::npos) {
      throw UsageError("--nodes: '" + std::string(item) + "' is not JOINT=ID (e.g. knee=1,ankle_pf=2,ankle_ie=3)");
    }
    const std::string_view joint = item.substr(0, equals);
    const std::string_view id = item.substr(equals + 1);
    int index = -1;
    for (int j = 0; j < plant::kJointCount; ++j) {
      if (joint == plant::kJointNames[static_cast<std::size_t>(j)]) index = j;
    }
    if (index < 0) throw UsageError("--nodes: unknown joint '" + std::string(joint) + "' (knee, ankle_pf, ankle_ie)");
    unsigned value = 0;
    const auto [end, error] = std::from_chars(id.data(), id.data() + id.size(), value);
    const auto node = canopen::NodeId::from(value);
    if (error != std::errc() || end != id.data() + id.size() || !node) {
      throw UsageError("--nodes: node-id '" + std::string(id) + "' for " + std::string(joint) + " is not 1..127");
    }
    nodes[static_cast<std::size_t>(index)] = static_cast<int>(node->value());
  }
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    for (std::size_t k = i + 1; k < nodes.size(); ++k) {
      if (nodes[i] == nodes[k]) {
        throw UsageError("--nodes: " + std::string(plant::kJointNames[i]) + " and " + plant::kJointNames[k] +
                         " both have node-id " + std::to_string(nodes[i]));
      }
    }
    if (nodes[i] == bench.hip_node) {
      throw UsageError("--nodes: node-id " + std::to_string(nodes[i]) + " for " + plant::kJointNames[i] +
                       " is the hip robot's (hip_node " + std::to_string(bench.hip_node) + ")");
    }
  }
  return nodes;
}

void log_event(const EmulatorEvent& event) {
  const std::string_view joint = plant::kJointNames[static_cast<std::size_t>(event.axis)];
  const unsigned node = event.node.value();
  const double t_s = std::chrono::duration<double>(event.at).count();
  if (event.source == EmulatorEvent::Source::injection) {
    spdlog::warn("t={:.3f} s {} (node {}): fault injected: {}", t_s, joint, node, emulator::to_string(event.injected));
    return;
  }
  const emulator::DriveEvent& e = event.drive;
  switch (e.kind) {
    case emulator::DriveEvent::Kind::boot_up:
      spdlog::info("t={:.3f} s {} (node {}): boot-up", t_s, joint, node);
      break;
    case emulator::DriveEvent::Kind::nmt_state:
      spdlog::info("t={:.3f} s {} (node {}): NMT {}", t_s, joint, node, canopen::to_string(e.nmt));
      break;
    case emulator::DriveEvent::Kind::cia402_state:
      spdlog::info("t={:.3f} s {} (node {}): CiA 402 {}", t_s, joint, node, cia402::to_string(e.state));
      break;
    case emulator::DriveEvent::Kind::fault:
      spdlog::warn("t={:.3f} s {} (node {}): FAULT, EMCY 0x{:04X} {}", t_s, joint, node, e.code,
                   canopen::emcy_code_name(e.code));
      break;
    case emulator::DriveEvent::Kind::fault_reset:
      spdlog::info("t={:.3f} s {} (node {}): fault reset, EMCY 0x0000", t_s, joint, node);
      break;
  }
}

int run_emulate(const EmulateOptions& options) {
  // The bench's node-ids, hip node, drive data and SYNC period, as the daemon reads them (ConfigError:
  // exit 2 in main); --nodes over them.
  config::BenchConfig bench = options.config.empty() ? config::default_bench_config() : config::load_bench_config(options.config);
  bench::EmulatedBenchOptions emulated;
  try {
    bench.nodes = parse_nodes(options.nodes, bench);
    for (const std::string& text : options.faults) emulated.faults.push_back(emulator::parse_fault_spec(text));
  } catch (const std::invalid_argument& error) {
    std::fprintf(stderr, "legbench emulate: %s\n", error.what());
    return kExitBadInput;
  }
  emulated.lockstep = options.lockstep;
  if (options.serve && !options.bus.starts_with(kVirtualScheme)) {
    std::fprintf(stderr, "legbench emulate: --serve hosts a virtual hub and needs a virtual:PATH bus, not '%s'\n",
                 options.bus.c_str());
    return kExitBadInput;
  }

  // The leg, its hip motion and ground: the scenario's, or the defaults (fixed socket, no ground).
  std::optional<config::Scenario> scenario;
  if (!options.scenario.empty()) scenario = config::load_scenario(options.scenario);  // ConfigError: exit 2 in main
  const plant::LegParameters leg = scenario ? scenario->parameters : plant::LegParameters{};
  // The home pose (all 0): a daemon on this bus homes the drives there, as on a real bench whose leg is
  // set to it before a run (docs/run.md, "Home pose"); the daemon then ramps the leg to the start pose.
  emulated.start_q = plant::JointVector::Zero();
  emulated.on_event = log_event;
  emulated.on_message = [](std::string_view text) { spdlog::info("{}", text); };

  StopSignals signals;  // before any thread
  // In real time the emulated drives stand for hardware: their memory locked as the daemon's is (the
  // embedded ones share it), so that no page fault delays a SYNC's answer.
  if (!options.lockstep && bench.realtime.lock_memory) {
    const timing::RealtimeReport realtime = timing::apply_realtime_setup(
        {.lock_memory = true, .fifo_priority = std::nullopt, .cpus = {}, .prefault_stack_kib = 0, .timer_slack_ns = std::nullopt});
    for (const std::string& warning : realtime.warnings()) spdlog::warn("{}", warning);
  }
  std::unique_ptr<can::VirtualHub> hub;
  std::unique_ptr<bench::EmulatedBench> drives;
  try {
    // The drives first: they check the fault specs against the nodes before anything touches a bus.
    drives = std::make_unique<bench::EmulatedBench>(scenario ? &*scenario : nullptr, leg, bench, std::move(emulated));
    if (options.serve) {
      can::VirtualHubOptions hub_options;
      hub_options.socket_path = options.bus.substr(kVirtualScheme.size());
      hub_options.pacing = !options.lockstep;  // lockstep: as fast as the master goes
      // As the embedded hub: in real time it stands for the bus's hardware, just below the loop's priority.
      if (!options.lockstep && bench.realtime.priority > 1) hub_options.realtime_priority = bench.realtime.priority - 1;
      hub = std::make_unique<can::VirtualHub>(hub_options);
      hub->start();
      if (hub->realtime_error() != 0) spdlog::warn("the CAN hub runs without real-time priority (errno {})", hub->realtime_error());
    }
    drives->start(options.bus);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "legbench emulate: %s\n", error.what());
    return kExitBadInput;
  }
  const emulator::EmulatorOptions& emulator_options = drives->emulator().options();
  spdlog::info("emulating knee, ankle_pf, ankle_ie as nodes {}, {}, {} on {}{} ({}); the hip robot on node {}",
               bench.nodes[0], bench.nodes[1], bench.nodes[2], options.bus, options.serve ? " (hub served here)" : "",
               options.lockstep ? "lockstep, virtual time" : "real time", bench.hip_node);
  spdlog::info("drive data {}; the leg stands in the home pose (all joints 0)", bench.drives_source);
  for (const emulator::FaultSpec& fault : emulator_options.faults) spdlog::info("fault planned: {}", fault.text);
  const emulator::EmulatorRunner& runner = *drives->runner();
  if (runner.listening()) spdlog::info("runtime faults: `emulator fault SPEC` on the hub's control socket");

  int exit_code = kExitOk;
  for (;;) {
    pollfd fd{signals.fd(), POLLIN, 0};
    const int ready = ::poll(&fd, 1, kWatchMs);
    if (ready > 0) {
      const int signal_number = signals.take();
      spdlog::info("stopping on {}", signal_number == SIGINT ? "SIGINT" : "SIGTERM");
      break;
    }
    if (!runner.running()) {
      spdlog::error("emulate: {}", runner.end_reason());
      exit_code = kExitSafeStop;
      break;
    }
  }
  drives->stop();
  spdlog::info("emulated {} SYNCs; {} frames received, {} sent, {} refused", drives->emulator().sync_count(),
               runner.frames_received(), runner.frames_sent(), runner.frames_refused());
  if (hub) hub->stop();
  return exit_code;
}

}  // namespace

void register_emulate_command(CLI::App& app, CommandContext& context) {
  auto options = std::make_shared<EmulateOptions>();
  CLI::App* emulate = app.add_subcommand(
      "emulate", "Emulate the three CiA 402 drives (knee, ankle_pf, ankle_ie) on a CAN bus, on the Simbody leg.");
  emulate->add_option("--bus", options->bus, "The bus: virtual:PATH or socketcan:IF")->required();
  emulate->add_option("--config", options->config,
                      "Bench configuration, as `legbench run --config` reads it: node-ids, hip_node, drive data, "
                      "SYNC period (default: the built-in bench's)")
      ->type_name("BENCH.yaml");
  emulate->add_option("--nodes", options->nodes,
                      "Node-ids, JOINT=ID,... over the bench's (default knee=1,ankle_pf=2,ankle_ie=3; not hip_node)");
  emulate->add_option("--scenario", options->scenario,
                      "A scenario file for the leg: its parameters, hip motion and ground (default: fixed hip)");
  emulate->add_option("--fault", options->faults,
                      "A fault to inject, JOINT_OR_NODE:KIND[@TIME_s] (repeatable); see below")
      ->allow_extra_args(false);
  emulate->add_flag("--lockstep", options->lockstep,
                    "Virtual time: SYNC count x SYNC period (60C2h); deterministic, paced by the master");
  emulate->add_flag("--serve", options->serve, "Host the virtual hub at PATH in this process (virtual: only)");
  emulate->footer(
      "Examples:\n"
      "  legbench emulate --bus virtual:/tmp/legbench.sock --serve --lockstep\n"
      "  legbench emulate --bus virtual:/tmp/legbench.sock --fault knee:following-error@1.5 --fault 2:silent@3\n"
      "  legbench emulate --bus socketcan:vcan0 --nodes knee=5,ankle_pf=6,ankle_ie=7 --scenario scenarios/seed_swing.yaml\n"
      "  legbench emulate --bus virtual:/tmp/x.sock --serve --lockstep --scenario scenarios/acceptance_gait.yaml\n"
      "      then: legbench run scenarios/acceptance_gait.yaml --bus virtual:/tmp/x.sock --lockstep\n"
      "\n"
      "The drives boot pre-operational with EPOS4-like factory PDOs, 1017h = 0 (no heartbeat) and 60C2h = 2 ms;\n"
      "the master configures them by SDO. In lockstep the emulator's clock is the SYNC count, so the master's\n"
      "SYNC paces everything (with --serve the hub then runs unpaced). The leg stands in the home pose (all\n"
      "joints 0), where the daemon homes them on this bus; the hip robot (hip_node, default 4) holds the\n"
      "scenario's pose at time 0 until the daemon's scenario clock moves it, as in the daemon's embedded bench.\n"
      "\n"
      "Faults, JOINT_OR_NODE:KIND[@TIME_s] (time since the first SYNC; without it, at once):\n"
      "  following-error   the joint is blocked by a brake until the drive's following-error check trips (8611h)\n"
      "  heartbeat-loss    the drive stops hearing the master's heartbeat: 1016h times out (8130h)\n"
      "  rpdo-timeout      the drive stops taking RPDOs: RPDO1's event timer 1400h:05 runs out (8250h)\n"
      "  over-current      the bridge sticks at full voltage while enabled: over-current trip (2310h)\n"
      "  over-temperature  the winding is heated past its limit; it cools, then a reset succeeds (4210h)\n"
      "  silent            the node leaves the bus: sends nothing, hears nothing\n"
      "  bus-off[=MS]      bus-off for MS ms (default 100), then EMCY 81FDh and Fault\n"
      "  plant-divergence  a non-finite torque into the plant at the joint: the plant diverges, every drive\n"
      "                    trips with a position sensor error (7320h)\n"
      "  host-stall[=MS]   the emulator's thread is not run for MS ms (default 20), as on a starved host: all\n"
      "                    drives answer late (a rehearsal of the host's timing, not a drive fault)\n"
      "At run time, on a virtual bus: send `emulator fault SPEC` to the hub's control socket PATH.ctl, e.g.\n"
      "  echo 'emulator fault ankle_ie:over-temperature' | socat - UNIX-CONNECT:/tmp/legbench.sock.ctl,type=5\n"
      "\n"
      "Runs until SIGINT/SIGTERM (exit 0). Exit 2: bad flags, scenario or fault spec, or a bus that cannot be\n"
      "opened; 3: the bus went away.");
  emulate->callback([options, &context] { context.exit_code = run_emulate(*options); });
}

}  // namespace legbench::commands
