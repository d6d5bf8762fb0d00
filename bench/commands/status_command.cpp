// `legbench status`: what the bench service (`legbench serve`) says of the bench — its BenchStatus.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include <fmt/format.h>

#include <legbench/bench/commands/command.h>
#include <legbench/bench/commands/security_option.h>
#include <legbench/bench/service/service_dds.h>

namespace legbench::commands {

namespace {

using namespace std::chrono_literals;

struct StatusOptions {
  int domain = 0;
  double timeout_s = 3.0;
  std::string security;
};

std::string number_or_dash(double value, const char* format) {
  return std::isnan(value) ? std::string("-") : fmt::format(fmt::runtime(format), value);
}

void print(const service::BenchStatusMessage& s) {
  std::printf("bench %s: %s%s%s\n", s.bench.c_str(), s.state.c_str(), s.run_id.empty() ? "" : (" " + s.run_id).c_str(),
              s.detail.empty() ? "" : (" (" + s.detail + ")").c_str());
  const std::string counters = s.tx_error_count < 0 ? std::string("TEC/REC not reported")
                                                     : fmt::format("TEC {} REC {}", s.tx_error_count, s.rx_error_count);
  std::printf("  bus %s, %s, %s, load %.1f %%%s; runs done %llu\n", s.bus.c_str(), s.bus_state.empty() ? "-" : s.bus_state.c_str(),
              counters.c_str(), 100.0 * s.bus_load, s.insecure ? ", INSECURE (no DDS Security)" : "",
              static_cast<unsigned long long>(s.runs_done));
  std::printf("  %-9s %4s %-16s %-22s %9s %10s  %s\n", "drive", "node", "NMT", "CiA 402", "temp degC", "heartbeat", "last EMCY");
  for (const service::DriveWatchState& d : s.drives) {
    std::printf("  %-9s %4u %-16s %-22s %9s %10s  %s\n", d.joint.c_str(), d.node, d.seen ? d.nmt_state.c_str() : "not seen",
                d.cia402_state.empty() ? "-" : d.cia402_state.c_str(), number_or_dash(d.temperature_C, "{:.1f}").c_str(),
                d.seen ? number_or_dash(d.heartbeat_age_s, "{:.2f} s").c_str() : "-",
                d.last_emcy.empty() ? "-" : d.last_emcy.c_str());
  }
  if (s.queue.empty()) {
    std::printf("  queue: empty\n");
  } else {
    std::printf("  queue:\n");
    for (const service::QueuedRequestState& q : s.queue) {
      std::printf("    %s  %s  %s  %s\n", q.request_id.c_str(), q.state.c_str(), q.requester.c_str(), q.scenario.c_str());
    }
  }
}

int status(const StatusOptions& o) {
  service::ServiceDds dds(service::Side::observer, static_cast<std::uint32_t>(o.domain), security_identity(o.security, "viewer"));
  const auto until = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(o.timeout_s));
  std::map<std::string, service::BenchStatusMessage> benches;
  std::chrono::steady_clock::time_point first{};
  while (std::chrono::steady_clock::now() < until) {
    for (service::BenchStatusMessage& s : dds.take_status()) {
      if (benches.empty()) first = std::chrono::steady_clock::now();
      benches[s.bench] = std::move(s);
    }
    // Every bench's status is transient-local: once one has come, the others come within moments.
    if (!benches.empty() && std::chrono::steady_clock::now() - first > 300ms) break;
    std::this_thread::sleep_for(20ms);
  }
  if (benches.empty()) {
    std::fprintf(stderr, "legbench status: no bench service answered on DDS domain %d within %g s\n", o.domain, o.timeout_s);
    return kExitBadInput;
  }
  for (const auto& [name, s] : benches) print(s);
  return kExitOk;
}

}  // namespace

void register_status_command(CLI::App& app, CommandContext& context) {
  auto options = std::make_shared<StatusOptions>();
  CLI::App* status_app = app.add_subcommand(
      "status", "Print what the bench service (`legbench serve`) on the domain says of its bench: its state, the drives "
                "(NMT and CiA 402 state, temperature, heartbeat age, last EMCY), the bus and the queue of requests.");
  status_app->add_option("--domain", options->domain, "DDS domain of the service")->check(CLI::Range(0, 232))->capture_default_str();
  status_app->add_option("--timeout", options->timeout_s, "Seconds to wait for a service's status")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->type_name("S");
  add_security_option(status_app, options->security, "viewer");
  status_app->footer("Exit status: 0 a service answered, 2 none did within --timeout.");
  status_app->callback([options, &context] { context.exit_code = status(*options); });
}

}  // namespace legbench::commands
