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

// Writes figures.gp and draws the figures; the figures gnuplot made whole (a PNG cut short by a full
// disk, or empty, is not one). std::runtime_error when figures.gp cannot be written, or gnuplot cannot
// be run or fails.
std::vector<RunFigure> draw_run_figures(const std::filesystem::path& gnuplot, const std::filesystem::path& dir,
                                        const FigureOptions& options);

}  // namespace legbench::bench
