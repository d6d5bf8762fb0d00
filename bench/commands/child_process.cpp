#include <legbench/bench/commands/child_process.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <stdexcept>
#include <string_view>
#include <thread>

#include <legbench/drivers/can/bus_error.h>
#include <legbench/drivers/can/file_descriptor.h>

extern char** environ;

namespace legbench::commands {

namespace fs = std::filesystem;

namespace {

constexpr auto kTerminateGrace = std::chrono::seconds(5);

// posix_spawn's attributes and file actions, destroyed on every path out.
struct SpawnSetup {
  posix_spawnattr_t attributes;
  posix_spawn_file_actions_t actions;
  SpawnSetup() {
    ::posix_spawnattr_init(&attributes);
    ::posix_spawn_file_actions_init(&actions);
  }
  ~SpawnSetup() {
    ::posix_spawn_file_actions_destroy(&actions);
    ::posix_spawnattr_destroy(&attributes);
  }
  SpawnSetup(const SpawnSetup&) = delete;
  SpawnSetup& operator=(const SpawnSetup&) = delete;
};

// pidfd_open(2) by its system call: glibc 2.36's <sys/pidfd.h> (Debian 12) declares the wrapper
// without C linkage, so C++ cannot link against it.
int open_pidfd(pid_t pid) { return static_cast<int>(::syscall(SYS_pidfd_open, pid, 0)); }

ChildExit exit_of(int status) {
  ChildExit result;
  if (WIFEXITED(status)) {
    result.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    result.end_signal = WTERMSIG(status);
  }
  return result;
}

double cpu_seconds(const rusage& usage) {
  const auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) * 1e-6; };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

}  // namespace

std::string signal_name(int signal) {
  const char* abbreviation = ::sigabbrev_np(signal);
  return abbreviation != nullptr ? std::string("SIG") + abbreviation : "signal " + std::to_string(signal);
}

fs::path find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr || program.empty() || program.find('/') != std::string::npos) return {};
  std::string_view directories(path);
  while (true) {
    const auto colon = directories.find(':');
    // An empty entry means the current directory, as in a shell.
    const std::string_view directory = directories.substr(0, colon);
    const fs::path candidate = fs::path(directory.empty() ? "." : std::string(directory)) / program;
    std::error_code error;
    if (fs::is_regular_file(candidate, error) && ::access(candidate.c_str(), X_OK) == 0) return candidate;
    if (colon == std::string_view::npos) return {};
    directories.remove_prefix(colon + 1);
  }
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const fs::path& stdout_path,
                           const fs::path& stderr_path) {
  if (argv.empty()) throw std::invalid_argument("child process: no program given");
  SpawnSetup setup;
  sigset_t none;
  sigset_t stop_signals;
  ::sigemptyset(&none);
  ::sigemptyset(&stop_signals);
  ::sigaddset(&stop_signals, SIGINT);
  ::sigaddset(&stop_signals, SIGTERM);
  ::posix_spawnattr_setsigmask(&setup.attributes, &none);
  ::posix_spawnattr_setsigdefault(&setup.attributes, &stop_signals);
  ::posix_spawnattr_setflags(&setup.attributes, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  ::posix_spawn_file_actions_addopen(&setup.actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  ::posix_spawn_file_actions_addopen(&setup.actions, STDOUT_FILENO, stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
  ::posix_spawn_file_actions_addopen(&setup.actions, STDERR_FILENO, stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);

  std::vector<char*> arguments;
  for (const std::string& argument : argv) arguments.push_back(const_cast<char*>(argument.c_str()));
  arguments.push_back(nullptr);
  const bool bare_name = argv.front().find('/') == std::string::npos;
  started_ = std::chrono::steady_clock::now();
  const int error = bare_name ? ::posix_spawnp(&pid_, arguments[0], &setup.actions, &setup.attributes,
                                               arguments.data(), environ)
                              : ::posix_spawn(&pid_, arguments[0], &setup.actions, &setup.attributes,
                                              arguments.data(), environ);
  if (error != 0) throw std::runtime_error(can::system_error_text("starting " + argv.front(), error));
  running_ = true;
}

ChildProcess::~ChildProcess() {
  if (!running_) return;
  ::kill(pid_, SIGTERM);
  const auto give_up = std::chrono::steady_clock::now() + kTerminateGrace;
  int status = 0;
  while (::waitpid(pid_, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() >= give_up) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

ChildExit ChildProcess::wait(StopSignals& signals, std::chrono::milliseconds tick,
                             const std::function<void(double)>& on_tick) {
  // A pidfd makes the end of the child wake the poll at once; without one (a kernel before 5.3) the
  // end is seen at the next tick. poll() ignores a negative descriptor.
  const can::FileDescriptor child(open_pidfd(pid_));
  int stop_signal = 0;
  for (;;) {
    pollfd waits[2] = {{signals.fd(), POLLIN, 0}, {child.get(), POLLIN, 0}};
    ::poll(waits, 2, static_cast<int>(tick.count()));
    if ((waits[0].revents & POLLIN) != 0) {
      if (const int signal = signals.take(); signal != 0) {
        stop_signal = signal;
        ::kill(pid_, SIGTERM);
      }
    }
    int status = 0;
    rusage usage{};
    const pid_t ended = ::wait4(pid_, &status, WNOHANG, &usage);
    const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    if (ended == pid_ || (ended < 0 && errno != EINTR)) {
      running_ = false;
      ChildExit result = ended == pid_ ? exit_of(status) : ChildExit{};
      result.stop_signal = stop_signal;
      result.wall_s = elapsed_s;
      result.cpu_s = cpu_seconds(usage);
      return result;
    }
    if (on_tick) on_tick(elapsed_s);
  }
}

std::optional<ChildExit> ChildProcess::try_wait() {
  if (!running_) return std::nullopt;
  int status = 0;
  rusage usage{};
  const pid_t ended = ::wait4(pid_, &status, WNOHANG, &usage);
  if (ended == 0 || (ended < 0 && errno == EINTR)) return std::nullopt;
  running_ = false;
  ChildExit result = ended == pid_ ? exit_of(status) : ChildExit{};
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  result.cpu_s = cpu_seconds(usage);
  return result;
}

}  // namespace legbench::commands
