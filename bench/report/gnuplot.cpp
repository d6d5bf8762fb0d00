#include <legbench/bench/report/gnuplot.h>

#include <unistd.h>

#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include <legbench/bench/report/gnuplot_process.h>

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
  GnuplotProcess(gnuplot, script, working_dir).wait();
}

}  // namespace legbench::bench
