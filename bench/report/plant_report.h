#pragma once
// Output of `legbench plant`: the CSV of every sample, the summary table, and the paper's figures drawn
// by gnuplot.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <legbench/bench/config/scenario.h>
#include <legbench/bench/report/plant_analysis.h>
#include <legbench/plant/drive_parameters.h>

namespace legbench::bench {

// The CSV header, exactly; SI units (rad, rad/s, rad/s^2, N m, m). Toe position in frame 0.
inline constexpr const char* kPlantCsvHeader =
    "t,knee_q,ankle_pf_q,ankle_ie_q,knee_qd,ankle_pf_qd,ankle_ie_qd,knee_qdd,ankle_pf_qdd,ankle_ie_qdd,"
    "knee_tau_ne,ankle_pf_tau_ne,ankle_ie_tau_ne,knee_tau_le,ankle_pf_tau_le,ankle_ie_tau_le,"
    "knee_tau_sb,ankle_pf_tau_sb,ankle_ie_tau_sb,toe_x,toe_y,toe_z";

// Writes the CSV (17 significant digits) to a temporary file beside `path`, then renames it over `path`:
// a reader never sees a half-written file. Throws std::runtime_error on I/O failure.
void write_plant_csv(const std::filesystem::path& path, const std::vector<PlantSample>& samples);

// The summary table printed on stdout.
std::string format_plant_summary(const config::Scenario& scenario, const PlantSummary& summary,
                                 const plant::DriveSet& drives, const std::string& drive_source);

// Draws the figures from a CSV written by write_plant_csv into a PNG (through a temporary file, then
// renamed): per joint angle (deg), velocity, acceleration and torque of the three methods over time, and
// the toe path in the sagittal plane. Throws std::runtime_error if gnuplot fails.
void write_plant_plot(const std::filesystem::path& gnuplot, const std::filesystem::path& csv,
                      const std::filesystem::path& png, const std::string& title);

// The gnuplot script write_plant_plot pipes to gnuplot (exposed for tests).
std::string plant_plot_script(const std::filesystem::path& csv, const std::filesystem::path& png,
                              const std::string& title);

// A temporary name beside `path` (same directory, so that rename() is atomic).
std::filesystem::path temporary_sibling(const std::filesystem::path& path);

}  // namespace legbench::bench
