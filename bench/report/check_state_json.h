#pragma once
// A check's state as any version of summary.json or acceptance.json holds it: "state" ("passed",
// "failed", "not_judged"), or, in a file from before the not-judged state, its boolean "passed". An
// unknown state or neither field reads as failed: a file no reader understands is never a pass.

#include <cstddef>

#include <nlohmann/json.hpp>

#include <legbench/bench/telemetry/check_state.h>

namespace legbench::bench {

telemetry::CheckState check_state_in_json(const nlohmann::json& check);

// Whether the check has a "state" (a file written since the not-judged state).
bool has_check_state(const nlohmann::json& check);

// The checks of `checks` (a JSON array; anything else: none) whose state is not_judged.
std::size_t not_judged_in_json(const nlohmann::json& checks);

}  // namespace legbench::bench
