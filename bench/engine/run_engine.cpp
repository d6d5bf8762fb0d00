// RunEngine: see run_engine.h. The order of the steps is the run's contract (docs/run.md): telemetry
// before the bus, the run folder only once nothing can refuse the run, the verdict over everything the
// recording holds, summary.json last but one.

#include <legbench/bench/engine/run_engine.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <legbench/bench/commands/command.h>
#include <legbench/bench/config/bench_config.h>
#include <legbench/bench/config/config_error.h>
#include <legbench/bench/config/drive_data.h>
#include <legbench/bench/config/leg_parameters_yaml.h>
#include <legbench/bench/engine/run_folder.h>
#include <legbench/bench/engine/run_progress.h>
#include <legbench/bench/report/gnuplot.h>
#include <legbench/bench/report/html_report.h>
#include <legbench/bench/report/judge_recording.h>
#include <legbench/bench/report/model_check.h>
#include <legbench/bench/report/run_figures.h>
#include <legbench/bench/report/run_report.h>
#include <legbench/bench/report/samples_table.h>
#include <legbench/bench/report/verdict_text.h>
#include <legbench/bench/run/acceptance.h>
#include <legbench/bench/run/bench_loop.h>
#include <legbench/bench/run/bring_up_check.h>
#include <legbench/bench/run/bus_log.h>
#include <legbench/bench/run/drive_setup.h>
#include <legbench/bench/run/embedded_bench.h>
#include <legbench/bench/run/recording_health.h>
#include <legbench/bench/run/run_recorder.h>
#include <legbench/bench/telemetry/cyclone_config.h>
#include <legbench/bench/telemetry/dds_publisher.h>
#include <legbench/bench/telemetry/telemetry_queue.h>
#include <legbench/bench/timing/cycle_stats.h>
#include <legbench/bench/timing/lockstep_clock.h>
#include <legbench/bench/timing/realtime_clock.h>
#include <legbench/bench/timing/realtime_setup.h>
#include <legbench/drivers/can/bus_error.h>
#include <legbench/drivers/can/bus_url.h>
#include <legbench/drivers/master/bus_clock.h>
#include <legbench/drivers/master/canopen_master.h>
#include <legbench/drivers/master/drive_control.h>

namespace legbench::engine {

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using commands::kExitAcceptanceFailed;
using commands::kExitBadInput;
using commands::kExitOk;
using commands::kExitSafeStop;

constexpr std::size_t kContactFeedCapacity = 1024;

std::string utc_stamp(std::time_t t, const char* format) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[64];
  std::strftime(text, sizeof text, format, &tm);
  return text;
}

// A stop asked for through RunControl becomes the loop's stop request, taken by a thread of its own.
class StopWatcher {
 public:
  StopWatcher(const RunControl& control, bench::BenchLoop& loop) {
    thread_ = std::thread([this, &control, &loop] {
      bool passed_on = false;
      while (!done_.load()) {
        if (!passed_on && control.stop_requested()) {
          loop.request_stop();
          passed_on = true;
        }
        std::this_thread::sleep_for(20ms);
      }
    });
  }
  ~StopWatcher() {
    done_.store(true);
    thread_.join();
  }
  StopWatcher(const StopWatcher&) = delete;
  StopWatcher& operator=(const StopWatcher&) = delete;

 private:
  std::atomic<bool> done_{false};
  std::thread thread_;
};

// What is judged from the run's own recording: the motor duty and stance force
// (bench/report/recorded_statistics.h) and the model check (bench/report/model_check.h); a run with no gait
// in it (a safe stop before) has no model check. A recording that cannot be judged is a failed check
// (recording_judged), never checks left out; a model_check.csv that cannot be written is a loss of the
// recording (recording_complete).
void model_check_into(bench::RunStatistics& statistics, const fs::path& run_dir, const config::Scenario& scenario,
                      const config::BenchConfig& bench, bench::RecordingHealth& health) {
  bench::ModelCheckResult check;
  std::optional<bench::SamplesTable> samples;
  try {
    samples = bench::SamplesTable::read_csv(run_dir / "samples.csv");
    // The same code as `legbench check`'s, so that a recording is judged as the daemon judges.
    check = bench::judge_recording(statistics, *samples, scenario, bench.drives);
  } catch (const std::exception& error) {
    spdlog::error("the recording could not be judged (motor duty, temperatures, stance force, model check): {}", error.what());
    statistics.recording_unjudged = true;
    return;
  }
  if (check.samples == 0) return;
  try {
    bench::write_model_check_csv(run_dir / "model_check.csv", *samples, check);
  } catch (const std::exception& error) {
    spdlog::error("{}", error.what());
    health.report("model_check.csv", 0, "file", error.what());
  }
  spdlog::info("model check over {} cycles: torque residual RMS {:.3f} / {:.3f} / {:.3f} N m, peak {:.3f} / {:.3f} / {:.3f} N m, "
               "peak reported {:.3f} / {:.3f} / {:.3f} N m", check.samples, check.rms_residual_Nm[0], check.rms_residual_Nm[1],
               check.rms_residual_Nm[2], check.peak_residual_Nm[0], check.peak_residual_Nm[1], check.peak_residual_Nm[2],
               check.peak_reported_Nm[0], check.peak_reported_Nm[1], check.peak_reported_Nm[2]);
}

// The figures into the run folder; each one the run should have and did not get whole (gnuplot failed,
// a full disk cut it short) is a loss of the recording. No gnuplot at all is a note, not a loss.
void draw_figures_into(bench::RunSummary& summary, const fs::path& run_dir, const bench::FigureOptions& options,
                       bench::RecordingHealth& health) {
  const auto gnuplot = bench::find_gnuplot();
  if (!gnuplot) {
    summary.figures_note = "No figures: gnuplot is not installed (Debian package gnuplot-nox).";
    return;
  }
  std::string why = "not drawn whole";
  try {
    summary.figures = bench::draw_run_figures(*gnuplot, run_dir, options);
  } catch (const std::exception& error) {
    summary.figures_note = std::string("The figures could not be drawn: ") + error.what() + ".";
    why = error.what();
    spdlog::warn("{}", summary.figures_note);
  }
  for (const bench::RunFigure& wanted : bench::run_figure_list(options)) {
    const bool drawn = std::any_of(summary.figures.begin(), summary.figures.end(),
                                   [&](const bench::RunFigure& f) { return f.file == wanted.file; });
    if (!drawn) health.report(wanted.file, 0, "file", why);
  }
}

// What the recording lost, into the statistics the verdict is made of.
void recording_losses_into(bench::RunStatistics& statistics, const bench::RunRecorder& recorder,
                           const bench::RecordingHealth& health) {
  statistics.recording_lost = recorder.lost() + health.items_lost();
  statistics.recording_write_failed = health.failed();
}

// A run the bench refused before any drive was enabled (exit 2: bus load, identity, a drive that does
// not boot) moved nothing: its folder goes, as docs/run.md promises; a run that got further keeps it.
bool refused_before_enable(const bench::LoopOutcome& outcome) {
  if (outcome.setup_error.empty()) return false;
  return std::none_of(outcome.phases.begin(), outcome.phases.end(), [](const bench::PhaseSpan& p) {
    return p.phase == bench::RunPhase::enable || p.phase == bench::RunPhase::ramp || p.phase == bench::RunPhase::load ||
           p.phase == bench::RunPhase::gait || p.phase == bench::RunPhase::rest || p.phase == bench::RunPhase::disable;
  });
}

}  // namespace

RunEngine::RunEngine(RunSpec spec)
    : spec_(std::move(spec)),
      scenario_(config::parse_scenario(spec_.scenario_text, spec_.scenario_source, config::default_drive_data())) {
  const config::BenchConfig& bench = spec_.bench;
  if (spec_.cycles > 0 && spec_.cycles * scenario_.cycle_s > config::kMaxRunDuration_s) {
    throw config::ConfigError("--cycles " + std::to_string(spec_.cycles) + ": " + std::to_string(spec_.cycles) +
                              " cycles of " + fmt::format("{:g}", scenario_.cycle_s) + " s last longer than a run may (" +
                              fmt::format("{:g}", config::kMaxRunDuration_s / 3600.0) + " h)");
  }
  if (!bench.embedded() && !spec_.faults.empty()) {
    throw config::ConfigError("--fault: faults are injected into the embedded emulator; with --bus " + bench.bus +
                              " there is none (inject them with `legbench emulate` or the hub's control channel)");
  }
  if (spec_.lockstep && bench.bus.rfind("socketcan:", 0) == 0) {
    throw config::ConfigError("--lockstep: real drives on " + bench.bus + " run in real time; lockstep needs emulated drives");
  }
  if (!bench.embedded() && !spec_.plant_text.empty()) {
    throw config::ConfigError("--plant: changes the embedded emulator's leg; with --bus " + bench.bus + " there is none");
  }
  // A scenario the bench cannot bring up (a start pose beyond a joint's range, a ground the lifted foot
  // does not clear, a belt too fast) is refused here, before the bus is opened (bench/run/bring_up_check.h).
  bench::check_bring_up(scenario_, bench,
                        bench::plan_bring_up(scenario_, bench,
                                             bench.embedded() ? bench::embedded_home_angles(scenario_)
                                                              : plant::JointVector::Zero()));
  emulated_leg_ = spec_.plant_text.empty()
                      ? scenario_.parameters
                      : config::parse_leg_overrides(spec_.plant_text, spec_.plant_source, scenario_.parameters, bench.drives);
  for (const std::string& text : spec_.faults) {
    try {
      faults_.push_back(emulator::parse_fault_spec(text));
    } catch (const std::exception& error) {
      throw config::ConfigError(std::string("--fault ") + text + ": " + error.what());
    }
  }
}

RunResult RunEngine::run(RunControl& control) {
  if (ran_) throw std::logic_error("RunEngine::run: a run engine runs once");
  ran_ = true;
  const config::BenchConfig& bench = spec_.bench;
  const auto wall_start = std::chrono::steady_clock::now();
  const std::time_t started = std::time(nullptr);
  RunResult result;
  const std::string run_id = (spec_.run_id_prefix.empty() ? scenario_.name : spec_.run_id_prefix) + "-" + utc_stamp(started, "%Y%m%dT%H%M%SZ") + "-" + std::to_string(::getpid());

  // Telemetry first: late joiners of the dashboard see the run from its start.
  std::unique_ptr<telemetry::TelemetryQueue> queue;
  std::unique_ptr<telemetry::DdsPublisher> publisher;
  if (!!spec_.dds) {
    const telemetry::CycloneConfig dds = telemetry::ensure_cyclone_config();
    spdlog::debug("CYCLONEDDS_URI={}", dds.uri);
    // Lockstep waits for the DDS writer (and through it for a slow reliable reader) instead of
    // dropping samples; real time never waits (bench/telemetry/dds_topics.h).
    telemetry::TelemetryQueueOptions queue_options;
    if (spec_.lockstep) queue_options.loop_wait_for_space = std::chrono::seconds(1);
    queue = std::make_unique<telemetry::TelemetryQueue>(queue_options);
    publisher = std::make_unique<telemetry::DdsPublisher>(
        *queue, telemetry::DdsPublisherOptions{.domain_id = static_cast<std::uint32_t>(spec_.domain), .run_id = run_id,
                                                     .security = spec_.security});
    publisher->start();
    // Once, for recordings: what `legbench check` needs to judge the run without the daemon.
    telemetry::RunInfoSample info;
    info.bench = bench.bench;
    info.scenario = scenario_.name;
    info.set_scenario_yaml(spec_.scenario_text);
    info.lockstep = spec_.lockstep;
    info.period_s = static_cast<double>(bench.sync_period_ms) * 1e-3;
    info.legbench_version = LEGBENCH_VERSION;
    queue->post(info);
  }

  bench::ContactFeed contact(kContactFeedCapacity);
  std::unique_ptr<bench::EmbeddedBench> embedded;
  std::string bus_url = bench.bus;
  if (bench.embedded()) {
    embedded = std::make_unique<bench::EmbeddedBench>(scenario_, emulated_leg_, bench, spec_.lockstep, faults_, &contact);
    bus_url = embedded->bus_url();
  }
  std::unique_ptr<can::Bus> bus;
  try {
    bus = can::open_bus(bus_url);
  } catch (const can::BusError& error) {
    throw config::ConfigError(error.what());
  }

  // The run folder once everything that can refuse the run before it starts has had its say (the
  // files, the bus), so that a refused run leaves no half-made folder behind.
  const fs::path run_dir = make_run_folder(spec_.out, utc_stamp(started, "%Y%m%dT%H%M%SZ") + "-" + scenario_.name);
  spdlog::info("run {}: scenario {} on {} ({}), modes {}/{}/{}, folder {}", run_id, scenario_.name,
               bench.embedded() ? "the embedded emulator" : bench.bus, spec_.lockstep ? "lockstep" : "real time",
               config::to_string(scenario_.control.modes[0]), config::to_string(scenario_.control.modes[1]),
               config::to_string(scenario_.control.modes[2]), run_dir.string());
  result.run_id = run_id;
  result.run_dir = run_dir;
  if (control.on_started) control.on_started(run_id, run_dir);
  // The bus's candump log, on a connection of its own (a log that cannot be made is worth a warning,
  // not the run).
  // Every writer of the folder reports what it could not write here: the loop stops the leg at the first
  // failure (supervisor: recording_failed), and the verdict and the report say what was lost.
  bench::RecordingHealth health;
  {
    // copy_file would leave a cut copy behind on a full disk: the text goes through the atomic writer.
    try {
      bench::write_file_atomically(run_dir / "scenario.yaml", spec_.scenario_text);
    } catch (const std::exception& error) {
      health.report("scenario.yaml", 0, "file", error.what());
    }
  }
  std::unique_ptr<bench::BusLog> bus_log;
  try {
    bus_log = std::make_unique<bench::BusLog>(can::open_bus(bus_url), run_dir / "bus.log", bench::log_interface_name(bench.bus),
                                              &health);
  } catch (const std::exception& error) {
    spdlog::warn("no bus log: {}", error.what());
  }

  std::unique_ptr<master::BusClock> bus_clock;
  std::unique_ptr<timing::LoopClock> loop_clock;
  const auto period = std::chrono::milliseconds(bench.sync_period_ms);
  if (spec_.lockstep) {
    bus_clock = std::make_unique<master::LockstepBusClock>();
    loop_clock = std::make_unique<timing::LockstepClock>(period);
  } else {
    bus_clock = std::make_unique<master::SteadyBusClock>();
  }
  master::CanopenMaster master(*bus, *bus_clock, bench::master_config(bench, scenario_.control, spec_.lockstep,
                                                                         /*drives_in_process=*/embedded != nullptr));
  std::vector<std::unique_ptr<master::Cia402Drive>> drives;
  for (int j = 0; j < plant::kJointCount; ++j) {
    drives.push_back(std::make_unique<master::Cia402Drive>(
        master, *canopen::NodeId::from(static_cast<unsigned>(bench.nodes[j])), bench::drive_config(bench, scenario_.control, j)));
  }

  std::mutex notable_mutex;
  std::vector<std::string> notable;
  bench::RunRecorder recorder(run_dir, 16384, 500, [&](const telemetry::EventSample& e) {
    const double t = static_cast<double>(e.run_time_ns) * 1e-9;
    if (e.severity == telemetry::Severity::info) {
      spdlog::debug("{:.3f} s {}: {}", t, e.source.view(), e.text.view());
      return;
    }
    spdlog::log(e.severity == telemetry::Severity::fault ? spdlog::level::err : spdlog::level::warn, "{:.3f} s {}: {}", t,
                e.source.view(), e.text.view());
    const std::lock_guard lock(notable_mutex);
    if (notable.size() < 200) notable.push_back(fmt::format("{:.6f} s {}: {}", t, e.source.view(), e.text.view()));
  }, &health);

  timing::RealtimeReport realtime;
  if (!spec_.lockstep) {
    timing::RealtimeOptions rt;
    rt.lock_memory = bench.realtime.lock_memory;
    rt.fifo_priority = bench.realtime.priority > 0 ? std::optional<int>(bench.realtime.priority) : std::nullopt;
    if (bench.realtime.cpu >= 0) rt.cpus = {bench.realtime.cpu};
    realtime = timing::apply_realtime_setup(rt);
    for (const std::string& warning : realtime.warnings()) spdlog::warn("{}", warning);
    spdlog::info("{}", realtime.summary());
    loop_clock = std::make_unique<timing::RealTimeClock>(period);
  }

  bench::LoopParts parts{master, {drives[0].get(), drives[1].get(), drives[2].get()}, *loop_clock, *bus, recorder,
                         queue.get(), embedded ? &contact : nullptr};
  parts.host_timed = embedded.get();
  bench::LoopSettings settings;
  settings.scenario = &scenario_;
  settings.bench = &bench;
  if (spec_.cycles > 0) settings.gait_cycles = spec_.cycles;
  // Homing on the current position: the embedded leg stands in the start pose; on a real bench the leg
  // is set to the bench's home pose (all joints at 0) before the run.
  if (embedded) settings.home_angles_rad = bench::embedded_home_angles(scenario_);
  bench::BenchLoop loop(parts, settings);
  bench::LoopOutcome outcome;
  {
    StopWatcher stop(control, loop);
    RunProgress progress(loop, queue.get(), bench.bench, scenario_.name, spec_.progress);
    outcome = loop.run();
  }
  recorder.finish();
  if (bus_log) {
    bus_log->stop();
    if (!bus_log->failure().empty()) spdlog::warn("the bus log ended early: {}", bus_log->failure());
  }
  if (outcome.clamped_torque_set_points > 0) {
    spdlog::warn("cst: {} torque set-points were limited to the drives' max torque (6072h)",
                 outcome.clamped_torque_set_points);
  }
  if (refused_before_enable(outcome)) {
    if (embedded) embedded->stop();
    if (publisher) publisher->stop();
    std::error_code removed;
    fs::remove_all(run_dir, removed);
    if (removed) spdlog::warn("{}: the refused run's folder could not be removed: {}", run_dir.string(), removed.message());
    spdlog::error("{}", outcome.setup_error);
    result.run_dir.clear();
    result.exit_code = kExitBadInput;
    result.error = "the bench refused the run: " + outcome.setup_error + " (nothing moved; no run folder is kept)";
    return result;
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  // What the recording holds: the model check and the figures, then the verdict over all of it.
  timing::CycleStatsReader reader;
  timing::CycleSummary cycles;
  reader.read(loop.cycle_stats(), cycles);
  outcome.statistics.wakeup_latency_p999_s = cycles.wakeup_latency.p999_us * 1e-6;
  // The loss as of the loop's last sample written (bounded wait for the writer thread), the same
  // figures for the verdict and the report.
  telemetry::DdsPublisherStats telemetry_at_verdict;
  if (publisher) {
    const auto drained_by = std::chrono::steady_clock::now() + 2s;
    while (!queue->empty() && std::chrono::steady_clock::now() < drained_by) std::this_thread::sleep_for(1ms);
    telemetry_at_verdict = publisher->stats();
    outcome.statistics.telemetry_loss = telemetry_at_verdict.queue.loop_overflows +
                                        telemetry_at_verdict.queue.status_overflows + telemetry_at_verdict.write_errors;
  }
  model_check_into(outcome.statistics, run_dir, scenario_, bench, health);
  bench::RunSummary summary;
  draw_figures_into(summary, run_dir,
                    {.contact = scenario_.contact.has_value() && embedded != nullptr,
                     .model_check = fs::exists(run_dir / "model_check.csv"),
                     .title = run_id},
                    health);
  recording_losses_into(outcome.statistics, recorder, health);
  bench::RunFacts facts{.planned_gait_cycles = outcome.planned_gait_cycles,
                        .safe_stopped = outcome.stop.has_value() || !outcome.setup_error.empty(),
                        .real_time = !spec_.lockstep,
                        .telemetry_published = publisher != nullptr};
  bench::AcceptanceVerdict verdict = bench::evaluate_acceptance(scenario_.acceptance, outcome.statistics, facts);
  if (queue) {
    telemetry::AcceptanceResultSample accepted;
    accepted.passed = verdict.passed;
    for (const bench::AcceptanceCheck& check : verdict.checks) {
      accepted.add({check.name, check.measured, check.limit, check.state, check.unit});
    }
    queue->post(accepted);
  }
  if (embedded) embedded->stop();
  if (publisher) publisher->stop();

  summary.run_id = run_id;
  summary.scenario = scenario_.name;
  summary.scenario_source = spec_.scenario_source;
  summary.bench = bench.bench;
  summary.bus = bench.embedded() ? "embedded (" + bus_url + ")" : bench.bus;
  summary.lockstep = spec_.lockstep;
  summary.started_utc = utc_stamp(started, "%Y-%m-%dT%H:%M:%SZ");
  summary.ended_utc = utc_stamp(std::time(nullptr), "%Y-%m-%dT%H:%M:%SZ");
  summary.wall_s = wall_s;
  summary.period_s = loop.period_s();
  summary.cycles = outcome.cycles;
  summary.run_time_s = static_cast<double>(outcome.cycles) * loop.period_s();
  summary.planned_gait_cycles = outcome.planned_gait_cycles;
  summary.phases = outcome.phases;
  if (outcome.stop) {
    summary.stop_reason = std::string(bench::to_string(outcome.stop->reason));
    summary.stop_detail = bench::describe(*outcome.stop);
    if (outcome.stop->reason == bench::StopReason::recording_failed) summary.stop_detail += ": " + health.describe();
  } else if (!outcome.setup_error.empty()) {
    summary.stop_reason = "setup";
    summary.stop_detail = outcome.setup_error;
  }
  summary.wakeup_latency = cycles.wakeup_latency;
  summary.compute_time = cycles.compute_time;
  summary.overruns = cycles.overruns;
  summary.telemetry_published = publisher != nullptr;
  if (publisher) {
    const telemetry::DdsPublisherStats stats = publisher->stats();
    summary.telemetry_samples = stats.samples_written;
    summary.telemetry_overflows = telemetry_at_verdict.queue.loop_overflows + telemetry_at_verdict.queue.status_overflows;
    summary.telemetry_write_errors = telemetry_at_verdict.write_errors;
    for (std::size_t i = 0; i < telemetry::kTopicCount; ++i) {
      std::string_view name = telemetry::kTopicNames[i];
      name.remove_prefix(name.find('/') + 1);  // "legbench/JointState" -> "JointState"
      summary.telemetry_written.emplace_back(std::string(name), stats.written[i]);
    }
  }
  summary.recorded_rows = recorder.rows_written();
  summary.frames_sent = master.stats().frames_sent;
  summary.frames_received = master.stats().frames_received;
  for (const auto& drive : drives) summary.tpdos_missed += master.status(drive->node()).tpdo_missed;
  summary.realtime_warnings = realtime.warnings();
  // A fault's time counts from the first SYNC and is applied at a SYNC (fault_spec.h): one later than the
  // run's last SYNC never happened. Said, not refused at start: how long the run lasts before its gait
  // (connect, configure, the ramp from wherever the leg stands) is known only once it has run.
  const double last_sync_s =
      master.syncs_sent() > 0 ? static_cast<double>(master.syncs_sent() - 1) * loop.period_s() : 0.0;
  for (const emulator::FaultSpec& fault : faults_) {
    if (!fault.at_s || *fault.at_s <= last_sync_s + 1e-9) continue;
    char text[200];
    std::snprintf(text, sizeof text, "--fault %s was never applied: the run's last SYNC came %.3f s after its first",
                  fault.text.c_str(), last_sync_s);
    spdlog::warn("{}", text);
    summary.fault_notes.emplace_back(text);
  }
  {
    const std::lock_guard lock(notable_mutex);
    summary.notable_events = notable;
  }
  summary.bench_config = bench;
  summary.features_off = outcome.features_off;
  summary.model_check_timing_excluded_rows = outcome.statistics.model_check_timing_excluded_rows;
  summary.model_check_timing_excluded_from_s = outcome.statistics.model_check_timing_excluded_from_s;
  // The verdict and what the recording lost, again before each report file: a report file that cannot
  // be written is a loss too, and the files written after it say so.
  const auto update_verdict = [&] {
    recording_losses_into(outcome.statistics, recorder, health);
    verdict = bench::evaluate_acceptance(scenario_.acceptance, outcome.statistics, facts);
    summary.verdict = verdict;
    summary.recording_lost = outcome.statistics.recording_lost;
    summary.recording_losses = health.losses();
    summary.files = run_folder_files(run_dir);
  };
  update_verdict();
  result.stop_reason = summary.stop_reason;
  try {
    bench::write_report_markdown(run_dir, summary);
  } catch (const std::exception& error) {
    spdlog::error("{}", error.what());
    health.report("report.md", 0, "file", error.what());
    update_verdict();
  }
  // summary.json is the run's record for every tool: without it the run has no outcome on disk.
  const auto write_summary = [&]() -> bool {
    try {
      bench::write_summary_json(run_dir, summary);
      return true;
    } catch (const std::exception& error) {
      result.error = fmt::format("{}: the run's outcome is not on disk (verdict {}; {})", error.what(),
                                 bench::verdict_text(verdict), health.describe().empty() ? "nothing else lost" : health.describe());
      return false;
    }
  };
  const auto unrecorded = [&] {
    result.verdict = verdict;
    result.verdict_text = bench::verdict_text(verdict);
    result.exit_code = kExitSafeStop;
    return result;
  };
  if (!write_summary()) return unrecorded();
  try {
    bench::write_html_report(run_dir, run_dir / "report.html");
  } catch (const std::exception& error) {
    spdlog::error("report.html: {}", error.what());
    health.report("report.html", 0, "file", error.what());
    update_verdict();
    if (!write_summary()) return unrecorded();
  }
  result.verdict = verdict;
  result.verdict_text = bench::verdict_text(verdict);
  result.summary_text = bench::summary_text(summary);
  if (health.failed()) spdlog::error("the run's recording is incomplete: {}", health.describe());
  spdlog::info("run {}: {} ({})", run_id, bench::verdict_text(verdict), (run_dir / "report.md").string());

  if (!outcome.setup_error.empty()) {
    spdlog::error("{}", outcome.setup_error);
    result.exit_code = kExitBadInput;
    result.error = outcome.setup_error;
  } else if (outcome.stop) {
    result.exit_code = kExitSafeStop;
  } else {
    result.exit_code = verdict.passed ? kExitOk : kExitAcceptanceFailed;
  }
  return result;
}

}  // namespace legbench::engine
