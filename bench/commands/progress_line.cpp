#include <legbench/bench/commands/progress_line.h>

#include <unistd.h>

#include <cstdio>

namespace legbench::commands {

ProgressLine::ProgressLine(bool quiet) : quiet_(quiet), terminal_(::isatty(STDERR_FILENO) == 1) {}

ProgressLine::~ProgressLine() { finish(); }

void ProgressLine::update(const std::string& status) {
  if (quiet_) return;
  if (terminal_) {
    // "\033[K" clears what a longer previous status left to the right.
    std::fprintf(stderr, "\r%s\033[K", status.c_str());
    line_open_ = true;
  } else {
    const auto now = std::chrono::steady_clock::now();
    if (now < next_plain_line_) return;
    next_plain_line_ = now + kPlainLineInterval;
    std::fprintf(stderr, "%s\n", status.c_str());
  }
  std::fflush(stderr);
}

void ProgressLine::finish() {
  if (!line_open_) return;
  std::fprintf(stderr, "\n");
  std::fflush(stderr);
  line_open_ = false;
}

}  // namespace legbench::commands
