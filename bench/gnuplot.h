#pragma once
// Drawing with gnuplot (Debian gnuplot-nox, installed by the bootstrap): finding it, quoting for its
// scripts, and running a script. Shared by `legbench plant --plot` and the run report's figures.

#include <filesystem>
#include <optional>
#include <string>

namespace legbench::bench {

// The gnuplot executable on PATH, if any.
std::optional<std::filesystem::path> find_gnuplot();

// A gnuplot single-quoted string: ' is written ''.
std::string gnuplot_quote(const std::string& text);

// The terminal line for a PNG of this size: pngcairo when gnuplot has it, else png.
std::string gnuplot_png_terminal(int width_px, int height_px, int font_pt);

// Pipes `script` into gnuplot (its output to stderr, so stdout stays the command's). std::runtime_error
// when gnuplot cannot be started or exits with an error.
void run_gnuplot(const std::filesystem::path& gnuplot, const std::string& script);

}  // namespace legbench::bench
