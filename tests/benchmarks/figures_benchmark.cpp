// The run report's figures (bench/report/run_figures.h) over a samples.csv the size of the acceptance
// gait's (7000 rows of the columns the figures read, plus filler columns to the recording's 40): as the
// daemon draws them (one gnuplot per figure, side by side, SIGFPE trap off), against the one gnuplot on
// the whole figures.gp with gnuplot's default trap (the drawing before issue 17). Process-level: the
// wall time of the whole drawing (UseRealTime) and, as a counter, the gnuplots' CPU time.

#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>

#include <legbench/bench/report/gnuplot.h>
#include <legbench/bench/report/run_figures.h>

namespace {

namespace fs = std::filesystem;

constexpr int kRows = 7000;
constexpr int kFillerColumns = 14;

// A folder with samples.csv and model_check.csv, made once and removed at exit.
struct RemovedAtExit {
  fs::path dir;
  ~RemovedAtExit() {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
  }
};

const fs::path& run_folder() {
  static const RemovedAtExit folder{[] {
    const fs::path d = fs::temp_directory_path() / fmt::format("legbench-figures-benchmark-{}", ::getpid());
    fs::create_directories(d);
    std::ofstream samples(d / "samples.csv");
    std::ofstream model(d / "model_check.csv");
    samples << "run_time_s";
    model << "run_time_s";
    for (const char* j : {"knee", "ankle_pf", "ankle_ie"}) {
      samples << fmt::format(",{0}_target_rad,{0}_actual_rad,{0}_feedforward_Nm,{0}_torque_Nm", j);
      model << fmt::format(",{}_predicted_Nm", j);
    }
    samples << ",heel_force_y_N,toe_force_y_N,wakeup_latency_us,compute_us";
    for (int c = 0; c < kFillerColumns; ++c) samples << ",filler_" << c;
    samples << "\n";
    model << "\n";
    for (int i = 0; i < kRows; ++i) {
      const double t = 0.002 * i;
      samples << fmt::format("{:.6f}", t);
      model << fmt::format("{:.6f}", t);
      for (int j = 0; j < 3; ++j) {
        samples << fmt::format(",{:.9f},{:.9f},{:.6f},{:.6f}", std::sin(t + j), std::sin(t + j) + 1e-3, 2 * std::cos(t * j),
                               2 * std::cos(t * j) + 0.1);
        model << fmt::format(",{:.6f}", 2 * std::cos(t * j) + 0.05);
      }
      samples << fmt::format(",{:.3f},{:.3f},{},{:.1f}", 300 * std::fabs(std::sin(t)), 200 * std::fabs(std::cos(t)), 0,
                             150.0 + i % 53);
      for (int c = 0; c < kFillerColumns; ++c) samples << fmt::format(",{:.6f}", std::cos(t * c));
      samples << "\n";
      model << "\n";
    }
    return d;
  }()};
  return folder.dir;
}

double children_cpu_s() {
  rusage usage{};
  ::getrusage(RUSAGE_CHILDREN, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

const legbench::bench::FigureOptions kOptions{.contact = true, .model_check = true, .title = "benchmark"};

void BM_RunFiguresSideBySide(benchmark::State& state) {
  const auto gnuplot = legbench::bench::find_gnuplot();
  if (!gnuplot) {
    state.SkipWithError("gnuplot is not installed");
    return;
  }
  const double cpu_before = children_cpu_s();
  for (auto _ : state) benchmark::DoNotOptimize(legbench::bench::draw_run_figures(*gnuplot, run_folder(), kOptions));
  state.counters["gnuplot_cpu_s"] = benchmark::Counter(children_cpu_s() - cpu_before, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_RunFiguresSideBySide)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

void BM_RunFiguresOneGnuplotWithTheFpeTrap(benchmark::State& state) {
  const auto gnuplot = legbench::bench::find_gnuplot();
  if (!gnuplot) {
    state.SkipWithError("gnuplot is not installed");
    return;
  }
  std::string script = legbench::bench::run_figures_script(kOptions);
  const std::string trap_off = "set datafile nofpe_trap\n";
  script.erase(script.find(trap_off), trap_off.size());
  const double cpu_before = children_cpu_s();
  for (auto _ : state) legbench::bench::run_gnuplot(*gnuplot, script, run_folder());
  state.counters["gnuplot_cpu_s"] = benchmark::Counter(children_cpu_s() - cpu_before, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_RunFiguresOneGnuplotWithTheFpeTrap)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace
