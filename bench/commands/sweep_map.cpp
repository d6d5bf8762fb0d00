#include <legbench/bench/commands/sweep_map.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include <legbench/bench/report/gnuplot.h>

namespace legbench::commands {

namespace fs = std::filesystem;

namespace {

std::size_t index_of(const std::vector<std::string>& values, const std::string& value) {
  return static_cast<std::size_t>(std::find(values.begin(), values.end(), value) - values.begin());
}

// gnuplot's tic labels: ("1.2" 0, "1.3" 1, ...).
std::string tics(const std::vector<std::string>& values) {
  std::string text = "(";
  for (std::size_t i = 0; i < values.size(); ++i) {
    text += (i == 0 ? "" : ", ") + bench::gnuplot_quote(values[i]) + " " + std::to_string(i);
  }
  return text + ")";
}

}  // namespace

std::string draw_sweep_map(const fs::path& dir, const std::string& check, const std::vector<std::string>& all_keys,
                           const std::vector<std::vector<std::string>>& all_values, const std::vector<SweepRow>& rows) {
  // The axes are the keys that take more than one value (a key given one value is a setting, not an
  // axis; gnuplot draws no image one cell wide).
  std::vector<std::size_t> axes;
  for (std::size_t k = 0; k < all_keys.size(); ++k) {
    if (all_values[k].size() > 1) axes.push_back(k);
  }
  if (axes.empty() || axes.size() > 2) {
    throw std::runtime_error(fmt::format("no map of {}: a map is drawn over one or two keys of more than one value, "
                                         "the sweep has {}", check, axes.size()));
  }
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> key_values;
  for (const std::size_t k : axes) {
    keys.push_back(all_keys[k]);
    key_values.push_back(all_values[k]);
  }
  const std::vector<std::string> names = sweep_check_names(rows);
  if (std::find(names.begin(), names.end(), check) == names.end()) {
    throw std::runtime_error("no map of " + check + ": no run judged a check of that name");
  }
  const auto gnuplot = bench::find_gnuplot();
  if (!gnuplot) throw std::runtime_error("no map of " + check + ": gnuplot is not installed (Debian package gnuplot-nox)");

  // A check's name is a plain identifier; still, only a plain name goes into the file's name.
  std::string stem = "sweep_";
  for (const char c : check) stem += std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' ? c : '_';
  const std::string data_name = stem + ".dat";
  const std::string png_name = stem + ".png";
  // x index, y index, the figure (NaN: not judged, or no run): gnuplot leaves such a cell empty.
  std::string data;
  for (const SweepRow& row : rows) {
    double measured = std::numeric_limits<double>::quiet_NaN();
    for (const SweepCheck& c : row.checks) {
      if (c.name == check && c.measured) measured = *c.measured;
    }
    const std::size_t x = index_of(key_values[0], row.values[axes[0]]);
    const std::size_t y = keys.size() == 2 ? index_of(key_values[1], row.values[axes[1]]) : 0;
    data += fmt::format("{} {} {}\n", x, y, std::isnan(measured) ? std::string("NaN") : fmt::format("{}", measured));
  }
  std::ofstream(dir / data_name) << data;

  std::string script = bench::gnuplot_png_terminal(900, 650, 10) + "\n";
  script += "set termoption noenhanced\n";  // key names hold '_', which enhanced text makes subscripts
  script += "set output " + bench::gnuplot_quote(png_name) + "\n";
  script += "set datafile missing 'NaN'\n";
  script += "set xlabel " + bench::gnuplot_quote(keys[0]) + "\n";
  script += "set xtics " + tics(key_values[0]) + "\n";
  script += fmt::format("set xrange [-0.5:{}]\n", static_cast<double>(key_values[0].size()) - 0.5);
  if (keys.size() == 2) {
    script += "set title " + bench::gnuplot_quote(check + " over " + keys[0] + " and " + keys[1]) + "\n";
    script += "set ylabel " + bench::gnuplot_quote(keys[1]) + "\n";
    script += "set ytics " + tics(key_values[1]) + "\n";
    script += fmt::format("set yrange [-0.5:{}]\n", static_cast<double>(key_values[1].size()) - 0.5);
    script += "set cblabel " + bench::gnuplot_quote(check) + "\nset palette rgbformulae 22,13,-31\n";
    script += "plot " + bench::gnuplot_quote(data_name) + " using 1:2:3 with image notitle, '' using 1:2:(sprintf('%.3g', $3)) "
              "with labels notitle\n";
  } else {
    script += "set title " + bench::gnuplot_quote(check + " over " + keys[0]) + "\n";
    script += "set ylabel " + bench::gnuplot_quote(check) + "\nset grid\n";
    script += "plot " + bench::gnuplot_quote(data_name) + " using 1:3 with linespoints pointtype 7 notitle\n";
  }
  script += "set output\n";
  bench::run_gnuplot(*gnuplot, script, dir);
  return png_name;
}

}  // namespace legbench::commands
