#pragma once
// RunSpec: one run as asked for — by `legbench run` from its command line, or by `legbench serve` from a
// RunRequest. The scenario and the leg overrides come as text (read once from their files, or as the
// request carried them), so that what is parsed is what the run folder keeps.

#include <optional>
#include <string>
#include <vector>

#include <legbench/bench/config/bench_config.h>
#include <legbench/bench/telemetry/security_identity.h>

namespace legbench::engine {

struct RunSpec {
  std::string scenario_text;
  std::string scenario_source;      // the file's name, as errors and the summary name it
  config::BenchConfig bench;        // loaded and with --bus applied; bench.bench names the rig
  bool lockstep = false;
  int cycles = 0;                   // gait cycles; 0: the scenario's
  std::string out = "runs";         // the run folder is made under it
  int domain = 0;
  bool dds = true;                  // publish telemetry
  bool progress = true;             // progress lines on stderr (a terminal or plain lines)
  std::vector<std::string> faults;  // --fault specs for the embedded emulator
  std::string plant_text;           // a `parameters:` override of the emulated leg; empty: none
  std::string plant_source;         // its file's name
  std::string run_id_prefix;        // empty: the scenario's name
  std::optional<telemetry::SecurityIdentity> security;  // the telemetry participant's (role service)
};

}  // namespace legbench::engine
