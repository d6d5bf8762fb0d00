#pragma once
// Which of the quantities a drive may lack each joint's drive measures — the motor current and the
// motor temperature — and how a run says it: the lines of summary.json `features_off`, each also a
// "profile" warning in events.log (so in a DDS recording too). The daemon writes the lines
// (bench_loop.cpp); `legbench check` reads them back, so that it leaves out the same current_<joint>
// and drive_temperature_<joint> checks the run did (RunStatistics::current_measured,
// temperature_measured in acceptance.h).
//
// A line names its joint first ("knee (node 1, profile cia402): ..."); it turns off
//   the current      "the motor current is not measured" (a profile without a current object)
//   the temperature  "the motor temperature is not read" (a profile without one), or the optional
//                    temperature object found missing ("optional object 3201h:02 ..." of drive_probe.h)
// Any other line changes nothing.

#include <array>
#include <string>
#include <string_view>

#include <legbench/bench/config/bench_config.h>
#include <legbench/plant/leg_parameters.h>

namespace legbench::bench {

struct MeasuredQuantities {
  std::array<bool, plant::kJointCount> current{true, true, true};
  std::array<bool, plant::kJointCount> temperature{true, true, true};

  // What the joint's profile measures at all (a cia402 drive neither).
  void take_profile(int joint, config::DriveProfileKind profile);
  // Turns off what the line says is not measured; returns whether it said anything of the kind.
  bool take_feature_off_line(std::string_view line);
};

// The lines for a drive whose profile measures no current and no temperature (the run's features_off).
std::string current_not_measured_line(int joint, int node, config::DriveProfileKind profile);
std::string temperature_not_read_line(int joint, int node, config::DriveProfileKind profile);

}  // namespace legbench::bench
