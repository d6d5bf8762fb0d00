#pragma once
// RunEngine: one run of the bench from a RunSpec to its verdict — the daemon's wiring, shared by its two
// front ends, `legbench run` (one run, then exit) and `legbench serve` (runs on request). It loads and
// checks the scenario, hosts the embedded emulator when the bench has no bus of its own, opens the bus,
// streams telemetry, runs the loop through every phase (bench/run/bench_loop.h), and leaves the run
// folder: recording, model check, figures, report, verdict (docs/run.md).

#include <memory>
#include <string>
#include <vector>

#include <legbench/bench/config/scenario.h>
#include <legbench/bench/engine/run_control.h>
#include <legbench/bench/engine/run_result.h>
#include <legbench/bench/engine/run_spec.h>
#include <legbench/drivers/emulator/fault_spec.h>
#include <legbench/plant/leg_parameters.h>

namespace legbench::engine {

class RunEngine {
 public:
  // Everything that can refuse the run before the bus is opened is checked here: the scenario, the
  // options, whether the bench can bring the scenario up. config::ConfigError (exit 2) names the file,
  // line and key; nothing has moved.
  explicit RunEngine(RunSpec spec);

  const config::Scenario& scenario() const { return scenario_; }
  const RunSpec& spec() const { return spec_; }

  // Runs it (once). A bus or run folder that cannot be had is config::ConfigError; every other outcome,
  // a safe stop included, is in the result.
  RunResult run(RunControl& control);

 private:
  RunSpec spec_;
  config::Scenario scenario_;
  plant::LegParameters emulated_leg_;
  std::vector<emulator::FaultSpec> faults_;
  bool ran_ = false;
};

}  // namespace legbench::engine
