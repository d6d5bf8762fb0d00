#pragma once
// DashboardServer: the lab dashboard's HTTP + WebSocket server (Boost.Beast, one thread of its own).
// It serves the page, the telemetry and the benches' status; with an operator token it also takes the
// operator's actions and hands them to the bench service (bench_feed.h). Without one it is read-only.
//
//   GET /                      the page (web/index.html); /static/<file> its other files
//   GET /vendor/chart.js       Chart.js from Debian's libjs-chart.js (never a CDN: the lab may be offline)
//   GET /api/live              the runs on the domain now (LiveRuns::summary)
//   GET /api/runs              the past runs in --runs DIR (past_runs.h)
//   GET /api/runs/<folder>     one past run: summary, events, plot streams, files
//   GET /runs/<folder>/<file>  a file of a past run (report, samples.csv, bus.log, figures)
//   GET /api/clients           the connected clients: queued, sent, dropped
//   GET /api/bench             the benches' last BenchStatus and the replies heard (bench_json.h)
//   GET /api/operator          operator only: the scenarios a run may be started with, whether arming is there
//   POST /api/run              operator only: {"scenario", "lockstep", "cycles"} -> a RunRequest (202)
//   POST /api/cancel           operator only: {"request"} -> a RunCancel (202)
//   POST /api/arm              operator only: {"request"} -> armed through the bench's arm socket
//                              (--arm-socket); 501 when the dashboard has none
//   WS  /ws                    the page's live feed (live_runs.h and bench_json.h messages, plus
//                              {"type":"hello"} first and {"type":"client", "drops", "queued"} each second)
//   WS  any path, subprotocol foxglove.websocket.v1: Foxglove Studio / Lichtblick (foxglove_protocol.h)
//
// With a token, every request must carry it (?token=..., or "Authorization: Bearer ..."), else 401.
// An operator action must also carry the operator token in the header "X-Legbench-Operator" (never a
// cookie or the URL: a page of another site cannot send that header without a CORS preflight, which
// this server never grants), come from the dashboard's own origin when the browser says one (Origin),
// and be application/json; else 403 (415). Without an operator token every action is 403.
// Files are served only when they are regular files inside their folder, reached without a symlink
// (confined_directory.h); anything else is 404, as if it were not there.
// Samples come from another thread through deliver(); the server's own thread does everything else.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include <legbench/bench/dashboard/http_limits.h>
#include <legbench/bench/service/service_messages.h>
#include <legbench/bench/telemetry/dds_recorder.h>

namespace legbench::dashboard {

// The page's files: share/legbench/web of an installed tree, or the source tree's bench/dashboard/web
// (bench/config/data_paths.h); empty when neither is found.
std::filesystem::path default_web_dir();
// /usr/share/javascript/chart.js/chart.min.js (Debian's libjs-chart.js).
std::filesystem::path default_chart_js();
// The shipped scenarios (scenarios/*.yaml of the source tree, share/legbench/scenarios installed).
std::filesystem::path default_scenarios_dir();

// How the operator's actions reach the benches (BenchFeed in `legbench dashboard`). Called on the
// server's thread; false: not sent, the reason in the string.
struct BenchActions {
  std::function<bool(const service::RunRequestMessage&, std::string*)> submit;
  std::function<bool(const service::RunCancelMessage&, std::string*)> cancel;
  // The bench host's arm socket (bench/service/arm_socket.h): "" armed, else why not; empty: no arming here.
  std::function<std::string(const std::string& request_id)> arm;
};

struct DashboardOptions {
  std::string bind = "127.0.0.1";
  std::uint16_t port = 8080;  // 0: any free port (port() tells which)
  std::string token;          // empty: no token asked for
  std::string operator_token; // empty: read-only, every action 403
  std::filesystem::path scenarios_dir = default_scenarios_dir();  // what a run from the page may be
  std::filesystem::path runs_dir = "runs";
  std::filesystem::path web_dir = default_web_dir();    // the page's static files
  std::filesystem::path chart_js = default_chart_js();  // Chart.js
  std::size_t client_queue = 64;      // droppable messages queued per client before the oldest go
  std::size_t client_queue_total = 4096;  // messages of any kind before a client is closed as stalled
  // The kernel's send buffer per connection: small, so that a slow client's backlog stays in the
  // bounded queue above (counted, dropped oldest first) instead of ageing in a large socket buffer.
  int socket_send_buffer_bytes = 64 * 1024;

  // Limits, so that no client (or many) can take the server's descriptors, memory or thread.
  // Connections open at once, HTTP and WebSocket: one more is answered 503 and closed at once.
  std::size_t max_connections = 256;
  // A request head must be in within this of the connection (or its previous response): slow
  // senders and idle keep-alive connections are closed.
  std::chrono::milliseconds request_timeout{10'000};
  // A response that makes no progress for this long (a client that does not read) is given up.
  std::chrono::milliseconds write_stall_timeout{30'000};
  HttpLimits http_limits;  // 414 / 431 (http_request_parser.h)
  // The largest WebSocket message (and so frame) taken from a client: closed with 1009 beyond it.
  std::size_t websocket_message_max_bytes = 64 * 1024;
};

class DashboardServer {
 public:
  // Binds and listens; std::runtime_error naming the address when it cannot.
  explicit DashboardServer(DashboardOptions options);
  DashboardServer(const DashboardServer&) = delete;
  DashboardServer& operator=(const DashboardServer&) = delete;
  ~DashboardServer();  // stops and joins the server's thread

  std::uint16_t port() const;
  // Thread-safe: samples taken by the DDS subscriber, handed to the server's thread.
  void deliver(telemetry::ReceivedBatch batch);
  // Thread-safe: the number of daemons (RunStatus writers) the subscriber is matched with.
  void set_matched_daemons(std::size_t daemons);
  // Thread-safe: a bench's status and the service's replies, from BenchFeed's thread.
  void deliver_bench(service::BenchStatusMessage status);
  void deliver_reply(service::RunReplyMessage reply);
  // Thread-safe: how the operator's actions reach the benches (none until then: 503).
  void set_actions(BenchActions actions);
  // Thread-safe: stops serving (the destructor does it too).
  void stop();

  class Impl;  // dashboard_server.cpp; public only so that its sessions can name it

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace legbench::dashboard
