#pragma once
// The built `legbench` binary (LEGBENCH_CLI) as a child process of a test, running beside it — e.g.
// `legbench emulate --serve` as the bench another command runs against: stderr into a file, SIGTERM and
// its exit code at the end; killed and reaped however the test ends. A BackgroundProcess
// (background_process.h) with the arguments of a legbench command line.

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/support/background_process.h"

namespace legbench::test {

class LegbenchChild {
 public:
  // Starts `legbench ARGS...` with stderr into `stderr_path` (stdout beside it, .out); started() says
  // whether it could be.
  LegbenchChild(const std::vector<std::string>& args, const std::filesystem::path& stderr_path);

  bool started() const { return process_.started(); }
  // Waits until its stderr holds `text` (true), or it has ended or `patience` ran out (false). The
  // patience bounds a failing test; it is no timing.
  bool wait_for_stderr(const std::string& text, std::chrono::seconds patience = std::chrono::seconds(60));
  // SIGTERM, then its exit code (-1: ended by a signal, or not started).
  int terminate();
  std::string stderr_text() const { return process_.err(); }

 private:
  BackgroundProcess process_;
};

}  // namespace legbench::test
