#include "bench/gnuplot.h"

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
  for (char c : text) {
    out += c;
    if (c == '\'') out += '\'';
  }
  return out + "'";
}

std::string gnuplot_png_terminal(int width_px, int height_px, int font_pt) {
  return fmt::format("if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {{ set terminal pngcairo size {0},{1} font 'sans,{2}' }} "
                     "else {{ set terminal png size {0},{1} }}",
                     width_px, height_px, font_pt);
}

void run_gnuplot(const fs::path& gnuplot, const std::string& script) {
  const std::string command = fmt::format("'{}' 1>&2", gnuplot.string());
  std::FILE* pipe = ::popen(command.c_str(), "w");
  if (!pipe) throw std::runtime_error("cannot start gnuplot (" + gnuplot.string() + "): " + std::strerror(errno));
  // A gnuplot that dies early must not take us down with SIGPIPE.
  void (*previous)(int) = std::signal(SIGPIPE, SIG_IGN);
  std::fwrite(script.data(), 1, script.size(), pipe);
  const int status = ::pclose(pipe);
  std::signal(SIGPIPE, previous == SIG_ERR ? SIG_DFL : previous);
  if (status != 0) throw std::runtime_error("gnuplot failed (exit status " + std::to_string(status) + ")");
}

}  // namespace legbench::bench
