// `legbench submit SCENARIO.yaml`: the CI client of `legbench serve` — asks for a run over DDS, shows
// its progress, prints its verdict table, and exits as `legbench run` would have (docs/service.md).

#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include <legbench/bench/commands/command.h>
#include <legbench/bench/commands/security_option.h>
#include <legbench/bench/commands/stop_signals.h>
#include <legbench/bench/config/yaml_location.h>
#include <legbench/bench/engine/bench_name.h>
#include <legbench/bench/service/service_dds.h>
#include <legbench/bench/telemetry/dds_entities.h>

namespace legbench::commands {

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct SubmitOptions {
  std::string scenario;
  int domain = 0;
  bool lockstep = false;
  int cycles = 0;
  std::vector<std::string> faults;
  std::string plant;
  double timeout_s = 10.0;
  bool quiet = false;
  std::string requester;
  std::string security;
  std::string role = "ci";
};

// How long a service that went away (its participant's lease ended) is waited for before giving up.
constexpr auto kServiceGoneGrace = 15s;
// After Ctrl-C: how long the cancelled run's safe stop and report are waited for.
constexpr auto kCancelWait = 60s;

std::string default_requester() {
  const char* user = std::getenv("USER");
  return std::string(user != nullptr ? user : "someone") + "@" + engine::host_bench_name();
}

class Progress {
 public:
  explicit Progress(bool quiet) : quiet_(quiet), tty_(isatty(STDERR_FILENO) == 1) {}
  ~Progress() { end_line(); }
  void line(const std::string& text) {
    if (quiet_) return;
    end_line();
    std::fprintf(stderr, "%s\n", text.c_str());
  }
  void status(const std::string& text) {
    if (quiet_) return;
    const auto now = Clock::now();
    if (tty_) {
      std::fprintf(stderr, "\r%s\033[K", text.c_str());
      open_ = true;
    } else if (now >= next_plain_) {
      std::fprintf(stderr, "%s\n", text.c_str());
      next_plain_ = now + 5s;
    }
    std::fflush(stderr);
  }

 private:
  void end_line() {
    if (open_) std::fprintf(stderr, "\n");
    open_ = false;
  }
  bool quiet_;
  bool tty_;
  bool open_ = false;
  Clock::time_point next_plain_{};
};

int submit(const SubmitOptions& o) {
  StopSignals stop_signals;
  service::RunRequestMessage request;
  request.scenario_yaml = config::read_config_file(o.scenario, o.scenario);
  request.scenario_name = o.scenario;
  if (!o.plant.empty()) request.plant_yaml = config::read_config_file(o.plant, o.plant);
  request.requester = o.requester.empty() ? default_requester() : o.requester;
  request.request_id = fmt::format("{}-{}-{}", engine::host_bench_name(), ::getpid(),
                                   std::chrono::system_clock::now().time_since_epoch().count());
  request.cycles = static_cast<std::uint32_t>(o.cycles);
  request.lockstep = o.lockstep;
  request.faults = o.faults;

  std::unique_ptr<service::ServiceDds> participant;
  try {
    participant = std::make_unique<service::ServiceDds>(service::Side::client, static_cast<std::uint32_t>(o.domain),
                                                         security_identity(o.security, o.role));
  } catch (const telemetry::TelemetryError& error) {
    // A role the lab's permissions do not let write RunRequest (a viewer) gets no topic at all.
    const std::string what = error.what();
    if (what.find("Not Allowed By Security") != std::string::npos || what.find("not allowed") != std::string::npos) {
      std::fprintf(stderr, "legbench submit: not permitted: the %s identity may not request runs (%s)\n", o.role.c_str(),
                   what.c_str());
      return kExitBadInput;
    }
    throw;
  }
  service::ServiceDds& dds = *participant;
  std::string error;
  if (!dds.write(request, &error)) {
    std::fprintf(stderr, "legbench submit: the request could not be written: %s\n", error.c_str());
    return kExitBadInput;
  }
  Progress progress(o.quiet);
  const auto asked = Clock::now();
  const auto accept_by = asked + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.timeout_s));
  bool accepted = false;
  bool cancelled = false;
  Clock::time_point cancel_deadline{};
  Clock::time_point gone_since{};
  std::string run_id;
  for (;;) {
    pollfd fd{stop_signals.fd(), POLLIN, 0};
    if (::poll(&fd, 1, 20) > 0 && stop_signals.take() != 0 && !cancelled) {
      cancelled = true;
      cancel_deadline = Clock::now() + kCancelWait;
      dds.write(service::RunCancelMessage{request.request_id, request.requester});
      progress.line("legbench submit: cancelling request " + request.request_id);
    }
    for (const service::RunReplyMessage& reply : dds.take_replies()) {
      if (reply.request_id != request.request_id) continue;
      switch (reply.kind) {
        case service::ReplyKind::accepted:
          accepted = true;
          progress.line(fmt::format("request {} accepted, queue position {}{}", request.request_id, reply.queue_position,
                                    reply.reason.empty() ? "" : "; " + reply.reason));
          break;
        case service::ReplyKind::refused:
          std::fprintf(stderr, "legbench submit: refused: %s\n", reply.reason.c_str());
          return kExitBadInput;
        case service::ReplyKind::started:
          accepted = true;
          run_id = reply.run_id;
          progress.line(fmt::format("run {} started, folder {}", reply.run_id, reply.run_folder));
          break;
        case service::ReplyKind::finished:
          if (!reply.reason.empty()) std::fprintf(stderr, "legbench submit: %s\n", reply.reason.c_str());
          if (!o.quiet) {
            std::fprintf(stdout, "%s", reply.summary_text.c_str());
            if (!reply.run_folder.empty()) std::fprintf(stdout, "run folder (on the service's host): %s\n", reply.run_folder.c_str());
          }
          return reply.exit_code;
      }
    }
    for (const auto& p : dds.take_progress()) {
      if (!run_id.empty() && p.run_id == run_id) {
        progress.status(fmt::format("{:<9} cycle {}/{}  {:5.1f} %", p.phase, p.cycle, p.cycles, 100.0 * p.progress));
      }
    }
    const auto now = Clock::now();
    if (!accepted && now >= accept_by) {
      std::fprintf(stderr, "legbench submit: no service answered on DDS domain %d within %g s (is `legbench serve` running there?)\n",
                   o.domain, o.timeout_s);
      return kExitBadInput;
    }
    if (cancelled && now >= cancel_deadline) {
      std::fprintf(stderr, "legbench submit: the cancelled run did not finish within %lld s\n",
                   static_cast<long long>(std::chrono::duration_cast<std::chrono::seconds>(kCancelWait).count()));
      return kExitSafeStop;
    }
    // A service that went away during the run (killed, its host down) never finishes it.
    if (accepted) {
      if (dds.service_matched()) {
        gone_since = {};
      } else if (gone_since == Clock::time_point{}) {
        gone_since = now;
      } else if (now - gone_since > kServiceGoneGrace) {
        std::fprintf(stderr, "legbench submit: the service went away during request %s\n", request.request_id.c_str());
        return kExitSafeStop;
      }
    }
  }
}

}  // namespace

void register_submit_command(CLI::App& app, CommandContext& context) {
  auto options = std::make_shared<SubmitOptions>();
  CLI::App* submit_app = app.add_subcommand(
      "submit", "Ask the bench service (`legbench serve`) for a run of a scenario over DDS, show its progress, print its "
                "verdict table, and exit as `legbench run` would have. Ctrl-C cancels the request (a running run ends "
                "in a safe stop).");
  submit_app->add_option("scenario", options->scenario, "Scenario file (YAML); its text is sent to the service")
      ->required()
      ->type_name("SCENARIO.yaml");
  submit_app->add_option("--domain", options->domain, "DDS domain of the service")->check(CLI::Range(0, 232))->capture_default_str();
  submit_app->add_flag("--lockstep", options->lockstep, "Virtual time, as fast as the CPU allows (emulated benches only)");
  submit_app->add_option("--cycles", options->cycles, "Gait cycles to run instead of the scenario's")
      ->check(CLI::Range(1, 100000))
      ->type_name("N");
  submit_app->add_option("--fault", options->faults,
                         "Inject a fault into the emulated drives (repeatable, emulated benches only), as `legbench run --fault`")
      ->type_name("SPEC");
  submit_app->add_option("--plant", options->plant, "Leg overrides of the emulated leg, as `legbench run --plant`")->type_name("LEG.yaml");
  submit_app->add_option("--timeout", options->timeout_s,
                         "Seconds to wait for the service to accept the request (the run itself is not limited)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->type_name("S");
  submit_app->add_option("--requester", options->requester, "Who asks, as the service's queue shows it (default: USER@HOST)")
      ->type_name("NAME");
  add_security_option(submit_app, options->security, "ci", /*check_now=*/false);
  submit_app->add_option("--role", options->role, "With --security: the identity that asks, ci or operator (viewers may not)")
      ->check(CLI::IsMember({"ci", "operator", "viewer"}))
      ->capture_default_str();
  submit_app->add_flag("--quiet", options->quiet, "No progress and no verdict table (the exit code says it)");
  submit_app->footer(
      "Examples:\n"
      "  legbench submit scenarios/acceptance_gait.yaml --lockstep --domain 7\n"
      "  legbench submit scenarios/acceptance_gait.yaml --lockstep --fault knee:following-error@1.0\n"
      "Exit status: 0 pass, 1 the run failed a check, 2 refused (the reason is printed: a bad scenario names\n"
      "its FILE:LINE:COL) or no service answered within --timeout, 3 safe stop (or the service went away).");
  submit_app->callback([options, &context] { context.exit_code = submit(*options); });
}

}  // namespace legbench::commands
