// `legbench sweep SCENARIO.yaml --vary KEY=V1,V2,...`: the scenario run on the embedded emulator in
// lockstep once per combination of the keys' values, --jobs runs at a time, each `legbench run` a
// process of its own (this same binary) with its own folder; then one table of every run's checks
// (sweep.csv, sweep.md) and a map of one check over the keys. The files of every combination are
// written and loaded before the first run starts, so that a bad key or value is exit 2 with nothing run.

#include <sched.h>
#include <signal.h>
#include <poll.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <legbench/bench/commands/child_process.h>
#include <legbench/bench/commands/command.h>
#include <legbench/bench/commands/progress_line.h>
#include <legbench/bench/commands/stop_signals.h>
#include <legbench/bench/commands/sweep_map.h>
#include <legbench/bench/commands/sweep_plan.h>
#include <legbench/bench/commands/sweep_table.h>
#include <legbench/bench/commands/text_table.h>
#include <legbench/bench/config/bench_config.h>
#include <legbench/bench/config/config_error.h>
#include <legbench/bench/config/scenario.h>
#include <legbench/bench/run/bring_up.h>
#include <legbench/bench/run/bring_up_check.h>
#include <legbench/bench/run/embedded_bench.h>
#include <legbench/bench/report/run_report.h>
#include <legbench/drivers/emulator/fault_spec.h>

namespace legbench::commands {

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

constexpr const char* kPlanFile = "sweep.json";
constexpr auto kPollTick = 100ms;

struct SweepOptions {
  std::string scenario;
  std::vector<std::string> vary;
  std::string config;
  std::vector<std::string> faults;  // --fault SPEC, given to every run as it is
  int cycles = 0;  // 0: the scenario's
  int jobs = 0;    // 0: the CPUs this process may run on
  std::string out;
  std::string map = "motor_duty_knee";
  bool plan = false;
  std::string collect;
  bool quiet = false;
};

// What --collect needs to build the tables from the run folders alone: written with the combinations.
struct SweepPlan {
  std::string title;
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> key_values;
  std::vector<std::vector<std::string>> combinations;
  std::vector<std::string> folders;
  std::string map;
  std::vector<std::string> faults;  // every run's --fault SPECs
};

int cpu_count() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) != 0) return 1;
  return std::max(1, CPU_COUNT(&set));
}

std::string utc_stamp() {
  char text[32];
  std::tm tm{};
  const std::time_t now = std::time(nullptr);
  gmtime_r(&now, &tm);
  std::strftime(text, sizeof text, "%Y%m%dT%H%M%SZ", &tm);
  return text;
}

std::string shell_word(const std::string& text) {
  const bool plain = !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || std::string_view("-_./=+,:@").find(c) != std::string_view::npos;
  });
  if (plain) return text;
  std::string quoted = "'";
  for (const char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

void write_plan(const fs::path& dir, const SweepPlan& plan) {
  nlohmann::json combinations = nlohmann::json::array();
  for (std::size_t i = 0; i < plan.folders.size(); ++i) {
    combinations.push_back({{"folder", plan.folders[i]}, {"values", plan.combinations[i]}});
  }
  nlohmann::json keys = nlohmann::json::array();
  for (std::size_t i = 0; i < plan.keys.size(); ++i) keys.push_back({{"key", plan.keys[i]}, {"values", plan.key_values[i]}});
  const nlohmann::json json = {{"title", plan.title}, {"keys", keys},     {"map", plan.map},
                               {"faults", plan.faults}, {"combinations", combinations}};
  bench::write_file_atomically(dir / kPlanFile, json.dump(2) + "\n");
}

SweepPlan read_plan(const fs::path& dir) {
  std::ifstream file(dir / kPlanFile);
  if (!file) throw config::ConfigError((dir / kPlanFile).string() + ": cannot open (not a sweep folder?)");
  try {
    const nlohmann::json json = nlohmann::json::parse(file);
    SweepPlan plan;
    plan.title = json.at("title").get<std::string>();
    plan.map = json.at("map").get<std::string>();
    plan.faults = json.value("faults", std::vector<std::string>{});  // a sweep planned before faults: none
    for (const nlohmann::json& key : json.at("keys")) {
      plan.keys.push_back(key.at("key").get<std::string>());
      plan.key_values.push_back(key.at("values").get<std::vector<std::string>>());
    }
    for (const nlohmann::json& combination : json.at("combinations")) {
      plan.folders.push_back(combination.at("folder").get<std::string>());
      plan.combinations.push_back(combination.at("values").get<std::vector<std::string>>());
      // The folder names a place under DIR only: a hand-edited plan cannot point elsewhere.
      if (plan.combinations.back().size() != plan.keys.size() || plan.folders.back().find('/') != std::string::npos ||
          plan.folders.back().starts_with(".")) {
        throw std::runtime_error("combination " + plan.folders.back() + " does not match the keys");
      }
    }
    return plan;
  } catch (const std::exception& error) {
    throw config::ConfigError((dir / kPlanFile).string() + ": " + error.what());
  }
}

// The files every combination's run reads, loaded as `legbench run` loads them: an error here is
// the run's exit 2, found before any run starts.
void check_combination(const fs::path& folder, bool has_bench, int cycles) {
  const config::BenchConfig bench =
      has_bench ? config::load_bench_config(folder / "bench.yaml") : config::default_bench_config();
  const config::Scenario scenario = config::load_scenario(folder / "scenario.yaml", bench.drives);
  if (cycles > 0 && cycles * scenario.cycle_s > config::kMaxRunDuration_s) {
    throw config::ConfigError(fmt::format("--cycles {}: {} cycles of {:g} s last longer than a run may", cycles, cycles,
                                          scenario.cycle_s));
  }
  if (!bench.embedded()) {
    throw config::ConfigError((folder / "bench.yaml").string() + ": bus " + bench.bus +
                              ": a sweep runs on the embedded emulator (lockstep), not on a bus");
  }
  bench::check_bring_up(scenario, bench, bench::plan_bring_up(scenario, bench, bench::embedded_home_angles(scenario)));
}

std::vector<std::string> run_arguments(const std::string& program, const fs::path& folder, bool has_bench, int cycles,
                                       const std::vector<std::string>& faults) {
  std::vector<std::string> argv{program, "run", (folder / "scenario.yaml").string(), "--lockstep", "--no-dds", "--quiet",
                                "--out", folder.string()};
  if (has_bench) argv.insert(argv.end(), {"--config", (folder / "bench.yaml").string()});
  if (cycles > 0) argv.insert(argv.end(), {"--cycles", std::to_string(cycles)});
  for (const std::string& fault : faults) argv.insert(argv.end(), {"--fault", fault});
  return argv;
}

// Each --fault as `legbench run` reads it: a bad spec is exit 2 before anything is written or run.
void check_faults(const std::vector<std::string>& faults) {
  for (const std::string& text : faults) {
    try {
      emulator::parse_fault_spec(text);
    } catch (const emulator::FaultSpecError& error) {
      throw config::ConfigError(std::string("--fault ") + text + ": " + error.what());
    }
  }
}

// The tables and the map from the rows; the sweep's exit code from the verdicts.
int finish_sweep(const fs::path& dir, const SweepPlan& plan, const std::vector<SweepRow>& rows, bool quiet,
                 const std::string& timing) {
  std::string notes = timing.empty() ? "" : timing + "\n";
  std::string map_file;
  try {
    map_file = draw_sweep_map(dir, plan.map, plan.keys, plan.key_values, rows);
    notes += "\n![" + plan.map + "](" + map_file + ")\n";
  } catch (const std::exception& error) {
    notes += std::string("\n") + error.what() + ".\n";
    if (!quiet) std::fprintf(stderr, "legbench sweep: %s\n", error.what());
  }
  bench::write_file_atomically(dir / "sweep.csv", sweep_csv(plan.keys, rows));
  bench::write_file_atomically(dir / "sweep.md", sweep_markdown(plan.title, plan.keys, rows, notes));

  bool failed = false;
  bool incomplete = false;
  for (const SweepRow& row : rows) {
    failed = failed || row.verdict == "FAIL";
    incomplete = incomplete || row.verdict == "STOPPED" || row.verdict == "ERROR";
  }
  if (!quiet) {
    std::vector<std::string> headers = plan.keys;
    headers.insert(headers.end(), {"verdict", plan.map});
    TextTable table(headers);
    for (const SweepRow& row : rows) {
      std::vector<std::string> cells = row.values;
      cells.push_back(row.verdict);
      std::string figure = "-";
      for (const SweepCheck& check : row.checks) {
        if (check.name == plan.map && check.measured) figure = fmt::format("{:.4g}", *check.measured);
      }
      cells.push_back(figure);
      table.add_row(cells);
    }
    std::fprintf(stdout, "%s", table.render().c_str());
    if (!timing.empty()) std::fprintf(stdout, "%s\n", timing.c_str());
    std::fprintf(stdout, "%s\n", (dir / "sweep.md").string().c_str());
  }
  if (incomplete) return kExitSafeStop;
  return failed ? kExitAcceptanceFailed : kExitOk;
}

// Runs the combinations, `jobs` at a time; a SIGINT or SIGTERM stops the running ones (their own safe
// stop) and starts no more.
std::vector<SweepRow> run_combinations(const fs::path& dir, const SweepPlan& plan,
                                       const std::vector<std::vector<std::string>>& argvs, int jobs, bool quiet,
                                       StopSignals& signals) {
  struct Running {
    std::size_t index;
    std::unique_ptr<ChildProcess> child;
  };
  const std::size_t n = argvs.size();
  std::vector<std::optional<SweepRow>> rows(n);
  std::vector<Running> running;
  std::size_t next = 0;
  std::size_t finished = 0;
  std::size_t failed = 0;
  int stop_signal = 0;
  ProgressLine progress(quiet);
  const auto start = std::chrono::steady_clock::now();
  while (finished < n) {
    while (stop_signal == 0 && next < n && running.size() < static_cast<std::size_t>(jobs)) {
      const fs::path folder = dir / plan.folders[next];
      try {
        running.push_back({next, std::make_unique<ChildProcess>(argvs[next], folder / "stdout.txt", folder / "legbench.log")});
      } catch (const std::exception& error) {
        rows[next] = read_sweep_row(dir, plan.folders[next], plan.combinations[next], std::nullopt);
        rows[next]->verdict = "ERROR";
        rows[next]->note = error.what();
        ++finished;
      }
      ++next;
    }
    if (running.empty()) break;
    pollfd wait{signals.fd(), POLLIN, 0};
    if (::poll(&wait, 1, static_cast<int>(kPollTick.count())) > 0) {
      if (const int signal = signals.take(); signal != 0 && stop_signal == 0) {
        stop_signal = signal;
        for (const Running& r : running) ::kill(r.child->pid(), SIGTERM);
      }
    }
    for (auto it = running.begin(); it != running.end();) {
      const std::optional<ChildExit> exit = it->child->try_wait();
      if (!exit) {
        ++it;
        continue;
      }
      const std::string& folder = plan.folders[it->index];
      std::optional<int> code;
      if (exit->end_signal == 0 && exit->exit_code >= 0) {
        code = exit->exit_code;
        std::ofstream(dir / folder / kExitCodeFile) << *code << "\n";
      }
      SweepRow row = read_sweep_row(dir, folder, plan.combinations[it->index], code);
      if (exit->end_signal != 0) {
        row.verdict = "ERROR";
        row.note = "legbench run ended by " + signal_name(exit->end_signal) + " (" + folder + "/legbench.log)";
      } else if (row.verdict != "PASS" && row.verdict != "FAIL" && row.note.empty()) {
        row.note = "legbench run exit " + std::to_string(*code) + " (" + folder + "/legbench.log)";
      }
      failed += row.verdict == "PASS" ? 0 : 1;
      rows[it->index] = std::move(row);
      ++finished;
      it = running.erase(it);
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    progress.update(fmt::format("sweep {}/{} done, {} running, {} not passed  elapsed {:.1f} s", finished, n,
                                running.size(), failed, elapsed));
  }
  progress.finish();
  std::vector<SweepRow> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (!rows[i]) {
      rows[i] = read_sweep_row(dir, plan.folders[i], plan.combinations[i], std::nullopt);
      rows[i]->verdict = "ERROR";
      rows[i]->note = "not run: the sweep was stopped by " + signal_name(stop_signal);
    }
    out.push_back(std::move(*rows[i]));
  }
  return out;
}

int collect_sweep(const SweepOptions& options) {
  const fs::path dir = options.collect;
  SweepPlan plan = read_plan(dir);
  if (!options.map.empty()) plan.map = options.map;
  std::vector<SweepRow> rows;
  for (std::size_t i = 0; i < plan.folders.size(); ++i) {
    rows.push_back(read_sweep_row(dir, plan.folders[i], plan.combinations[i], std::nullopt));
  }
  return finish_sweep(dir, plan, rows, options.quiet, "");
}

int run_sweep(const SweepOptions& options) {
  if (!options.collect.empty()) {
    if (!options.scenario.empty() || !options.vary.empty() || options.plan) {
      throw config::ConfigError("--collect DIR builds the tables of a sweep that ran: no SCENARIO, --vary or --plan with it");
    }
    return collect_sweep(options);
  }
  if (options.scenario.empty()) throw config::ConfigError("a SCENARIO.yaml is needed (or --collect DIR)");
  if (options.vary.empty()) throw config::ConfigError("at least one --vary KEY=V1,V2,... is needed");
  StopSignals signals;  // before any child
  check_faults(options.faults);

  std::vector<SweepKey> keys;
  for (const std::string& text : options.vary) {
    keys.push_back(parse_vary(text));
    for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
      if (keys[i].key == keys.back().key) throw config::ConfigError("--vary " + keys[i].key + ": given twice");
    }
  }
  const SweepSources sources = read_sweep_sources(options.scenario, options.config, keys);
  SweepPlan plan;
  plan.map = options.map;
  plan.faults = options.faults;
  for (const SweepKey& key : keys) {
    plan.keys.push_back(key.key);
    plan.key_values.push_back(key.values);
  }
  plan.combinations = sweep_combinations(keys);
  // Every combination's files first: a key or value the files refuse stops the sweep here.
  std::vector<CombinationFiles> files;
  for (const auto& values : plan.combinations) {
    files.push_back(edit_combination(sources, keys, values));
    std::string folder = combination_folder(keys, values);
    if (folder.size() > 200) throw config::ConfigError("the combination folder " + folder + " is too long a name (> 200 bytes)");
    if (std::find(plan.folders.begin(), plan.folders.end(), folder) != plan.folders.end()) {
      throw config::ConfigError("two combinations make the same folder name " + folder + ": give values that differ in letters or digits");
    }
    plan.folders.push_back(std::move(folder));
  }
  const YAML::Node name = static_cast<const YAML::Node&>(sources.scenario)["name"];
  const std::string scenario_name = name && name.IsScalar() ? name.Scalar() : "scenario";
  plan.title = "Sweep of " + scenario_name + " over " + fmt::format("{}", fmt::join(plan.keys, ", "));
  if (!plan.faults.empty()) plan.title += fmt::format(" with --fault {}", fmt::join(plan.faults, ", --fault "));

  const fs::path dir = options.out.empty() ? fs::path("sweeps") / (scenario_name + "-" + utc_stamp()) : fs::path(options.out);
  std::error_code error;
  if (fs::exists(dir, error) && !fs::is_empty(dir, error)) {
    throw config::ConfigError(dir.string() + ": not empty (a sweep writes a folder of its own)");
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    const fs::path folder = dir / plan.folders[i];
    fs::create_directories(folder, error);
    if (error) throw config::ConfigError(folder.string() + ": cannot create: " + error.message());
    bench::write_file_atomically(folder / "scenario.yaml", files[i].scenario);
    if (files[i].bench) bench::write_file_atomically(folder / "bench.yaml", *files[i].bench);
    if (files[i].drives) bench::write_file_atomically(folder / "drives.yaml", *files[i].drives);
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    try {
      check_combination(dir / plan.folders[i], files[i].bench.has_value(), options.cycles);
    } catch (const config::ConfigError& e) {
      throw config::ConfigError("combination " + plan.folders[i] + ": " + e.what() + " (nothing was run; the files are in " +
                                dir.string() + ")");
    }
  }
  write_plan(dir, plan);

  if (options.plan) {
    for (std::size_t i = 0; i < files.size(); ++i) {
      std::string line;
      for (const std::string& word : run_arguments("legbench", dir / plan.folders[i], files[i].bench.has_value(), options.cycles, plan.faults)) {
        line += (line.empty() ? "" : " ") + shell_word(word);
      }
      std::fprintf(stdout, "%s\n", line.c_str());
    }
    return kExitOk;
  }
  // This same binary, whatever PATH holds: the runs are of the version that planned them.
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  std::vector<std::vector<std::string>> argvs;
  for (std::size_t i = 0; i < files.size(); ++i) {
    argvs.push_back(run_arguments(self, dir / plan.folders[i], files[i].bench.has_value(), options.cycles, plan.faults));
  }
  const int jobs = options.jobs > 0 ? options.jobs : cpu_count();
  const auto start = std::chrono::steady_clock::now();
  const std::vector<SweepRow> rows = run_combinations(dir, plan, argvs, jobs, options.quiet, signals);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string timing = fmt::format("{} runs, {} at a time, in {:.1f} s.", rows.size(), jobs, wall_s);
  return finish_sweep(dir, plan, rows, options.quiet, timing);
}

}  // namespace

void register_sweep_command(CLI::App& app, CommandContext& context) {
  auto options = std::make_shared<SweepOptions>();
  CLI::App* sweep = app.add_subcommand(
      "sweep", "Run a scenario over every combination of some of its values (cadence, load, drive data): one "
               "lockstep run on the embedded emulator per combination, several at a time, then one table of "
               "every run's checks and a map of one check over the keys.");
  sweep->add_option("scenario", options->scenario, "Scenario file (YAML), e.g. scenarios/acceptance_gait.yaml")
      ->type_name("SCENARIO.yaml");
  sweep->add_option("--vary", options->vary,
                    "A key and its values (repeatable): KEY=V1,V2,... Keys are dotted paths: into the scenario "
                    "(hip.load_mass_kg, contact.treadmill_speed_mps, parameters.masses_kg.1 for a list's item); "
                    "bench.KEY into the bench file (bench.limits.following_error_stop_deg); a key starting with a "
                    "drive data section (drives., motors., gearheads., encoders., linkages.) into the drive data "
                    "(drives.knee.output_current_limit_A); stride_s time-scales the whole scenario to that cycle "
                    "(cycle_s, every via-point time, the belt speed). A value is YAML: 1.2, csp, [1.7,1.3,1.3]")
      ->type_name("KEY=V1,V2")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sweep->add_option("--cycles", options->cycles, "Gait cycles of each run instead of the scenario's")
      ->check(CLI::Range(1, 100000))
      ->type_name("N");
  sweep->add_option("--jobs", options->jobs, "Runs at a time (default: the CPUs this process may use)")
      ->check(CLI::Range(1, 256))
      ->type_name("N");
  sweep->add_option("--out", options->out,
                    "The sweep's folder, new or empty (default: sweeps/<scenario>-<UTC time>/)")
      ->type_name("DIR");
  sweep->add_option("--config", options->config, "Bench configuration the runs start from (embedded bus only)")
      ->type_name("BENCH.yaml");
  sweep->add_option("--fault", options->faults,
                    "Inject a fault into every run's embedded emulator (repeatable), as `legbench run --fault`: "
                    "JOINT:KIND[@TIME_s], e.g. knee:following-error@3")
      ->type_name("SPEC")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sweep->add_option("--map", options->map, "The check drawn over the keys (one key: a line; two: a heat map)")
      ->capture_default_str()
      ->type_name("CHECK");
  sweep->add_flag("--plan", options->plan,
                  "Write the combinations' files and print one `legbench run` command line per combination "
                  "(to run elsewhere), instead of running them");
  sweep->add_option("--collect", options->collect,
                    "Build sweep.csv, sweep.md and the map from the run folders of a planned sweep")
      ->type_name("DIR");
  sweep->add_flag("--quiet", options->quiet, "No progress and no table on the terminal (the files stay)");
  sweep->footer(
      "Examples:\n"
      "  legbench sweep scenarios/natural_gait.yaml --vary stride_s=1.1,1.2,1.3,1.4 --vary hip.load_mass_kg=5,10\n"
      "      8 runs; sweeps/natural_gait-<UTC time>/sweep.md, a heat map of the knee's duty\n"
      "  legbench sweep scenarios/acceptance_gait.yaml --vary drives.knee.output_current_limit_A=8.52,19 --cycles 2\n"
      "      the drive data's current limit of the knee\n"
      "  legbench sweep scenarios/acceptance_gait.yaml --vary stride_s=1.2,1.3 --out big --plan > runs.sh\n"
      "      then run the lines of runs.sh on other machines (the folders shared), and\n"
      "  legbench sweep --collect big\n"
      "      builds the tables from the run folders they left\n"
      "  legbench sweep scenarios/acceptance_gait.yaml --vary hip.load_mass_kg=5,10 --fault knee:over-temperature@4\n"
      "      the same fault in every run: which loads the drive's recovery survives\n"
      "\n"
      "DIR holds one folder per combination, named key=value,key=value (characters other than letters,\n"
      "digits and . _ + - as _), with the edited scenario.yaml (bench.yaml, drives.yaml), the run folder\n"
      "`legbench run --lockstep --no-dds` made, its log and exit code; and sweep.json (the plan),\n"
      "sweep.csv (the keys, verdict, exit_code, each check's measured value; empty: not judged),\n"
      "sweep.md and sweep_CHECK.png. Every combination's files are loaded before the first run starts.\n"
      "Exit status: 0 every run passed, 1 a run failed a check, 2 bad input (a key the file does not have,\n"
      "a value of another kind: nothing is run), 3 a run could not be completed (safe stop, crash, stopped).");
  sweep->callback([options, &context] { context.exit_code = run_sweep(*options); });
}

}  // namespace legbench::commands
