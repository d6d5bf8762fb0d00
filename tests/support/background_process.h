#pragma once
// A command started from a test in a process of its own (through /bin/sh), its stdout and stderr into
// files of a capture folder, for tests where two real processes meet (a reader and the daemon). Waits
// are bounded only to keep a failing test from hanging; they are never what a test asserts.

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace legbench::test {

class BackgroundProcess {
 public:
  // `command` is a shell command line run in working_dir (empty: the test's); `name` names the capture
  // files NAME.out and NAME.err in capture_dir.
  BackgroundProcess(const std::string& command, const std::filesystem::path& capture_dir, const std::string& name,
                    const std::filesystem::path& working_dir = {});
  ~BackgroundProcess();  // kills it if it still runs
  BackgroundProcess(const BackgroundProcess&) = delete;
  BackgroundProcess& operator=(const BackgroundProcess&) = delete;

  bool started() const { return pid_ > 0; }
  // True once `text` appears on its stdout or stderr within `bound` (false at once when it has ended
  // without it).
  bool wait_for_output(const std::string& text, std::chrono::milliseconds bound);
  // SIGTERM (the shell execs the command, so it gets it itself).
  void terminate() const;
  // SIGKILL: the process dies at once, with no chance to clean up (a crash, `kill -9`).
  void kill() const;
  // Its exit code once it ended within `bound` (-1: killed by a signal); nullopt otherwise.
  std::optional<int> wait_for_exit(std::chrono::milliseconds bound);
  std::string out() const;
  std::string err() const;

 private:
  std::filesystem::path out_;
  std::filesystem::path err_;
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

// A DDS domain for a test that runs real processes: 201..232, from the pid and a counter, apart from the
// ranges other tests use (RunCommand 100..199, the telemetry tests 1..200).
std::uint32_t process_test_domain();

}  // namespace legbench::test
