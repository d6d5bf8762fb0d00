// `legbench plant SCENARIO.yaml [--csv OUT.csv] [--plot OUT.png] [--drives FILE.yaml]`: the paper's
// analysis of one scenario. Samples the trajectory over all cycles, computes the free leg's inverse
// dynamics three ways (Newton-Euler, Lagrange-Euler, Simbody) and the toe path, prints the summary
// (per-joint demands, the methods' disagreement, each drive against its motor and gearhead ratings),
// and optionally writes the CSV and the figures.
//
// Everything is validated before any output is opened: a bad scenario, drive file or output directory
// writes nothing. The CSV and PNG are written to temporary files and renamed into place.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>

#include <spdlog/spdlog.h>

#include <legbench/bench/commands/command.h>
#include <legbench/bench/config/drive_data.h>
#include <legbench/bench/config/scenario.h>
#include <legbench/bench/report/plant_analysis.h>
#include <legbench/bench/report/gnuplot.h>
#include <legbench/bench/report/plant_report.h>

namespace legbench::commands {

namespace {

namespace fs = std::filesystem;

struct PlantOptions {
  std::string scenario;
  std::string csv;
  std::string plot;
  std::string drives;
};

// The output's directory must exist or be creatable; the path must not be a directory.
void check_output(const std::string& option, const std::string& path) {
  if (path.empty()) throw std::runtime_error(option + ": empty path");
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw std::runtime_error(option + " " + path + ": is a directory");
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && fs::exists(parent, ec) && !fs::is_directory(parent, ec)) {
    throw std::runtime_error(option + " " + path + ": " + parent.string() + " is not a directory");
  }
}

void make_parent(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw std::runtime_error("cannot create directory " + parent.string() + ": " + ec.message());
}

int run_plant(const PlantOptions& options) {
  // 1. Inputs: drive data, then the scenario (its reflected-inertia option reads the drives).
  std::optional<plant::DriveSet> drive_file;
  if (!options.drives.empty()) drive_file = config::load_drive_data(options.drives);
  const plant::DriveSet& drives = drive_file ? *drive_file : config::default_drive_data();
  const std::string drive_source = drive_file ? options.drives : std::string(config::kEmbeddedDriveDataName);
  const config::Scenario scenario = config::load_scenario(options.scenario, drives);

  // 2. Outputs and tools, before any work.
  if (!options.csv.empty()) check_output("--csv", options.csv);
  std::optional<fs::path> gnuplot;
  if (!options.plot.empty()) {
    check_output("--plot", options.plot);
    gnuplot = bench::find_gnuplot();
    if (!gnuplot) {
      throw std::runtime_error("--plot needs gnuplot, which is not on PATH: install it (apt-get install gnuplot-nox) "
                               "or leave out --plot");
    }
  }

  // 3. The computation.
  spdlog::debug("plant: {} samples of {}", scenario.sample_count(), scenario.source);
  const std::vector<bench::PlantSample> samples = bench::compute_plant_samples(scenario);
  const bench::PlantSummary summary = bench::summarize(samples, drives);
  std::fputs(bench::format_plant_summary(scenario, summary, drives, drive_source).c_str(), stdout);
  std::fflush(stdout);

  // 4. Files.
  if (!options.csv.empty()) {
    make_parent(options.csv);
    bench::write_plant_csv(options.csv, samples);
    spdlog::info("wrote {} ({} rows + header)", options.csv, samples.size());
  }
  if (gnuplot) {
    make_parent(options.plot);
    fs::path csv = options.csv;
    const bool temporary_csv = options.csv.empty();
    if (temporary_csv) {
      csv = fs::temp_directory_path() / ("legbench-plant-" + scenario.name + ".csv");
      csv = bench::temporary_sibling(csv);
      bench::write_plant_csv(csv, samples);
    }
    try {
      bench::write_plant_plot(*gnuplot, csv, options.plot, "legbench plant: " + scenario.name);
    } catch (...) {
      std::error_code ec;
      if (temporary_csv) fs::remove(csv, ec);
      throw;
    }
    std::error_code ec;
    if (temporary_csv) fs::remove(csv, ec);
    spdlog::info("wrote {} (gnuplot {})", options.plot, gnuplot->string());
  }
  return kExitOk;
}

}  // namespace

void register_plant_command(CLI::App& app, CommandContext& context) {
  auto options = std::make_shared<PlantOptions>();
  CLI::App* plant = app.add_subcommand(
      "plant",
      "Inverse dynamics of a scenario's gait cycle(s) by Newton-Euler, Lagrange-Euler and Simbody; prints the "
      "per-joint demands and checks each drive (motor and gearhead) against its data sheet.");
  plant->add_option("scenario", options->scenario, "Scenario file (YAML), e.g. scenarios/seed_swing.yaml")
      ->required()
      ->type_name("SCENARIO.yaml");
  plant->add_option("--csv", options->csv,
                    "Write every sample to this CSV (SI units: t, q, qd, qdd, torques by the three methods, toe in "
                    "frame 0)")
      ->type_name("OUT.csv");
  plant->add_option("--plot", options->plot,
                    "Draw the figures (angle, velocity, acceleration, torque per joint; toe path) into this PNG "
                    "with gnuplot")
      ->type_name("OUT.png");
  plant->add_option("--drives", options->drives,
                    "Drive data file instead of the built-in plant/params/drives.yaml (same schema)")
      ->type_name("FILE.yaml");
  plant->footer(
      "Examples:\n"
      "  legbench plant scenarios/seed_swing.yaml\n"
      "      the summary only: per-joint peak/RMS torque, peak speed and power; the largest disagreement\n"
      "      between the three methods; each drive's motor torque and speed against its ratings\n"
      "  legbench plant scenarios/seed_swing.yaml --csv out/seed_swing.csv --plot out/seed_swing.png\n"
      "      also the CSV (2501 rows for one 2.5 s cycle at 1 ms) and the figures\n"
      "  legbench plant scenarios/seed_swing_hip.yaml --drives my_drives.yaml\n"
      "      a moving socket, checked against other drive data\n"
      "\n"
      "Samples are taken at t = k * sample_period_s, k = 0 .. cycles * cycle_s / sample_period_s (both ends).\n"
      "Exit status: 0 done (also when a drive fails its check: see the verdict), 2 bad input (the message\n"
      "names FILE:LINE:COL and the key) or a missing tool; nothing is written then.");
  plant->callback([options, &context] { context.exit_code = run_plant(*options); });
}

}  // namespace legbench::commands
