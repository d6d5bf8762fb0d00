#include <legbench/bench/report/check_state_json.h>

namespace legbench::bench {

using telemetry::CheckState;

bool has_check_state(const nlohmann::json& check) {
  return check.is_object() && check.contains("state") && check["state"].is_string();
}

CheckState check_state_in_json(const nlohmann::json& check) {
  if (has_check_state(check)) {
    return telemetry::check_state_named(check["state"].get<std::string>()).value_or(CheckState::failed);
  }
  if (check.is_object() && check.contains("passed") && check["passed"].is_boolean()) {
    return telemetry::check_state(check["passed"].get<bool>());
  }
  return CheckState::failed;
}

std::size_t not_judged_in_json(const nlohmann::json& checks) {
  std::size_t n = 0;
  if (!checks.is_array()) return 0;
  for (const nlohmann::json& c : checks) n += check_state_in_json(c) == CheckState::not_judged ? 1 : 0;
  return n;
}

}  // namespace legbench::bench
