#include <legbench/bench/report/verdict_text.h>

namespace legbench::bench {

std::string verdict_text(bool passed, std::size_t not_judged) {
  std::string text = passed ? "PASS" : "FAIL";
  if (not_judged > 0) {
    text += " (" + std::to_string(not_judged) + (not_judged == 1 ? " check" : " checks") + " not judged)";
  }
  return text;
}

std::string verdict_text(const AcceptanceVerdict& verdict) { return verdict_text(verdict.passed, verdict.not_judged()); }

const char* check_state_text(CheckState state) noexcept {
  switch (state) {
    case CheckState::passed: return "ok";
    case CheckState::failed: return "FAILED";
    case CheckState::not_judged: return "not judged";
  }
  return "FAILED";
}

}  // namespace legbench::bench
