#pragma once
// Drawing with gnuplot (Debian gnuplot-nox, installed by the bootstrap): finding it, quoting for its
// scripts, and running a script. Shared by `legbench plant --plot` and the run report's figures.

#include <filesystem>
#include <optional>
#include <string>

namespace legbench::bench {

// The gnuplot executable on PATH, if any.
std::optional<std::filesystem::path> find_gnuplot();

// A gnuplot single-quoted string: ' is written '', a control character (a line break would start a new
// command) becomes a space.
std::string gnuplot_quote(const std::string& text);
// The same for a path, which must stay exact: std::runtime_error if it holds a control character.
std::string gnuplot_quote_path(const std::filesystem::path& path);

// The terminal line for a PNG of this size: pngcairo when gnuplot has it, else png.
std::string gnuplot_png_terminal(int width_px, int height_px, int font_pt);

// Pipes `script` into gnuplot, started without a shell in working_dir (empty: ours); its output goes to
// stderr, so stdout stays the command's. std::runtime_error when gnuplot cannot be started or fails.
void run_gnuplot(const std::filesystem::path& gnuplot, const std::string& script,
                 const std::filesystem::path& working_dir = {});

}  // namespace legbench::bench
