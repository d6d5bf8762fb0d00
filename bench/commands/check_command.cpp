// `legbench check DIR`: judges a recorded run again — a DDS recording of `legbench record` or a run
// folder of `legbench run` — from its samples.csv, events.log and scenario.yaml, with the daemon's own
// statistics and acceptance code (bench/report/judge_recording.h, acceptance.h), and compares the result
// with the daemon's verdict check by check.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include <legbench/bench/commands/command.h>
#include <legbench/bench/commands/recorded_run.h>
#include <legbench/bench/config/bench_config.h>
#include <legbench/bench/config/config_error.h>
#include <legbench/bench/config/scenario.h>
#include <legbench/bench/run/acceptance.h>
#include <legbench/bench/run/events_log.h>
#include <legbench/bench/run/measured_quantities.h>
#include <legbench/bench/report/judge_recording.h>
#include <legbench/bench/report/samples_table.h>
#include <legbench/bench/report/verdict_text.h>

namespace legbench::commands {

namespace {

namespace fs = std::filesystem;
using telemetry::CheckState;

// Only `legbench check` answers this, so it is not among the shared exit codes of command.h.
constexpr int kExitDisagreesWithDaemon = 4;

// Two measurements agree when they differ by at most this: samples.csv holds 9 significant digits
// (the daemon judged the unrounded values) and the scenario time 1 us.
constexpr double kRelativeTolerance = 1e-5;
constexpr double kAbsoluteTolerance = 1e-6;

struct CheckOptions {
  std::string dir;
  std::string config;
};

bool same_measurement(double a, double b) {
  if (a == b) return true;  // also both infinite
  if (std::isnan(a) && std::isnan(b)) return true;
  return std::abs(a - b) <= kAbsoluteTolerance + kRelativeTolerance * std::max(std::abs(a), std::abs(b));
}

// Checks that daemons before them did not judge: missing from an older recording's verdict, they are a
// note, not a difference (the verdict still has to agree).
constexpr std::array<std::string_view, 2> kChecksNewerThanSomeRecordings{"model_check_coverage", "late_tpdos"};

// What each joint's drive measures, as the recording says (bench/run/measured_quantities.h): the run
// folder's profiles and features-off lines, the "profile" warnings of the events (a DDS recording's only
// word on it), and for a recording without profiles those of the bench file given. A quantity the run
// did not measure has no check here either, as the run had none; one note per joint says so.
void take_what_the_drives_measured(bench::RunStatistics& statistics, const RecordedRun& run,
                                   const std::vector<bench::LoggedEvent>& events, const config::BenchConfig* given,
                                   std::vector<std::string>& notes) {
  bench::MeasuredQuantities measured;
  for (int j = 0; j < plant::kJointCount; ++j) {
    if (run.profiles) {
      measured.take_profile(j, (*run.profiles)[static_cast<std::size_t>(j)]);
    } else if (given != nullptr) {
      measured.take_profile(j, given->node_settings[static_cast<std::size_t>(j)].profile);
    }
  }
  for (const std::string& line : run.features_off) measured.take_feature_off_line(line);
  for (const bench::LoggedEvent& event : events) {
    if (event.source == "profile") measured.take_feature_off_line(event.text);
  }
  statistics.current_measured = measured.current;
  statistics.temperature_measured = measured.temperature;
  for (std::size_t j = 0; j < plant::kJointCount; ++j) {
    const bool current = measured.current[j];
    const bool temperature = measured.temperature[j];
    if (current && temperature) continue;
    const std::string what = !current && !temperature ? "the motor current and temperature"
                             : !current               ? "the motor current"
                                                      : "the motor temperature";
    notes.push_back(fmt::format("{}: its drive did not measure {} (the run's drive profile and features off): no "
                                "check of it, as the run had none",
                                plant::kJointNames[j], what));
  }
}

// The daemon's check of this name, if its verdict has one.
const DaemonCheck* daemon_check(const DaemonVerdict& daemon, std::string_view name) {
  const auto it = std::find_if(daemon.checks.begin(), daemon.checks.end(), [&](const DaemonCheck& c) { return c.name == name; });
  return it == daemon.checks.end() ? nullptr : &*it;
}

// What only the daemon knew of its recording, which no file of the recording shows: what its run folder
// could not write (recording_complete: rows, lines, files lost) and that it could not read its
// samples.csv back to judge it (recording_judged). Taken from its verdict into the statistics, so that
// this check's verdict holds them as the daemon's does; each said in a note. Returns whether the daemon
// judged its recording.
bool take_daemon_only_facts(bench::RunStatistics& statistics, const DaemonVerdict& daemon, std::vector<std::string>& notes) {
  if (const DaemonCheck* complete = daemon_check(daemon, "recording_complete")) {
    statistics.recording_write_failed = complete->state != CheckState::passed;
    statistics.recording_lost = complete->measured > 0.0 ? static_cast<std::uint64_t>(std::llround(complete->measured)) : 0;
    notes.push_back(fmt::format("recording_complete: the daemon's (its run folder lost {:.0f} items, which no recording "
                                "can show): taken from its verdict",
                                complete->measured));
  }
  if (daemon_check(daemon, "recording_judged") == nullptr) return true;
  statistics.recording_unjudged = true;
  notes.push_back("recording_judged: the daemon could not read its recording back to judge it (taken from its verdict); "
                  "the checks from the recording are left out here too, and judged below from it as it is now");
  return false;
}

// A daemon before the not-judged state (its file has no `state`) judged as passed or failed what it
// had not measured (telemetry loss without DDS, a temperature never read as 0 degC): where this check
// finds nothing to judge, the daemon's state is a note, not a difference.
bool judged_by_an_older_daemon_only(const bench::AcceptanceCheck& mine, const DaemonCheck& theirs) {
  return !mine.judged() && !theirs.stated && theirs.state != CheckState::not_judged;
}

// The daemon's verdict had it not judged what this check does not (judged_by_an_older_daemon_only).
bool daemon_verdict_without_the_unmeasured(const bench::AcceptanceVerdict& here, const DaemonVerdict& daemon) {
  std::vector<bench::AcceptanceCheck> as_now;
  for (const DaemonCheck& theirs : daemon.checks) {
    CheckState state = theirs.state;
    for (const bench::AcceptanceCheck& mine : here.checks) {
      if (mine.name == theirs.name && judged_by_an_older_daemon_only(mine, theirs)) state = CheckState::not_judged;
    }
    as_now.push_back({theirs.name, theirs.measured, theirs.limit, "", state});
  }
  return bench::verdict_passed(as_now);
}

std::size_t not_judged_by(const DaemonVerdict& daemon) {
  return static_cast<std::size_t>(std::count_if(daemon.checks.begin(), daemon.checks.end(),
                                                [](const DaemonCheck& c) { return c.state == CheckState::not_judged; }));
}

// Where this check and the daemon's verdict differ, one sentence each; `notes` gets what an older
// daemon could not have judged.
std::vector<std::string> differences(const bench::AcceptanceVerdict& here, const DaemonVerdict& daemon,
                                     std::vector<std::string>& notes) {
  std::vector<std::string> out;
  for (const bench::AcceptanceCheck& mine : here.checks) {
    const auto theirs = std::find_if(daemon.checks.begin(), daemon.checks.end(),
                                     [&](const DaemonCheck& c) { return c.name == mine.name; });
    if (theirs == daemon.checks.end()) {
      const bool newer = std::find(kChecksNewerThanSomeRecordings.begin(), kChecksNewerThanSomeRecordings.end(),
                                   mine.name) != kChecksNewerThanSomeRecordings.end();
      if (newer) {
        notes.push_back(mine.name + ": judged here only (the recording's daemon predates this check)");
      } else {
        out.push_back(mine.name + ": judged here, not by the daemon");
      }
      continue;
    }
    if (judged_by_an_older_daemon_only(mine, *theirs)) {
      notes.push_back(fmt::format("{}: not judged here (nothing measured); the recording's daemon predates the "
                                  "not-judged state and said {} (measured {:.9g})",
                                  mine.name, bench::check_state_text(theirs->state), theirs->measured));
    } else if (theirs->state != mine.state) {
      out.push_back(fmt::format("{}: {} here, {} by the daemon (measured {} here, {} by the daemon)", mine.name,
                                bench::check_state_text(mine.state), bench::check_state_text(theirs->state),
                                mine.judged() ? fmt::format("{:.9g}", mine.measured) : "nothing",
                                theirs->state != CheckState::not_judged ? fmt::format("{:.9g}", theirs->measured) : "nothing"));
    } else if (mine.judged() && !same_measurement(mine.measured, theirs->measured)) {
      out.push_back(fmt::format("{}: measured {:.9g} {} here, {:.9g} by the daemon", mine.name, mine.measured, mine.unit,
                                theirs->measured));
    }
    if (!same_measurement(mine.limit, theirs->limit)) {
      out.push_back(fmt::format("{}: limit {:.9g} here, {:.9g} by the daemon (another scenario?)", mine.name, mine.limit,
                                theirs->limit));
    }
  }
  for (const DaemonCheck& theirs : daemon.checks) {
    const bool judged_here = std::any_of(here.checks.begin(), here.checks.end(),
                                         [&](const bench::AcceptanceCheck& c) { return c.name == theirs.name; });
    if (!judged_here) out.push_back(theirs.name + ": judged by the daemon, not here");
  }
  if (here.passed != daemon.passed) {
    const std::string both = fmt::format("verdict: {} here, {} by the daemon", bench::verdict_text(here),
                                         bench::verdict_text(daemon.passed, not_judged_by(daemon)));
    if (daemon_verdict_without_the_unmeasured(here, daemon) == here.passed) {
      notes.push_back(both + ", for checks it judged on nothing (an older daemon, see above)");
    } else {
      out.push_back(both);
    }
  }
  return out;
}

int run_check(const CheckOptions& options) {
  const RecordedRun run = load_recorded_run(options.dir);
  const config::Scenario scenario = config::load_scenario(run.scenario_yaml);
  // The drive data (nominal currents, the trains the model check predicts through): the daemon's, which
  // is the built-in set unless the run had a bench file.
  const config::BenchConfig bench =
      options.config.empty() ? config::default_bench_config() : config::load_bench_config(options.config);
  const bench::SamplesTable samples = bench::SamplesTable::read_csv(run.samples_csv);
  const std::vector<bench::LoggedEvent> events = bench::read_events_log(run.events_log);

  bench::RunStatistics statistics;
  std::vector<std::string> notes;
  take_what_the_drives_measured(statistics, run, events, options.config.empty() ? nullptr : &bench, notes);
  const bool daemon_judged = take_daemon_only_facts(statistics, run.daemon, notes);
  const std::optional<double> safe_stop_s = bench::safe_stop_time_s(events);
  bench::ModelCheckResult model;
  // The recording judged as it is now, when the daemon could not judge it (else the verdict itself).
  bench::RunStatistics judged_now;
  try {
    bench::recount_loop_statistics(statistics, samples, safe_stop_s);
    judged_now = statistics;
    judged_now.recording_unjudged = false;
    model = bench::judge_recording(daemon_judged ? statistics : judged_now, samples, scenario, bench.drives);
  } catch (const std::out_of_range& error) {
    throw config::ConfigError(run.samples_csv.string() + ": " + error.what());
  }
  for (bench::RunStatistics* s : {&statistics, &judged_now}) {
    s->faults = bench::count_faults(events);
    s->overruns = run.overruns;
    s->wakeup_latency_p999_s = run.wakeup_latency_p999_us * 1e-6;
    s->telemetry_loss = run.telemetry_loss;
  }
  const bench::RunFacts facts{.planned_gait_cycles = run.planned_gait_cycles,
                              .safe_stopped = run.safe_stopped.value_or(safe_stop_s.has_value()),
                              .real_time = !run.lockstep,
                              .telemetry_published = run.telemetry_published};
  const bench::AcceptanceVerdict verdict = bench::evaluate_acceptance(scenario.acceptance, statistics, facts);

  const bool recording = run.kind == RecordedRunKind::dds_recording;
  std::printf("Check of %s (%s %s): %s\n", run.run_id.c_str(), recording ? "DDS recording" : "run folder",
              run.dir.string().c_str(), bench::verdict_text(verdict).c_str());
  std::printf("  scenario %s, %s, %zu rows, %zu events, model check over %zu rows\n", scenario.name.c_str(),
              run.lockstep ? "lockstep" : "real time", samples.rows(), events.size(), model.samples);
  if (safe_stop_s) std::printf("  SAFE STOP at %.6f s (the supervisor's event)\n", *safe_stop_s);
  for (const std::string& note : run.notes) std::printf("  note: %s\n", note.c_str());
  std::printf("\nChecks\n");
  // The daemon's summary's layout (bench/report/run_report.cpp, summary_text).
  const auto print_check = [](const bench::AcceptanceCheck& c) {
    const std::string measured = c.judged() ? fmt::format("{:.6g}", c.measured) : "-";
    std::printf("  %-34s %12s %-8s limit %-10.6g %s\n", c.name.c_str(), measured.c_str(), c.unit.c_str(), c.limit,
                bench::check_state_text(c.state));
  };
  for (const bench::AcceptanceCheck& c : verdict.checks) print_check(c);
  if (!daemon_judged) {
    const bench::AcceptanceVerdict now = bench::evaluate_acceptance(scenario.acceptance, judged_now, facts);
    std::printf("\nThe recording as it is now (the daemon could not judge it; not compared): %s\n",
                bench::verdict_text(now).c_str());
    for (const bench::AcceptanceCheck& c : now.checks) print_check(c);
  }
  const std::vector<std::string> found = differences(verdict, run.daemon, notes);
  std::printf("\n");
  for (const std::string& note : notes) std::printf("note: %s\n", note.c_str());
  if (found.empty()) {
    std::printf("agrees with the daemon (%zu checks, verdict %s, %s)\n", verdict.checks.size(),
                bench::verdict_text(verdict).c_str(), run.daemon.file.string().c_str());
  } else {
    std::printf("DISAGREES with the daemon (%s):\n", run.daemon.file.string().c_str());
    for (const std::string& difference : found) std::printf("  %s\n", difference.c_str());
  }
  std::fflush(stdout);
  if (!found.empty()) return kExitDisagreesWithDaemon;
  return verdict.passed ? kExitOk : kExitAcceptanceFailed;
}

}  // namespace

void register_check_command(CLI::App& app, CommandContext& context) {
  auto options = std::make_shared<CheckOptions>();
  CLI::App* check = app.add_subcommand(
      "check", "Judge a recorded run again, independently of the daemon, and compare with the daemon's verdict: a DDS "
               "recording (`legbench record`) or a run folder (`legbench run`).");
  check->add_option("dir", options->dir, "The run's folder: RECORDING_DIR/RUN_ID/ or a run folder of `legbench run`")
      ->required()
      ->type_name("DIR");
  check->add_option("--config", options->config,
                    "The bench file the run was made with (its drive data, and for a recording that does not say "
                    "them its drive profiles); default: the built-in drives, as the daemon without --config")
      ->type_name("BENCH.yaml");
  check->footer(
      "Examples:\n"
      "  legbench check recordings/acceptance_gait-20261214T030000Z-4242\n"
      "      a DDS recording: the rows, the events, the daemon's verdict (acceptance.json)\n"
      "  legbench check runs/20261214T030000Z-acceptance_gait\n"
      "      the daemon's own run folder (its report's verdict)\n"
      "\n"
      "From samples.csv, events.log and scenario.yaml it counts what the daemon's loop counts (following error\n"
      "over the gait, current, gait cycles, faults) and computes what the daemon computes from its recording\n"
      "(motor duty, stance force, the model check); overruns, wake-up latency and the plan come from the last\n"
      "RunStatus (a recording) or the report (a run folder), telemetry loss from the seq gaps the recorder saw\n"
      "(a recording) or the report's count; what the drives could not measure (a cia402 drive's current and\n"
      "temperature, an optional object missing) from the run folder's features_off and profiles or the events'\n"
      "profile warnings, so that their checks are left out as the run left them out; what only the daemon knew\n"
      "of its recording, what its run folder lost (recording_complete) and that it could not read it back\n"
      "(recording_judged), from its verdict, noted. Then\n"
      "the verdict, and check by check: the same state (ok, FAILED, not judged) and the measured value within 1e-5\n"
      "(relative) + 1e-6; a check not judged here that a daemon from before the not-judged state judged on nothing\n"
      "is a note.\n"
      "Exit status: 0 the run passes and the daemon agrees; 1 the run fails and the daemon agrees; 2 bad\n"
      "input (a missing or malformed file, named); 4 the check disagrees with the daemon (the differences listed).");
  check->callback([options, &context] { context.exit_code = run_check(*options); });
}

}  // namespace legbench::commands
