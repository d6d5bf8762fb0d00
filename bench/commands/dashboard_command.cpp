// `legbench dashboard`: the lab dashboard — a web page over the DDS telemetry of every run on the
// domain (bench/dashboard/dashboard_server.h), the benches of `legbench serve` (bench_feed.h), past
// runs from a runs folder, and Foxglove WebSocket for Foxglove Studio / Lichtblick. Read-only unless
// started with an operator token. Runs until SIGINT / SIGTERM.

#include <poll.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdint>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <spdlog/spdlog.h>

#include <legbench/bench/commands/command.h>
#include <legbench/bench/commands/security_option.h>
#include <legbench/bench/commands/stop_signals.h>
#include <legbench/bench/dashboard/bench_feed.h>
#include <legbench/bench/dashboard/dashboard_server.h>
#include <legbench/bench/dashboard/dds_feed.h>
#include <legbench/bench/service/arm_socket.h>
#include <legbench/bench/telemetry/cyclone_config.h>

namespace legbench::commands {

namespace {

namespace fs = std::filesystem;

struct DashboardCommandOptions {
  int domain = 0;
  std::string bind = "127.0.0.1";
  int port = 8080;
  std::string runs = "runs";
  std::string token;
  std::string operator_token;
  std::string arm_socket;       // the bench service's, on this host: the page's Arm button
  std::string scenarios;
  std::string web;
  std::string chart_js;
  std::size_t client_queue = 64;
  int socket_buffer = 64 * 1024;
  std::size_t max_connections = dashboard::DashboardOptions{}.max_connections;
  double request_timeout_s = 10.0;
  std::string port_file;
  bool quiet = false;
  std::string security;         // --security DIR
  std::string role = "viewer";  // --role: the identity it takes from DIR
};

// DDS, the files being served, the listening socket: a rough count, for the warning below.
constexpr std::size_t kDescriptorsBesideConnections = 64;

bool is_loopback(const std::string& address) {
  return address == "127.0.0.1" || address == "::1" || address.starts_with("127.");
}

int run_dashboard(const DashboardCommandOptions& options) {
  StopSignals signals;  // before any thread (stop_signals.h)
  const telemetry::CycloneConfig dds = telemetry::ensure_cyclone_config();
  spdlog::debug("CYCLONEDDS_URI={}", dds.uri);

  std::optional<telemetry::SecurityIdentity> security;
  try {
    security = security_identity(options.security, options.role);
  } catch (const telemetry::SecurityError& error) {
    std::fprintf(stderr, "legbench dashboard: --security: %s\n", error.what());
    return kExitBadInput;
  }

  dashboard::DashboardOptions server_options;
  server_options.bind = options.bind;
  server_options.port = static_cast<std::uint16_t>(options.port);
  server_options.token = options.token;
  server_options.runs_dir = options.runs;
  server_options.operator_token = options.operator_token;
  if (!options.scenarios.empty()) server_options.scenarios_dir = options.scenarios;
  server_options.web_dir = options.web.empty() ? dashboard::default_web_dir() : fs::path(options.web);
  server_options.chart_js = options.chart_js.empty() ? dashboard::default_chart_js() : fs::path(options.chart_js);
  server_options.client_queue = options.client_queue;
  server_options.socket_send_buffer_bytes = options.socket_buffer;
  server_options.max_connections = options.max_connections;
  server_options.request_timeout =
      std::chrono::milliseconds(static_cast<std::int64_t>(options.request_timeout_s * 1000.0));
  if (!fs::exists(server_options.web_dir / "index.html")) {
    if (server_options.web_dir.empty()) {
      std::fprintf(stderr, "legbench dashboard: no page found (no ../share/legbench/web beside the binary and no "
                           "source tree above it); --web DIR points at bench/dashboard/web\n");
    } else {
      std::fprintf(stderr, "legbench dashboard: no page in %s (index.html); --web DIR points at bench/dashboard/web\n",
                   server_options.web_dir.c_str());
    }
    return kExitBadInput;
  }
  if (!fs::exists(server_options.chart_js)) {
    spdlog::warn("{} is missing: the page cannot plot (apt-get install libjs-chart.js; ./legbench installs it)",
                 server_options.chart_js.string());
  }
  if (rlimit files{}; ::getrlimit(RLIMIT_NOFILE, &files) == 0 && files.rlim_cur != RLIM_INFINITY &&
      options.max_connections + kDescriptorsBesideConnections > files.rlim_cur) {
    spdlog::warn("--max-connections {} is more than this process's {} file descriptors allow (ulimit -n): beyond "
                 "that, new clients wait until one closes",
                 options.max_connections, files.rlim_cur);
  }
  if (!options.operator_token.empty() && options.operator_token == options.token) {
    std::fprintf(stderr, "legbench dashboard: --operator-token must differ from --token (whoever may look is not "
                         "whoever may start a run)\n");
    return kExitBadInput;
  }
  if (!options.operator_token.empty() && !fs::is_directory(server_options.scenarios_dir)) {
    spdlog::warn("no scenarios folder {}: the Run form has nothing to offer (--scenarios DIR)",
                 server_options.scenarios_dir.string());
  }
  if (!is_loopback(options.bind)) {
    spdlog::warn("the dashboard listens on {}, not only on this machine: anyone who can reach it sees the telemetry{}",
                 options.bind, options.token.empty() ? " (no --token is asked for)" : "");
  }

  std::unique_ptr<dashboard::DashboardServer> server;
  try {
    server = std::make_unique<dashboard::DashboardServer>(server_options);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "legbench %s\n", error.what());
    return kExitBadInput;
  }
  dashboard::DdsFeed feed(
      static_cast<std::uint32_t>(options.domain), [&](telemetry::ReceivedBatch batch) { server->deliver(std::move(batch)); },
      [&](std::size_t daemons) { server->set_matched_daemons(daemons); }, security);
  auto bench = std::make_unique<dashboard::BenchFeed>(
      static_cast<std::uint32_t>(options.domain), security,
      [&](service::BenchStatusMessage status) { server->deliver_bench(std::move(status)); },
      [&](service::RunReplyMessage reply) { server->deliver_reply(std::move(reply)); });
  // The operator's actions go out through the bench feed, which lives until the server has stopped.
  dashboard::BenchFeed* writer = bench.get();
  server->set_actions({.submit = [writer](const service::RunRequestMessage& request,
                                          std::string* error) { return writer->submit(request, error); },
                       .cancel = [writer](const service::RunCancelMessage& cancel,
                                          std::string* error) { return writer->cancel(cancel, error); },
                       .arm = options.arm_socket.empty()
                                  ? std::function<std::string(const std::string&)>{}
                                  : [socket = options.arm_socket](const std::string& id) { return service::request_arm(socket, id); }});

  const std::string host = options.bind == "0.0.0.0" ? "127.0.0.1" : options.bind;
  const std::string url = "http://" + host + ":" + std::to_string(server->port()) + "/" +
                          (options.token.empty() ? "" : "?token=" + options.token);
  if (!options.port_file.empty()) {
    // For scripts and tests that ask for any free port (--port 0): written once the server listens.
    const fs::path tmp = options.port_file + ".tmp";
    if (std::FILE* f = std::fopen(tmp.c_str(), "w")) {
      std::fprintf(f, "%u\n", server->port());
      std::fclose(f);
      fs::rename(tmp, options.port_file);
    }
  }
  if (!options.quiet) {
    std::fprintf(stdout, "legbench dashboard: %s  (DDS domain %d, past runs from %s; Foxglove: ws://%s:%u)\n", url.c_str(),
                 options.domain, options.runs.c_str(), host.c_str(), server->port());
    // The operator's link carries the operator token after '#': a browser never sends that part.
    if (!options.operator_token.empty()) std::fprintf(stdout, "operator: %s#operator=%s\n", url.c_str(), options.operator_token.c_str());
    std::fflush(stdout);
  }
  for (;;) {
    pollfd fd{signals.fd(), POLLIN, 0};
    if (::poll(&fd, 1, 500) > 0 && signals.take() != 0) break;
  }
  spdlog::info("dashboard stopping");
  server->stop();  // first: nothing on its thread uses the bench feed after this
  bench.reset();   // then: nothing delivers to the server after this
  return kExitOk;
}

}  // namespace

void register_dashboard_command(CLI::App& app, CommandContext& context) {
  auto options = std::make_shared<DashboardCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "dashboard", "Serve the lab dashboard: a live web page of every run on the DDS domain, past runs, and Foxglove "
                   "WebSocket, and the benches of `legbench serve`. Read-only unless --operator-token is given: then an operator "
                   "may start, cancel and arm runs from the page.");
  command->add_option("--domain", options->domain, "DDS domain of the telemetry")->check(CLI::Range(0, 232))->capture_default_str();
  command->add_option("--bind", options->bind, "Address to listen on (anything but loopback prints a warning)")
      ->capture_default_str();
  command->add_option("--port", options->port, "TCP port (0: any free one)")->check(CLI::Range(0, 65535))->capture_default_str();
  command->add_option("--runs", options->runs, "The run folders to list as past runs")->type_name("DIR")->capture_default_str();
  command->add_option("--token", options->token,
                      "Ask every request for this token (?token=... or \"Authorization: Bearer ...\"), else 401");
  command->add_option("--arm-socket", options->arm_socket,
                      "With --operator-token, on the bench host: the bench service's arm socket, for the page's Arm button "
                      "(legbench serve --arm-socket)")
      ->type_name("PATH");
  command->add_option("--operator-token", options->operator_token,
                      "Allow the operator's actions (Run, Cancel, Arm) to requests carrying this token in the header "
                      "X-Legbench-Operator (the page takes it from #operator=... in its address); it must differ "
                      "from --token. Without it every action is 403");
  command->add_option("--scenarios", options->scenarios,
                      "The scenarios a run from the page may be (plain *.yaml names in DIR; default: the shipped "
                      "scenarios folder)")
      ->type_name("DIR");
  command->add_option("--client-queue", options->client_queue,
                      "Plot/status messages queued per client before the oldest are dropped (and counted)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  command->add_option("--socket-buffer", options->socket_buffer,
                      "The kernel's send buffer per client connection, bytes: small keeps a slow client's backlog in "
                      "the counted queue above")
      ->check(CLI::Range(1024, 16 * 1024 * 1024))
      ->capture_default_str();
  command->add_option("--max-connections", options->max_connections,
                      "Connections open at once (HTTP and WebSocket); one more is answered 503 and closed")
      ->check(CLI::Range(std::size_t{1}, std::size_t{100000}))
      ->capture_default_str();
  command->add_option("--request-timeout", options->request_timeout_s,
                      "Seconds a client has to send a request's head (and an idle connection stays open)")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  command->add_option("--web", options->web, "The page's files (default: ../share/legbench/web beside the binary, or a build's source tree bench/dashboard/web)")
      ->type_name("DIR");
  command->add_option("--chart-js", options->chart_js, "Chart.js (default: Debian's libjs-chart.js)")->type_name("FILE");
  command->add_option("--port-file", options->port_file, "Write the port listened on into FILE once listening")
      ->type_name("FILE");
  command->add_flag("--quiet", options->quiet, "Do not print the address");
  add_security_option(command, options->security, "the --role", /*check_now=*/false);
  command->add_option("--role", options->role, "With --security: the identity taken from DIR, viewer or operator")
      ->check(CLI::IsMember({"viewer", "operator"}))
      ->capture_default_str();
  command->footer(
      "Examples:\n"
      "  legbench dashboard &                                  then open http://127.0.0.1:8080/\n"
      "  legbench run scenarios/acceptance_gait.yaml --lockstep   the page follows the run live\n"
      "  legbench dashboard --bind 0.0.0.0 --token lab-secret  for the lab network (open with ?token=lab-secret)\n"
      "  legbench dashboard --security /etc/legbench/security  on a secured lab, as its viewer (docs/security.md)\n"
      "  legbench dashboard --operator-token op-secret         Run/Cancel on the page opened with #operator=op-secret\n"
      "\n"
      "Foxglove Studio / Lichtblick: Open connection > Foxglove WebSocket > ws://127.0.0.1:8080 (every legbench topic\n"
      "is a channel, JSON with a schema). Exit status: 0 on SIGINT/SIGTERM; 2 when it cannot listen or has no page.");
  command->callback([options, &context] { context.exit_code = run_dashboard(*options); });
}

}  // namespace legbench::commands
