#pragma once
// StopSignals: SIGINT and SIGTERM, blocked and read from a signalfd, for the commands that run until
// stopped (bus serve/record/replay, emulate, run). Make it before any thread: every thread started
// later inherits the blocked mask, so the signals wait for the command's own loop instead of killing
// the process or interrupting a system call in another thread. The mask stays for the life of the
// process: a second Ctrl-C while shutting down does not cut the shutdown short (SIGKILL still does).
//
// An inherited SIG_IGN (a shell starts background jobs with SIGINT ignored) would discard the signals
// before signalfd sees them, and `kill -INT` could not stop the command; candump and canplayer install
// their handlers regardless, and so does this (blocked first, so nothing is lost).

#include <legbench/drivers/can/file_descriptor.h>

namespace legbench::commands {

class StopSignals {
 public:
  StopSignals();  // std::runtime_error naming the system call that failed
  int fd() const { return fd_.get(); }  // readable when a signal is pending
  // The signal that has arrived (SIGINT, SIGTERM), or 0.
  int take();

 private:
  can::FileDescriptor fd_;
};

}  // namespace legbench::commands
