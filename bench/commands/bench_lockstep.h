#pragma once
// `legbench bench lockstep`: how fast the whole daemon runs a scenario on virtual time. Runs the real
// `legbench run SCENARIO --lockstep --quiet` as a child process (this very executable), so that the
// figures are the daemon's as CI runs it — start-up, bring-up, every phase, the recording, the figures
// and the report — with DDS on and a reader of this process matched to its writers (as a dashboard
// would be), and reads the loop's figures back from the run folder's report. One table (stdout), two
// rows: the loop alone (the report's wall_s) and the whole command, process start to exit; columns bus
// time, wall time, speed (x real time), CPU time (the whole command's: user + system, its gnuplots
// included), cycles, and the loop's per-cycle compute time p50/p99/p99.9/max.

#include <string>

namespace legbench::commands {

struct LockstepBenchOptions {
  std::string scenario = "scenarios/acceptance_gait.yaml";  // relative to the current directory
  int cycles = 0;  // gait cycles; 0: the scenario's
  bool dds = true;  // false: the daemon with --no-dds, and no reader
  int domain = 0;   // the daemon's DDS domain (--domain), where the reader listens
};

// Runs and prints; the exit code (command.h): 0 when the run ended (passed or not: the verdict is
// printed), 2 for a scenario the daemon refused, 3 for a safe stop, a signal or no report.
int run_lockstep_bench(const LockstepBenchOptions& options);

}  // namespace legbench::commands
