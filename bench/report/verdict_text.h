#pragma once
// How a verdict and a check's state read in every output made for a person (the terminal, report.md,
// report.html, `legbench check`), so that they all say the same:
//   verdict   "PASS", "FAIL", or either with the not-judged count: "PASS (2 checks not judged)" — a run
//             is never shown as a bare PASS when some check measured nothing, nor as failed for it;
//   check     "ok", "FAILED", "not judged".
// The exit code stays the verdict's alone (0 pass, 1 fail).

#include <cstddef>
#include <string>

#include <legbench/bench/run/acceptance.h>

namespace legbench::bench {

std::string verdict_text(bool passed, std::size_t not_judged);
std::string verdict_text(const AcceptanceVerdict& verdict);
const char* check_state_text(CheckState state) noexcept;

}  // namespace legbench::bench
