#include <legbench/bench/report/run_figures.h>

#include <fstream>
#include <stdexcept>
#include <string_view>

#include <fmt/format.h>

#include <legbench/bench/report/gnuplot.h>
#include <legbench/bench/report/gnuplot_process.h>
#include <legbench/plant/leg_parameters.h>

namespace legbench::bench {

namespace fs = std::filesystem;

namespace {

constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c"};

// Three panels side by side, one per joint; `plot` gives the plot command for a joint.
template <typename PlotFor>
void joint_panels(std::string& s, const std::string& png, const std::string& title, const std::string& ylabel,
                  PlotFor plot) {
  s += "set output " + gnuplot_quote(png) + "\n";
  s += "set multiplot layout 1,3 title " + gnuplot_quote(title) + " noenhanced\n";
  for (int j = 0; j < plant::kJointCount; ++j) {
    s += fmt::format("set title '{}' noenhanced\nset xlabel 'run time (s)'\nset ylabel '{}'\n", plant::kJointNames[j], ylabel);
    s += plot(std::string(plant::kJointNames[j])) + "\n";
  }
  s += "unset multiplot\n";
}

}  // namespace

std::vector<RunFigure> run_figure_list(const FigureOptions& options) {
  std::vector<RunFigure> figures{{"joints.png", "Joint angles: target and actual"},
                                 {"torques.png", options.model_check ? "Torques: commanded, reported and model-predicted"
                                                                     : "Torques: commanded and reported"}};
  if (options.contact) figures.push_back({"ground_force.png", "Vertical ground force"});
  figures.push_back({"latency.png", "Loop wake-up latency and compute time"});
  return figures;
}

namespace {

// What every figure's script starts with: the file format, the terminal, the names of the files.
std::string script_head() {
  std::string s;
  s += "set datafile separator ','\nset datafile columnheaders\n";
  // No SIGFPE trap around each `using` expression: gnuplot's trap costs two system calls per value
  // read, half its time on a run's samples.csv; the figures are the same (docs/performance.md).
  s += "set datafile nofpe_trap\n";
  s += "set grid\nset key top left font ',8' noenhanced\n";
  s += gnuplot_png_terminal(1500, 450, 9) + "\n";
  // Names relative to the run folder, where gnuplot runs: the script redraws a copied folder as well.
  s += "samples = 'samples.csv'\nmodel = 'model_check.csv'\n";
  s += "deg = 180.0 / pi\n";
  return s;
}

// The lines that draw one figure of run_figure_list, after script_head(); each leaves the settings it
// changed that a later figure does not set itself as it found them.
std::string figure_script(const std::string& file, const FigureOptions& options) {
  std::string s;
  if (file == "joints.png") {
    joint_panels(s, file, options.title + ": joint angles", "angle (deg)", [](const std::string& j) {
      return fmt::format(
          "plot samples using 'run_time_s':(column('{0}_target_rad')*deg) with lines lw 2 lc rgb '{1}' title 'target', "
          "samples using 'run_time_s':(column('{0}_actual_rad')*deg) with lines lw 1 dt 2 lc rgb '{2}' title 'actual'",
          j, kColours[0], kColours[1]);
    });
  } else if (file == "torques.png") {
    joint_panels(s, file, options.title + ": drive torques", "torque (N m)", [&](const std::string& j) {
      std::string plot = fmt::format(
          "plot samples using 'run_time_s':'{0}_feedforward_Nm' with lines lw 1 lc rgb '#7f7f7f' title 'commanded (feed-forward, joint)', "
          "samples using 'run_time_s':'{0}_torque_Nm' with lines lw 1 lc rgb '{1}' title 'reported (6077h)'",
          j, kColours[0]);
      if (options.model_check) {
        plot += fmt::format(", model using 'run_time_s':'{0}_predicted_Nm' with lines lw 2 lc rgb '{1}' title 'model-predicted'", j,
                            kColours[1]);
      }
      return plot;
    });
  } else if (file == "ground_force.png") {
    s += "set output " + gnuplot_quote(file) + "\n";
    s += "set title " + gnuplot_quote(options.title + ": vertical ground force") + " noenhanced\n";
    s += "set xlabel 'run time (s)'\nset ylabel 'force (N)'\n";
    s += fmt::format(
        "plot samples using 'run_time_s':'heel_force_y_N' with lines lc rgb '{0}' title 'heel', "
        "samples using 'run_time_s':'toe_force_y_N' with lines lc rgb '{1}' title 'toe', "
        "samples using 'run_time_s':(column('heel_force_y_N')+column('toe_force_y_N')) with lines lw 2 lc rgb '{2}' title 'both'\n",
        kColours[0], kColours[1], kColours[2]);
  } else if (file == "latency.png") {
    s += "set output " + gnuplot_quote(file) + "\n";
    s += "set multiplot layout 1,2 title " + gnuplot_quote(options.title + ": loop timing") + " noenhanced\n";
    // Fixed lower ends: a histogram with every cycle in one bin (lockstep has no wake-up latency) would
    // otherwise be an empty range to gnuplot.
    s += "bin(x, w) = w * floor(x / w) + w / 2.0\nset style fill solid 0.6\nset logscale y\nset ylabel 'cycles'\n";
    s += "set xrange [0:*]\nset yrange [0.8:*]\n";
    s += "set title 'wake-up latency'\nset xlabel 'latency (us), 10 us bins'\n";
    s += fmt::format("plot samples using (bin(column('wakeup_latency_us'), 10)):(1.0) smooth frequency with boxes lc rgb '{}' notitle\n",
                     kColours[0]);
    s += "set title 'compute time'\nset xlabel 'compute (us), 10 us bins'\n";
    s += fmt::format("plot samples using (bin(column('compute_us'), 10)):(1.0) smooth frequency with boxes lc rgb '{}' notitle\n",
                     kColours[2]);
    s += "unset multiplot\nunset logscale y\nset xrange [*:*]\nset yrange [*:*]\nunset style fill\n";
  }
  return s;
}

}  // namespace

std::string run_figures_script(const FigureOptions& options) {
  std::string s = "# Drawn by legbench run from this folder's files; redraw with: gnuplot figures.gp\n" + script_head();
  for (const RunFigure& figure : run_figure_list(options)) s += figure_script(figure.file, options);
  return s + "set output\n";
}

namespace {

// A PNG ends with its IEND chunk (length 0, type, CRC): a file cut off mid-write does not.
bool whole_png(const fs::path& path) {
  constexpr std::string_view kIend("\0\0\0\0IEND\xAE\x42\x60\x82", 12);
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in || in.tellg() < static_cast<std::streamoff>(8 + kIend.size())) return false;
  in.seekg(-static_cast<std::streamoff>(kIend.size()), std::ios::end);
  std::string tail(kIend.size(), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  return in && tail == kIend;
}

}  // namespace

RunFigureDrawing::RunFigureDrawing(const fs::path& gnuplot, const fs::path& dir, const FigureOptions& options)
    : dir_(dir), options_(options) {
  const std::string script = run_figures_script(options);
  {
    std::ofstream out(dir / "figures.gp", std::ios::trunc);
    out << script;
    out.close();
    if (!out) throw std::runtime_error((dir / "figures.gp").string() + ": cannot write the figure script");
  }
  // The same lines as figures.gp, one gnuplot per figure: each reads samples.csv on its own, and the
  // figures are drawn side by side on the cores there are.
  for (const RunFigure& figure : run_figure_list(options)) {
    drawings_.emplace_back(gnuplot, script_head() + figure_script(figure.file, options) + "set output\n", dir);
  }
}

std::vector<RunFigure> RunFigureDrawing::wait() {
  std::string failure;
  for (GnuplotProcess& drawing : drawings_) {
    try {
      drawing.wait();
    } catch (const std::runtime_error& error) {
      if (failure.empty()) failure = error.what();
    }
  }
  drawings_.clear();
  if (!failure.empty()) throw std::runtime_error(failure);
  std::vector<RunFigure> drawn;
  for (const RunFigure& figure : run_figure_list(options_)) {
    if (whole_png(dir_ / figure.file)) drawn.push_back(figure);
  }
  return drawn;
}

RunFigureDrawing start_run_figures(const fs::path& gnuplot, const fs::path& dir, const FigureOptions& options) {
  return RunFigureDrawing(gnuplot, dir, options);
}

std::vector<RunFigure> draw_run_figures(const fs::path& gnuplot, const fs::path& dir, const FigureOptions& options) {
  return start_run_figures(gnuplot, dir, options).wait();
}

}  // namespace legbench::bench
