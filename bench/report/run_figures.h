#pragma once
// The figures of a run's report, drawn by gnuplot from the run folder's own files (samples.csv and
// model_check.csv), as PNGs beside them:
//   joints.png        per joint: target and actual angle (deg) over the run
//   torques.png       per joint: commanded (the model feed-forward), reported by the drive (6077h) and
//                     predicted by the model along the measured motion (the model check)
//   ground_force.png  vertical ground force on heel, toe and both (when the run knows the contact)
//   latency.png       histograms of the loop's wake-up latency and compute time per cycle
// The script is kept as figures.gp, so that a figure can be redrawn or changed by hand.

#include <filesystem>
#include <string>
#include <vector>

#include <legbench/bench/report/gnuplot_process.h>

namespace legbench::bench {

struct RunFigure {
  std::string file;   // e.g. "joints.png", in the run folder
  std::string title;
};

struct FigureOptions {
  bool contact = false;      // draw ground_force.png
  bool model_check = false;  // model_check.csv exists: torques.png shows the prediction
  std::string title;         // e.g. the run id
};

// The gnuplot script for a run folder's figures, its file names relative to the folder (exposed for tests).
std::string run_figures_script(const FigureOptions& options);
std::vector<RunFigure> run_figure_list(const FigureOptions& options);

// The figures being drawn: figures.gp written, one gnuplot per figure started on its lines (so that
// the figures are drawn side by side on the cores, while the caller goes on with what does not need
// them). The destructor waits too: no gnuplot outlives it.
class RunFigureDrawing {
 public:
  // std::runtime_error when figures.gp cannot be written or gnuplot cannot be started.
  RunFigureDrawing(const std::filesystem::path& gnuplot, const std::filesystem::path& dir, const FigureOptions& options);
  RunFigureDrawing(RunFigureDrawing&&) noexcept = default;

  // Waits for every gnuplot; the figures they made whole (a PNG cut short by a full disk, or empty, is
  // not one). std::runtime_error when a gnuplot failed (after all of them ended). Once only.
  std::vector<RunFigure> wait();

 private:
  std::filesystem::path dir_;
  FigureOptions options_;
  std::vector<GnuplotProcess> drawings_;
};

// Starts drawing a run folder's figures: samples.csv must be complete, and model_check.csv too when
// options.model_check. Call wait() on the result before the run folder is reported complete.
RunFigureDrawing start_run_figures(const std::filesystem::path& gnuplot, const std::filesystem::path& dir,
                                   const FigureOptions& options);

// start_run_figures(...).wait(): writes figures.gp and draws the figures; the figures gnuplot made
// whole. std::runtime_error when figures.gp cannot be written, or gnuplot cannot be run or fails.
std::vector<RunFigure> draw_run_figures(const std::filesystem::path& gnuplot, const std::filesystem::path& dir,
                                        const FigureOptions& options);

}  // namespace legbench::bench
