#pragma once
// Progress of a measurement that takes a while, on stderr (stdout is for the results): on a
// terminal one status line rewritten in place; elsewhere (a pipe, a CI log) a plain line at most
// every kPlainLineInterval, because a rewritten line would pile up there as one endless line of
// carriage returns; and nothing at all when quiet.

#include <chrono>
#include <string>

namespace legbench::commands {

class ProgressLine {
 public:
  static constexpr std::chrono::seconds kPlainLineInterval{5};

  explicit ProgressLine(bool quiet);
  ~ProgressLine();  // finish()
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  // The current status, e.g. "legbench  4.0/10.0 s  2000 samples  max 412 us". Cheap to call often:
  // not on a terminal, only the first call and one per interval print.
  void update(const std::string& status);
  // Ends the terminal's status line, so that what follows starts on a line of its own.
  void finish();

 private:
  bool quiet_;
  bool terminal_;
  bool line_open_ = false;  // a terminal status line is showing
  std::chrono::steady_clock::time_point next_plain_line_{};
};

}  // namespace legbench::commands
