// `legbench record --out DIR`: a Cyclone DDS participant on every legbench topic (dds_topics.h, the
// recorder's QoS: reliable, keep-all, the topic's durability), writing each run it sees into
// DIR/<run id>/ (run_recording.h), so that `legbench check` can judge the run again without the daemon.

#include <poll.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <legbench/bench/commands/command.h>
#include <legbench/bench/commands/progress_line.h>
#include <legbench/bench/commands/run_recording.h>
#include <legbench/bench/commands/security_option.h>
#include <legbench/bench/commands/stop_signals.h>
#include <legbench/bench/report/verdict_text.h>
#include <legbench/bench/telemetry/cyclone_config.h>
#include <legbench/bench/telemetry/dds_recorder.h>

namespace legbench::commands {

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct RecordOptions {
  int domain = 0;
  std::string out;
  std::string run;       // empty: every run; the recording ends with the first run's result
  double duration_s = 0;  // 0: no limit
  bool quiet = false;
  std::string security;  // --security DIR: the recorder is the lab's viewer
};

// How long the recorder waits for data before it looks at the signals, the clock and the files again.
constexpr auto kWakeUp = 100ms;
// After the awaited run's AcceptanceResult: the daemon writes its last samples around the result (the
// writer thread alternates between its rings), and reliable delivery may still repeat some.
constexpr auto kDrainAfterResult = 500ms;

bool anything(const telemetry::DdsRecorder& r) { return r.has_samples(); }

class Recordings {
 public:
  Recordings(fs::path out, std::uint32_t domain, std::string awaited_run)
      : out_(std::move(out)), domain_(domain), awaited_run_(std::move(awaited_run)) {}

  // Everything the recorder has taken, into the folders of its runs (made on a run's first sample).
  void take(const telemetry::DdsRecorder& r, Clock::time_point now) {
    // RunInfo first: it gives the period the rows' cycle numbers need.
    for (const auto& s : r.run_infos()) add(s);
    for (const auto& s : r.contacts()) add(s);
    for (const auto& s : r.joint_states()) add(s, now);
    for (const auto& s : r.drive_statuses()) add(s);
    for (const auto& s : r.events()) add(s);
    for (const auto& s : r.run_statuses()) add(s);
    for (const auto& s : r.acceptance_results()) add(s);
  }

  void flush(Clock::time_point now) {
    for (auto& [id, recording] : runs_) recording->flush(now);
  }

  // The awaited run (--run, or the first one seen) has its AcceptanceResult.
  bool awaited_run_judged() const {
    const auto it = runs_.find(awaited_run_);
    return it != runs_.end() && it->second->has_acceptance_result();
  }

  void finish(const std::string& ended_by) {
    for (auto& [id, recording] : runs_) recording->finish(ended_by);
  }

  const std::map<std::string, std::unique_ptr<RunRecording>>& runs() const { return runs_; }
  const std::string& awaited_run() const { return awaited_run_; }

 private:
  template <typename Sample, typename... Rest>
  void add(const telemetry::Received<Sample>& sample, Rest... rest) {
    if (RunRecording* recording = run(sample.run_id)) recording->add(sample, rest...);
  }

  // The run's recording, made on its first sample; none for a run id that cannot be a folder name
  // (the daemon's are; another writer's may not be), whose samples are left out.
  RunRecording* run(const std::string& run_id) {
    auto it = runs_.find(run_id);
    if (it != runs_.end()) return it->second.get();
    if (run_id.empty() || run_id.find('/') != std::string::npos || run_id == "." || run_id == "..") {
      if (refused_.insert(run_id).second) spdlog::warn("run id \"{}\" cannot be a folder name: not recorded", run_id);
      return nullptr;
    }
    if (awaited_run_.empty()) awaited_run_ = run_id;
    it = runs_.emplace(run_id, std::make_unique<RunRecording>(out_ / run_id, run_id, domain_)).first;
    spdlog::info("recording run {} into {}", run_id, it->second->dir().string());
    return it->second.get();
  }

  fs::path out_;
  std::uint32_t domain_;
  std::string awaited_run_;
  std::map<std::string, std::unique_ptr<RunRecording>> runs_;
  std::set<std::string> refused_;
};

std::string progress_text(const Recordings& recordings, double elapsed_s) {
  std::string text = fmt::format("recording {:6.1f} s", elapsed_s);
  if (recordings.runs().empty()) return text + "  waiting for a run";
  for (const auto& [id, recording] : recordings.runs()) {
    const RecordingFigures& f = recording->figures();
    text += fmt::format("  {}: {} samples, {} lost, {} events{}", id, f.rows_written, f.telemetry_lost(), f.events,
                        f.acceptance_result ? ", judged" : "");
  }
  return text;
}

int run_record(const RecordOptions& options) {
  StopSignals signals;  // before any thread: Cyclone's threads inherit the blocked mask
  const telemetry::CycloneConfig dds = telemetry::ensure_cyclone_config();
  spdlog::debug("CYCLONEDDS_URI={}", dds.uri);
  const auto domain = static_cast<std::uint32_t>(options.domain);
  telemetry::DdsRecorder recorder(
      {.domain_id = domain, .run_id = options.run, .security = security_identity(options.security, "viewer")});
  Recordings recordings(options.out, domain, options.run);
  if (!options.quiet) {
    std::fprintf(stderr, "recording domain %u into %s (%s)\n", domain, options.out.c_str(),
                 options.run.empty() ? "every run; ends with the first run's verdict" : ("run " + options.run).c_str());
    std::fflush(stderr);
  }

  const Clock::time_point started = Clock::now();
  // No --duration: a deadline that never comes.
  const Clock::time_point deadline =
      options.duration_s > 0
          ? started + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.duration_s))
          : Clock::time_point::max();
  std::optional<Clock::time_point> drain_until;
  std::string ended_by;
  {
    ProgressLine progress(options.quiet);
    for (;;) {
      recorder.wait_until(anything, kWakeUp);
      const Clock::time_point now = Clock::now();
      recordings.take(recorder, now);
      recorder.clear();
      recordings.flush(now);
      if (!options.quiet) progress.update(progress_text(recordings, std::chrono::duration<double>(now - started).count()));
      pollfd fd{signals.fd(), POLLIN, 0};
      if (::poll(&fd, 1, 0) > 0 && signals.take() != 0) {
        ended_by = "a signal";
        break;
      }
      if (now >= deadline) {
        ended_by = "--duration";
        break;
      }
      if (!drain_until && recordings.awaited_run_judged()) drain_until = now + kDrainAfterResult;
      if (drain_until && now >= *drain_until) {
        ended_by = "the run's AcceptanceResult";
        break;
      }
    }
  }
  recorder.poll();  // what came during the last look
  recordings.take(recorder, Clock::now());
  recorder.clear();
  recordings.finish(ended_by);

  if (!options.quiet) {
    if (recordings.runs().empty()) std::fprintf(stdout, "no run seen on domain %u; stopped by %s\n", domain, ended_by.c_str());
    for (const auto& [id, recording] : recordings.runs()) {
      const RecordingFigures& f = recording->figures();
      const std::string seq = f.first_seq ? fmt::format("seq {}..{}", *f.first_seq, *f.last_seq) : std::string("no JointState");
      const std::string verdict =
          recording->passed() ? bench::verdict_text(*recording->passed(), recording->not_judged()) : "no verdict";
      std::fprintf(stdout, "recorded %s into %s: %llu samples (%s, %llu gaps, %llu unpublished cycles), %llu events, "
                           "%llu RunStatus, verdict %s; stopped by %s\n",
                   id.c_str(), recording->dir().string().c_str(), static_cast<unsigned long long>(f.rows_written), seq.c_str(),
                   static_cast<unsigned long long>(f.seq_gaps), static_cast<unsigned long long>(f.unpublished_cycles),
                   static_cast<unsigned long long>(f.events), static_cast<unsigned long long>(f.run_statuses),
                   verdict.c_str(), ended_by.c_str());
    }
    std::fflush(stdout);
  }
  return kExitOk;
}

}  // namespace

void register_record_command(CLI::App& app, CommandContext& context) {
  auto options = std::make_shared<RecordOptions>();
  CLI::App* record = app.add_subcommand(
      "record", "Record the telemetry of bench runs from DDS into one folder per run, so that `legbench check` can judge "
                "a run again without the daemon.");
  record->add_option("--domain", options->domain, "DDS domain of the telemetry")->check(CLI::Range(0, 232))->capture_default_str();
  record->add_option("--out", options->out, "Where the run folders are made (DIR/RUN_ID/)")->required()->type_name("DIR");
  record->add_option("--run", options->run, "Record only this run (its id, as the daemon logs it) and end with its verdict")
      ->type_name("RUN_ID");
  record->add_option("--duration", options->duration_s, "Stop after S seconds (S > 0, fractions allowed)")
      ->check(CLI::PositiveNumber)
      ->type_name("S");
  record->add_flag("--quiet", options->quiet, "No progress and no summary on the terminal");
  add_security_option(record, options->security, "viewer");
  record->footer(
      "Examples:\n"
      "  legbench record --out recordings &\n"
      "  legbench run scenarios/acceptance_gait.yaml --lockstep\n"
      "      records the run into recordings/<run id>/ and ends with its verdict\n"
      "  legbench record --domain 3 --out recordings --run acceptance_gait-20261214T030000Z-4242\n"
      "      that run only (a late start still gets its events, status, RunInfo and verdict)\n"
      "  legbench check recordings/acceptance_gait-20261214T030000Z-4242\n"
      "      judge the recorded run again and compare with the daemon's verdict\n"
      "  legbench record --out recordings --security /etc/legbench/security\n"
      "      on a secured lab: authenticated as the viewer, the samples decrypted (docs/security.md)\n"
      "\n"
      "Each run folder: samples.csv (the daemon's format; wake-up latency and compute time read 0), events.log,\n"
      "run_status.csv, acceptance.json (the daemon's verdict), scenario.yaml, recording.json (seq range, gaps).\n"
      "Written as the samples arrive and flushed ten times a second: an interrupted recording keeps what it has.\n"
      "The recording ends with SIGINT/SIGTERM, --duration, or 0.5 s after the verdict of the run (--run, or\n"
      "the first run seen).\n"
      "Exit status: 0 (also when stopped by a signal); 2 bad flags, or a folder or a participant that cannot be made.");
  record->callback([options, &context] { context.exit_code = run_record(*options); });
}

}  // namespace legbench::commands
