#pragma once
// The built `legbench` binary (LEGBENCH_CLI) as a child process of a test, running beside it — e.g.
// `legbench emulate --serve` as the bench another command runs against: stderr into a file, SIGTERM and
// its exit code at the end; killed and reaped however the test ends.

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace legbench::test {

class LegbenchChild {
 public:
  // Starts `legbench ARGS...` with stderr into `stderr_path` (stdout to /dev/null); started() says
  // whether it could be.
  LegbenchChild(const std::vector<std::string>& args, std::filesystem::path stderr_path);
  ~LegbenchChild();  // SIGKILL and reap, if it still runs
  LegbenchChild(const LegbenchChild&) = delete;
  LegbenchChild& operator=(const LegbenchChild&) = delete;

  bool started() const { return pid_ > 0; }
  // Waits until its stderr holds `text` (true), or it has ended or `patience` ran out (false). The
  // patience bounds a failing test; it is no timing.
  bool wait_for_stderr(const std::string& text, std::chrono::seconds patience = std::chrono::seconds(60));
  // SIGTERM, then its exit code (-1: ended by a signal, or not started).
  int terminate();
  std::string stderr_text() const;

 private:
  pid_t pid_ = -1;
  std::filesystem::path stderr_path_;
};

}  // namespace legbench::test
