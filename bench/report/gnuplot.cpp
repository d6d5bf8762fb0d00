#include <legbench/bench/report/gnuplot.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace legbench::bench {

namespace fs = std::filesystem;

std::optional<fs::path> find_gnuplot() {
  const char* path_env = std::getenv("PATH");
  if (!path_env) return std::nullopt;
  std::stringstream dirs(path_env);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const fs::path candidate = (dir.empty() ? fs::current_path() : fs::path(dir)) / "gnuplot";
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return std::nullopt;
}

std::string gnuplot_quote(const std::string& text) {
  std::string out = "'";
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    // A line break would end the string and the command: the next line is gnuplot's (`!cmd` runs a
    // shell). Control characters never belong in a title.
    if (byte < 0x20 || byte == 0x7F) {
      out += ' ';
      continue;
    }
    out += c;
    if (c == '\'') out += '\'';
  }
  return out + "'";
}

std::string gnuplot_quote_path(const fs::path& path) {
  for (const char c : path.native()) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7F) {
      throw std::runtime_error("a path with a control character cannot be given to gnuplot: " + gnuplot_quote(path.string()));
    }
  }
  return gnuplot_quote(path.string());
}

std::string gnuplot_png_terminal(int width_px, int height_px, int font_pt) {
  return fmt::format("if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {{ set terminal pngcairo size {0},{1} font 'sans,{2}' }} "
                     "else {{ set terminal png size {0},{1} }}",
                     width_px, height_px, font_pt);
}

void run_gnuplot(const fs::path& gnuplot, const std::string& script, const fs::path& working_dir) {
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
  ::close(pipe_fds[0]);
  // A gnuplot that dies early must not take us down with SIGPIPE: EPIPE ends the writing instead.
  void (*previous)(int) = std::signal(SIGPIPE, SIG_IGN);
  std::size_t written = 0;
  while (written < script.size()) {
    const ssize_t n = ::write(pipe_fds[1], script.data() + written, script.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    written += static_cast<std::size_t>(n);
  }
  ::close(pipe_fds[1]);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  std::signal(SIGPIPE, previous == SIG_ERR ? SIG_DFL : previous);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error(WIFEXITED(status) ? "gnuplot failed (exit status " + std::to_string(WEXITSTATUS(status)) + ")"
                                               : std::string("gnuplot was killed by a signal"));
  }
}

}  // namespace legbench::bench
