#include "tests/support/background_process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <mutex>
#include <thread>
#include <vector>

#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

extern char** environ;

namespace legbench::test {

namespace {
constexpr auto kPollStep = std::chrono::milliseconds(20);
}  // namespace

BackgroundProcess::BackgroundProcess(const std::string& command, const std::filesystem::path& capture_dir,
                                     const std::string& name, const std::filesystem::path& working_dir)
    : out_(capture_dir / (name + ".out")), err_(capture_dir / (name + ".err")) {
  const std::string line = (working_dir.empty() ? std::string() : "cd " + shell_quote(working_dir.string()) + " && ") +
                           "exec " + command + " >" + shell_quote(out_.string()) + " 2>" + shell_quote(err_.string());
  const char* argv[] = {"/bin/sh", "-c", line.c_str(), nullptr};
  if (posix_spawn(&pid_, "/bin/sh", nullptr, nullptr, const_cast<char* const*>(argv), environ) != 0) pid_ = -1;
}

BackgroundProcess::~BackgroundProcess() {
  if (pid_ > 0 && !exit_code_) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
}

bool BackgroundProcess::wait_for_output(const std::string& text, std::chrono::milliseconds bound) {
  const auto deadline = std::chrono::steady_clock::now() + bound;
  const auto said = [&] { return out().find(text) != std::string::npos || err().find(text) != std::string::npos; };
  while (std::chrono::steady_clock::now() < deadline) {
    if (said()) return true;
    if (pid_ > 0 && !exit_code_) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    if (exit_code_ || pid_ <= 0) return said();  // it ended: what it wrote is all there is
    std::this_thread::sleep_for(kPollStep);
  }
  return false;
}

void BackgroundProcess::terminate() const {
  if (pid_ > 0 && !exit_code_) ::kill(pid_, SIGTERM);
}

void BackgroundProcess::kill() const {
  if (pid_ > 0 && !exit_code_) ::kill(pid_, SIGKILL);
}

std::optional<int> BackgroundProcess::wait_for_exit(std::chrono::milliseconds bound) {
  if (exit_code_) return exit_code_;
  if (pid_ <= 0) return std::nullopt;
  const auto deadline = std::chrono::steady_clock::now() + bound;
  for (;;) {  // looks at least once, also with a bound of 0
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      return exit_code_;
    }
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(kPollStep);
  }
}

std::string BackgroundProcess::out() const { return read_file(out_); }
std::string BackgroundProcess::err() const { return read_file(err_); }

std::uint32_t process_test_domain() {
  // Held for the life of this test process: ctest runs tests of other processes at the same time, and
  // two services (or a service and a "nobody answers" test) on one domain would hear each other. A
  // lock file per domain makes the choice unique across processes; with all 32 taken, pid-based.
  static std::mutex mutex;
  static std::vector<int> held;
  const std::lock_guard lock(mutex);
  static std::atomic<std::uint32_t> counter{0};
  const std::uint32_t start = (static_cast<std::uint32_t>(::getpid()) * 3 + counter.fetch_add(1)) % 32;
  for (std::uint32_t i = 0; i < 32; ++i) {
    const std::uint32_t domain = 201 + (start + i) % 32;
    const std::string path = "/tmp/legbench-test-domain-" + std::to_string(domain) + ".lock";
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      held.push_back(fd);
      return domain;
    }
    ::close(fd);
  }
  return 201 + start;
}

}  // namespace legbench::test
