#pragma once
// The state of one acceptance check: passed, failed, or not judged (the run measured nothing it could be
// judged on: no DDS writer to lose telemetry, a drive that never answered a temperature read). One enum
// from the verdict (bench/run/acceptance.h) to the wire (idl/legbench.idl CheckState) and every file, so
// that no mapping between them can drift. A not-judged check neither fails nor passes a run.
//
// Its name in JSON (summary.json, acceptance.json, the dashboard): "passed", "failed", "not_judged".

#include <cstdint>
#include <optional>
#include <string_view>

namespace legbench::telemetry {

enum class CheckState : std::uint8_t { passed, failed, not_judged };

constexpr CheckState check_state(bool passed) noexcept { return passed ? CheckState::passed : CheckState::failed; }

constexpr std::string_view json_name(CheckState state) noexcept {
  switch (state) {
    case CheckState::passed: return "passed";
    case CheckState::failed: return "failed";
    case CheckState::not_judged: return "not_judged";
  }
  return "failed";
}

constexpr std::optional<CheckState> check_state_named(std::string_view name) noexcept {
  for (CheckState s : {CheckState::passed, CheckState::failed, CheckState::not_judged}) {
    if (json_name(s) == name) return s;
  }
  return std::nullopt;
}

}  // namespace legbench::telemetry
