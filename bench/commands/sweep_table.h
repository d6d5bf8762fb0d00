#pragma once
// `legbench sweep`'s results: one row per combination, read from the run folder its `legbench run`
// left (summary.json), and written as sweep.csv (for a spreadsheet or a script) and sweep.md (for a
// reader: failures in bold). The same reading serves the sweep and `--collect`, so that both write
// the same files from the same folders.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace legbench::commands {

struct SweepCheck {
  std::string name;                 // e.g. motor_duty_knee
  std::optional<double> measured;   // none: not judged
  std::string state;                // passed, failed, not_judged
  std::string unit;
};

struct SweepRow {
  std::vector<std::string> values;  // one per key
  std::string folder;               // the combination's folder (DIR/<folder>)
  std::string verdict;              // PASS, FAIL, STOPPED, ERROR
  std::optional<int> exit_code;     // the run's; none when no run is known to have ended
  std::string run_folder;           // the run folder under it, relative to DIR; empty: none
  std::vector<SweepCheck> checks;
  std::string note;                 // why a run is STOPPED or an ERROR
};

// The file a sweep keeps the exit code of each run in, in the combination's folder.
inline constexpr const char* kExitCodeFile = "exit_code";

// The row of one combination folder: the run folder in it (the newest, should there be several), its
// summary.json, and the exit code (`exit_code` given, or the file, or what the summary says: 0 passed,
// 3 safe stop, 1 failed).
SweepRow read_sweep_row(const std::filesystem::path& sweep_dir, const std::string& folder,
                        std::vector<std::string> values, std::optional<int> exit_code);

// The columns: the keys as given, verdict, exit_code, then each check's measured value in the order
// they first appear; a check not judged (or not run) is an empty cell.
std::string sweep_csv(const std::vector<std::string>& keys, const std::vector<SweepRow>& rows);
std::string sweep_markdown(const std::string& title, const std::vector<std::string>& keys,
                           const std::vector<SweepRow>& rows, const std::string& notes);

// The names of every check in the rows, in the order they first appear.
std::vector<std::string> sweep_check_names(const std::vector<SweepRow>& rows);

}  // namespace legbench::commands
