#pragma once
// `legbench bench lockstep`: how fast the whole daemon runs a scenario on virtual time. Runs the real
// `legbench run SCENARIO --lockstep --no-dds --quiet` as a child process (this very executable), so
// that the figures are the daemon's as CI runs it — start-up, bring-up, every phase, the recording
// and the report — and reads them back from the run folder's report. One table (stdout): bus time,
// wall time, speed (x real time), cycles, and the per-cycle compute time p50/p99/p99.9/max.

#include <string>

namespace legbench::commands {

struct LockstepBenchOptions {
  std::string scenario = "scenarios/acceptance_gait.yaml";  // relative to the current directory
  int cycles = 0;  // gait cycles; 0: the scenario's
};

// Runs and prints; the exit code (command.h): 0 when the run ended (passed or not: the verdict is
// printed), 2 for a scenario the daemon refused, 3 for a safe stop, a signal or no report.
int run_lockstep_bench(const LockstepBenchOptions& options);

}  // namespace legbench::commands
