#pragma once
// `legbench sweep`'s figure: one check's measured value over the swept keys, drawn by gnuplot. Two keys
// make a heat map (the first key across, the second up, each cell labelled with its figure); one key a
// line over its values; a key given one value is no axis. The keys' values are placed at their index, labelled with the value as given:
// the values need not be numbers, nor evenly spaced.

#include <filesystem>
#include <string>
#include <vector>

#include <legbench/bench/commands/sweep_table.h>

namespace legbench::commands {

// Draws DIR/sweep_<check>.png (and its data file, DIR/sweep_<check>.dat); returns the PNG's file name,
// or throws std::runtime_error saying why there is none (no gnuplot, more than two keys, the check is
// not in the runs, gnuplot failed).
std::string draw_sweep_map(const std::filesystem::path& dir, const std::string& check,
                           const std::vector<std::string>& keys, const std::vector<std::vector<std::string>>& key_values,
                           const std::vector<SweepRow>& rows);

}  // namespace legbench::commands
