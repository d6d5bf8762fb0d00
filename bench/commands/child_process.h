#pragma once
// Running another program from a command (`legbench bench` runs cyclictest and the daemon itself):
// found on PATH as a shell would, its stdout and stderr into files, and waited for while SIGINT and
// SIGTERM (StopSignals) still reach this process: a signal is passed on to the child, whose own
// shutdown is what ends the wait, so a Ctrl-C never leaves a child running or its files behind.

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <legbench/bench/commands/stop_signals.h>

namespace legbench::commands {

// The first executable `program` in the directories of PATH; empty when there is none.
std::filesystem::path find_on_path(const std::string& program);

// "SIGINT", "SIGTERM", ... ("signal N" for one without a name).
std::string signal_name(int signal);

struct ChildExit {
  int exit_code = -1;   // the exit status; -1 when a signal ended the child
  int end_signal = 0;   // the signal that ended the child, 0 when it exited
  int stop_signal = 0;  // a SIGINT/SIGTERM that reached this process during the wait (passed on)
  double wall_s = 0;    // from the start to the end of the child
  double cpu_s = 0;     // the child's user + system time, and that of its children it waited for
};

class ChildProcess {
 public:
  // Starts argv[0] (a path, or a bare name looked up on PATH) with `argv`; stdin from /dev/null,
  // stdout and stderr into the two files (created or truncated). SIGINT and SIGTERM are unblocked
  // and at their default in the child: StopSignals blocks them here, and a child inherits the mask.
  // std::runtime_error when the program cannot be started.
  ChildProcess(const std::vector<std::string>& argv, const std::filesystem::path& stdout_path,
               const std::filesystem::path& stderr_path);
  // A child still running is sent SIGTERM (SIGKILL if it has not ended 5 s later) and reaped.
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Waits until the child ends, calling on_tick(seconds since the start) about every `tick`. A
  // SIGINT or SIGTERM for this process is sent on to the child as SIGTERM, and noted.
  ChildExit wait(StopSignals& signals, std::chrono::milliseconds tick, const std::function<void(double)>& on_tick);

  // The child's exit if it has ended (reaped), without waiting: for a command that watches several
  // children from one loop (`legbench sweep`), where wait() would block on one of them.
  std::optional<ChildExit> try_wait();

  // The child's process id (for /proc/<pid>/..., e.g. a test reading its CPU time).
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  bool running_ = false;
  std::chrono::steady_clock::time_point started_;
};

}  // namespace legbench::commands
