#include <legbench/bench/report/gnuplot_process.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace legbench::bench {

namespace fs = std::filesystem;

GnuplotProcess::GnuplotProcess(const fs::path& gnuplot, const std::string& script, const fs::path& working_dir) {
  // fork + exec, no shell: nothing of the paths is ever read as a command.
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("cannot start gnuplot: ") + std::strerror(errno));
  const std::string program = gnuplot.string();
  const std::string dir = working_dir.string();
  char* const argv[] = {const_cast<char*>("gnuplot"), nullptr};
  const pid_t child = ::fork();
  if (child < 0) {
    const int error = errno;
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    throw std::runtime_error("cannot start gnuplot (" + program + "): " + std::strerror(error));
  }
  if (child == 0) {
    // Only async-signal-safe calls here. gnuplot's output goes to stderr, so stdout stays the command's.
    if (::dup2(pipe_fds[0], STDIN_FILENO) < 0 || ::dup2(STDERR_FILENO, STDOUT_FILENO) < 0) ::_exit(126);
    if (!dir.empty() && ::chdir(dir.c_str()) != 0) ::_exit(126);
    ::execv(program.c_str(), argv);
    ::_exit(127);
  }
  pid_ = child;
  ::close(pipe_fds[0]);
  // A gnuplot that dies early must not take us down with SIGPIPE: EPIPE ends the writing instead (and
  // wait() then reports its exit status).
  void (*previous)(int) = std::signal(SIGPIPE, SIG_IGN);
  std::size_t written = 0;
  while (written < script.size()) {
    const ssize_t n = ::write(pipe_fds[1], script.data() + written, script.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    written += static_cast<std::size_t>(n);
  }
  ::close(pipe_fds[1]);
  std::signal(SIGPIPE, previous == SIG_ERR ? SIG_DFL : previous);
}

GnuplotProcess::GnuplotProcess(GnuplotProcess&& other) noexcept : pid_(std::exchange(other.pid_, -1)) {}

GnuplotProcess::~GnuplotProcess() {
  if (pid_ > 0) reap();
}

int GnuplotProcess::reap() {
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  return status;
}

void GnuplotProcess::wait() {
  if (pid_ <= 0) throw std::logic_error("GnuplotProcess::wait: no gnuplot to wait for");
  const int status = reap();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error(WIFEXITED(status) ? "gnuplot failed (exit status " + std::to_string(WEXITSTATUS(status)) + ")"
                                               : std::string("gnuplot was killed by a signal"));
  }
}

}  // namespace legbench::bench
