#pragma once
// RunResult: how one run ended — the exit code `legbench run` gives it, and where its record is.

#include <filesystem>
#include <string>

#include <legbench/bench/run/acceptance.h>

namespace legbench::engine {

struct RunResult {
  int exit_code = 0;                 // commands/command.h: 0 pass, 1 failed a check, 2 refused, 3 safe stop
  std::string run_id;
  std::filesystem::path run_dir;     // empty when the bench refused the run before enable (no folder kept)
  bench::AcceptanceVerdict verdict;
  std::string verdict_text;          // PASS, FAIL, ...
  std::string summary_text;          // the table `legbench run` prints at the end
  std::string stop_reason;           // empty when the run was not stopped
  std::string error;                 // refused: why (exit 2)
};

}  // namespace legbench::engine
