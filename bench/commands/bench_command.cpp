// `legbench bench latency|lockstep`: benchmarks of the bench itself, printed as tables.
//   latency   the wake-up latency of the loop's real-time clock on this machine, beside cyclictest's
//             (bench_latency.h);
//   lockstep  how fast the daemon runs a scenario on virtual time (bench_lockstep.h).
// The microbenchmarks of single functions are Google Benchmark's (tests/benchmarks/); these measure
// what only the whole command or the whole machine shows.

#include <memory>
#include <string>

#include <legbench/bench/commands/bench_latency.h>
#include <legbench/bench/commands/bench_lockstep.h>
#include <legbench/bench/commands/command.h>
#include <legbench/bench/config/bench_config.h>

namespace legbench::commands {

namespace {

constexpr double kMinDuration_s = 0.1;
constexpr double kMaxDuration_s = 86400.0;
constexpr int kMinPeriod_us = 100;
constexpr int kMaxPeriod_us = 1'000'000;
constexpr int kMicrosecondsPerMillisecond = 1000;

void register_latency(CLI::App& bench, CommandContext& context) {
  auto options = std::make_shared<LatencyBenchOptions>();
  // The defaults are the bench's own: its SYNC period and the loop's SCHED_FIFO priority.
  const config::BenchConfig bench_defaults;
  options->period_us = bench_defaults.sync_period_ms * kMicrosecondsPerMillisecond;
  options->priority = bench_defaults.realtime.priority;
  CLI::App* latency = bench.add_subcommand(
      "latency",
      "Measure the wake-up latency of the bench loop's real-time clock (SCHED_FIFO, mlockall, absolute deadlines "
      "on CLOCK_MONOTONIC, as the daemon runs it), then cyclictest's for the same settings when rt-tests is "
      "installed, and print both in one table.");
  latency->add_option("--duration", options->duration_s, "How long each of the two measurements runs, in seconds")
      ->check(CLI::Range(kMinDuration_s, kMaxDuration_s))
      ->capture_default_str()
      ->type_name("S");
  latency->add_option("--period-us", options->period_us,
                      "The period of the wake-ups, in microseconds (default: the bench's SYNC period)")
      ->check(CLI::Range(kMinPeriod_us, kMaxPeriod_us))
      ->capture_default_str()
      ->type_name("N");
  latency->add_option("--priority", options->priority,
                      "SCHED_FIFO priority of the measuring thread (and cyclictest's), 1..99 (default: the loop's). "
                      "Without root or LimitRTPRIO it is refused with one warning and legbench measures as "
                      "SCHED_OTHER; cyclictest then refuses to run and the table says so")
      ->check(CLI::Range(1, 99))
      ->capture_default_str()
      ->type_name("P");
  latency->add_option("--cpu", options->cpu, "Pin the measuring thread (and cyclictest's, -a) to this CPU; default none")
      ->check(CLI::Range(0, 1023))
      ->type_name("N");
  latency->add_flag("--quiet", options->quiet, "No progress on stderr (the table still goes to stdout)");
  latency->footer(
      "Examples:\n"
      "  legbench bench latency\n"
      "      10 s of wake-ups at the SYNC period (2000 us) at SCHED_FIFO 80, then 10 s of cyclictest\n"
      "  sudo legbench bench latency --duration 60 --period-us 1000 --cpu 1\n"
      "      a minute at 1 kHz on CPU 1 (e.g. the one isolcpus=1 keeps free)\n"
      "  legbench bench latency --duration 1 --quiet | grep '^legbench '\n"
      "      a quick look, only the legbench row\n"
      "\n"
      "Printed (stdout): the machine (kernel, nproc, CPU model, load average at start), what the real-time\n"
      "set-up achieved, the cyclictest command line, and one table with a row per source, e.g. 30 s on a\n"
      "loaded 2-core VM without a PREEMPT_RT kernel:\n"
      "  source      p50 (us)  p99 (us)  p99.9 (us)  max (us)  samples\n"
      "  legbench        57.6     485.4      3555.3    6953.5    14988\n"
      "  cyclictest      53.2     397.3      2506.8    4676.0    15000\n"
      "Latency is how late each wake-up came after its deadline. The two run one after the other, never at\n"
      "once. cyclictest: `cyclictest -m -p P -i N -l CYCLES -q -h LIMIT` (rt-tests; `apt-get install\n"
      "rt-tests`); without it the table has the legbench row and a line saying so. Progress goes to stderr:\n"
      "a status line on a terminal, a plain line every 5 s elsewhere, nothing with --quiet.\n"
      "Exit status: 0 measured, 2 bad options, 3 stopped by SIGINT/SIGTERM (no table).");
  latency->callback([options, &context] { context.exit_code = run_latency_bench(*options); });
}

void register_lockstep(CLI::App& bench, CommandContext& context) {
  auto options = std::make_shared<LockstepBenchOptions>();
  CLI::App* lockstep = bench.add_subcommand(
      "lockstep",
      "Run the daemon on a scenario in lockstep (virtual time, as fast as the CPU allows, as CI runs it) as a "
      "child process and print its speed and per-cycle compute time from the run's report.");
  lockstep->add_option("scenario", options->scenario, "Scenario file (YAML), relative to the current directory")
      ->capture_default_str()
      ->type_name("SCENARIO.yaml");
  lockstep->add_option("--cycles", options->cycles, "Gait cycles to run instead of the scenario's")
      ->check(CLI::Range(1, 100000))
      ->type_name("N");
  lockstep->add_option("--domain", options->domain, "DDS domain of the daemon's telemetry, where the reader listens")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  lockstep->add_flag("--no-dds{false}", options->dds, "Run the daemon with --no-dds, and no reader");
  lockstep->footer(
      "Examples:\n"
      "  legbench bench lockstep\n"
      "      scenarios/acceptance_gait.yaml (run from the repository root)\n"
      "  legbench bench lockstep scenarios/acceptance_gait.yaml --cycles 5\n"
      "      five gait cycles: a longer run, steadier figures\n"
      "  legbench bench lockstep --no-dds\n"
      "      the daemon without telemetry, as `legbench sweep` runs it\n"
      "\n"
      "Runs `legbench run SCENARIO --lockstep --quiet --domain D --out TMPDIR` (this executable; with\n"
      "--no-dds instead of --domain D) while a DDS reader of this process listens on domain D, as a\n"
      "dashboard would; reads the run folder's report (summary.json) and removes TMPDIR. Printed (stdout):\n"
      "the machine, the verdict, and one table of two rows, the loop alone (the report's wall_s) and the\n"
      "whole command (process start to exit, every file of the run folder written): bus time (cycles x\n"
      "SYNC period), wall time, speed = bus time / wall time (x real time), the whole command's CPU time\n"
      "(user + system, its gnuplots included), cycles, and the compute time of a cycle, p50/p99/p99.9/max\n"
      "in us; then how many writers the reader matched and how many JointStates of the run it received.\n"
      "Exit status: 0 the run ended (pass or fail: the verdict is printed), 2 the daemon refused the scenario\n"
      "or the options, 3 a safe stop, no report, or stopped by SIGINT/SIGTERM.");
  lockstep->callback([options, &context] { context.exit_code = run_lockstep_bench(*options); });
}

}  // namespace

void register_bench_command(CLI::App& app, CommandContext& context) {
  CLI::App* bench = app.add_subcommand(
      "bench", "Benchmarks of the bench itself, as tables: the real-time clock's wake-up latency on this machine "
               "(beside cyclictest), and the daemon's speed in lockstep.");
  bench->require_subcommand(1);
  bench->footer(
      "Examples:\n"
      "  legbench bench latency --duration 30\n"
      "  legbench bench lockstep scenarios/acceptance_gait.yaml\n"
      "\n"
      "Run `legbench bench COMMAND --help` for each command's manual. Google Benchmark's microbenchmarks\n"
      "(dynamics, CAN, the master, telemetry, DDS latency) are build/tests/legbench_benchmarks.");
  register_latency(*bench, context);
  register_lockstep(*bench, context);
}

}  // namespace legbench::commands
