#pragma once
// The phases of a run, in order; each is visible in the logs, the progress line, the RunStatus topic
// and the recording.

#include <cstdint>
#include <string_view>

namespace legbench::bench {

// load: the hip robot puts the lifted leg into the scenario's state at t = 0 (bench/run/bring_up.h).
enum class RunPhase : std::uint8_t { connect, configure, home, enable, ramp, load, gait, rest, disable, report };

constexpr std::string_view to_string(RunPhase phase) {
  switch (phase) {
    case RunPhase::connect: return "connect";
    case RunPhase::configure: return "configure";
    case RunPhase::home: return "home";
    case RunPhase::enable: return "enable";
    case RunPhase::ramp: return "ramp";
    case RunPhase::load: return "load";
    case RunPhase::gait: return "gait";
    case RunPhase::rest: return "rest";
    case RunPhase::disable: return "disable";
    case RunPhase::report: return "report";
  }
  return "unknown";
}

// The cycles a run spent in one phase.
struct PhaseSpan {
  RunPhase phase = RunPhase::connect;
  std::uint64_t first_cycle = 0;
  std::uint64_t last_cycle = 0;
};

}  // namespace legbench::bench
