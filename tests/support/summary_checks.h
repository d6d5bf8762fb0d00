#pragma once
// The checks of a run's summary.json that failed: judged and not passed. A not-judged check
// (state "not_judged") measured nothing and is not among them.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace legbench::test {

inline std::vector<std::string> failed_checks(const nlohmann::json& summary) {
  std::vector<std::string> failed;
  for (const auto& c : summary["verdict"]["checks"]) {
    if (c.value("state", "") == "failed") failed.push_back(c["name"]);
  }
  return failed;
}

}  // namespace legbench::test
