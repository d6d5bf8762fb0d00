// DashboardServer against clients that misbehave, over real sockets (issue 13): heads too large
// or malformed, requests with bodies, files that are symlinks, FIFOs or folders, text that is not
// UTF-8, WebSocket messages too large, slow senders, and more connections than it takes.

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include <legbench/bench/dashboard/dashboard_server.h>
#include "tests/support/raw_connection.h"
#include "tests/support/test_directory.h"
#include "tests/support/websocket_client.h"

namespace legbench::dashboard {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;
using test::http_status;
using test::RawConnection;

constexpr auto kReplyTimeout = 20s;  // for an answer that comes at once on an idle machine

// A GET that keeps its connection open afterwards, or not.
std::string get(const std::string& target, bool keep_alive = false) {
  return "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n" + (keep_alive ? "" : "Connection: close\r\n") + "\r\n";
}

class DashboardLimitsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    runs_ = dir_.dir() / "runs";
    fs::create_directories(runs_ / "run-a");
    write(runs_ / "run-a" / "summary.json", R"({"run_id": "a", "scenario": {"name": "s"}})");
    write(runs_ / "run-a" / "report.md", "# the report\n");
    write(dir_.dir() / "secret.txt", "outside the runs folder\n");
  }
  static void write(const fs::path& path, const std::string& text) {
    FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr) << path;
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
  }
  DashboardOptions options() const {
    DashboardOptions o;
    o.port = 0;
    o.runs_dir = runs_;
    o.web_dir = default_web_dir();
    return o;
  }
  // One request on a connection of its own, answered and closed (Connection: close).
  static std::string ask(std::uint16_t port, const std::string& bytes) {
    RawConnection c(port);
    c.send(bytes);
    return c.read_until_closed(kReplyTimeout);
  }
  static int status_of(std::uint16_t port, const std::string& target) {
    return http_status(ask(port, get(target)));
  }
  test::TestDirectory dir_{"legbench_dashboard_limits_"};
  fs::path runs_;
};

TEST_F(DashboardLimitsTest, OversizedAndMalformedHeadsAreAnsweredNotDropped) {
  DashboardServer server(options());
  // A cookie of 20 KiB: 431, said, and the connection closed.
  const std::string big_head = "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nCookie: " + std::string(20 * 1024, 'c') + "\r\n\r\n";
  const std::string too_large = ask(server.port(), big_head);
  EXPECT_EQ(http_status(too_large), 431) << too_large.substr(0, 200);
  EXPECT_NE(too_large.find("Connection: close"), std::string::npos) << too_large.substr(0, 300);
  // Even when the head never ends.
  EXPECT_EQ(http_status(ask(server.port(), "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nX: " + std::string(40 * 1024, 'x'))), 431);
  EXPECT_EQ(http_status(ask(server.port(), get("/" + std::string(5000, 'a')))), 414);
  EXPECT_EQ(http_status(ask(server.port(), "GET /" + std::string(100 * 1024, 'a'))), 414);
  EXPECT_EQ(http_status(ask(server.port(), "NONSENSE\r\n\r\n")), 400);
  EXPECT_EQ(http_status(ask(server.port(), "GET / HTTP/1.1\r\nHost: h\r\nno colon\r\n\r\n")), 400);
  EXPECT_EQ(http_status(ask(server.port(), "GET / HTTP/1.1\r\n\r\n")), 400);  // no Host
  EXPECT_EQ(http_status(ask(server.port(), "GET / HTTP/3.0\r\nHost: h\r\n\r\n")), 505);
  // and the server still serves
  EXPECT_EQ(status_of(server.port(), "/"), 200);
}

TEST_F(DashboardLimitsTest, KeepAliveAndPipelinedRequestsAreAnsweredInOrder) {
  DashboardServer server(options());
  RawConnection c(server.port());
  c.send(get("/api/runs", true) + get("/nothing", true) + get("/static/dashboard.css"));
  const std::string replies = c.read_until_closed(kReplyTimeout);
  const std::size_t second = replies.find("HTTP/1.1", 1);
  const std::size_t third = replies.find("HTTP/1.1", second + 1);
  ASSERT_NE(third, std::string::npos) << replies.substr(0, 2000);
  EXPECT_EQ(http_status(replies), 200);
  EXPECT_EQ(http_status(replies.substr(second)), 404);
  EXPECT_EQ(http_status(replies.substr(third)), 200);
}

TEST_F(DashboardLimitsTest, ABodyIsNotTakenForTheNextRequest) {
  DashboardServer server(options());
  // A body that looks like a request (request smuggling): answered once, then the connection ends.
  const std::string smuggled = get("/api/runs", true);
  RawConnection c(server.port());
  c.send("POST / HTTP/1.1\r\nHost: h\r\nContent-Length: " + std::to_string(smuggled.size()) + "\r\n\r\n" + smuggled);
  const std::string replies = c.read_until_closed(kReplyTimeout);
  EXPECT_TRUE(c.closed());
  EXPECT_EQ(http_status(replies), 405) << replies;
  EXPECT_EQ(replies.find("HTTP/1.1", 1), std::string::npos) << "the body was answered as a request:\n" << replies;
}

TEST_F(DashboardLimitsTest, OnlyRegularFilesInsideTheFoldersAreServed) {
  // A run with a symlink to /etc/passwd, to a file outside, a FIFO, a folder; a symlinked run
  // folder; and a page folder with a symlink in it.
  fs::create_symlink("/etc/passwd", runs_ / "run-a" / "x.log");
  fs::create_symlink(dir_.dir() / "secret.txt", runs_ / "run-a" / "secret.log");
  ASSERT_EQ(::mkfifo((runs_ / "run-a" / "pipe.log").c_str(), 0600), 0);
  fs::create_directories(runs_ / "run-a" / "figures");
  fs::create_directories(dir_.dir() / "elsewhere");
  write(dir_.dir() / "elsewhere" / "summary.json", R"({"run_id": "elsewhere"})");
  fs::create_directory_symlink(dir_.dir() / "elsewhere", runs_ / "run-link");
  const fs::path web = dir_.dir() / "web";
  fs::create_directories(web);
  fs::copy_file(default_web_dir() / "index.html", web / "index.html");
  fs::create_symlink("/etc/passwd", web / "passwd.js");
  DashboardOptions o = options();
  o.web_dir = web;
  DashboardServer server(o);

  const std::string report = ask(server.port(), get("/runs/run-a/report.md"));
  EXPECT_EQ(http_status(report), 200);
  EXPECT_TRUE(report.ends_with("\r\n\r\n# the report\n")) << report;
  EXPECT_NE(report.find("Content-Security-Policy: sandbox"), std::string::npos) << report;
  for (const char* target : {"/runs/run-a/x.log", "/runs/run-a/secret.log", "/runs/run-a/pipe.log",
                             "/runs/run-a/figures", "/runs/run-link/summary.json", "/api/runs/run-link",
                             "/static/passwd.js"}) {
    const std::string reply = ask(server.port(), get(target));
    EXPECT_EQ(http_status(reply), 404) << target << ":\n" << reply.substr(0, 500);
    EXPECT_EQ(reply.find("root:"), std::string::npos) << target;
    EXPECT_EQ(reply.find("outside the runs folder"), std::string::npos) << target;
  }
  EXPECT_EQ(status_of(server.port(), "/"), 200);
  // The listing has neither the symlinked folder nor the files it would not serve.
  const json runs = json::parse(test::http_get("127.0.0.1", server.port(), "/api/runs").body);
  ASSERT_EQ(runs.size(), 1u) << runs.dump();
  EXPECT_EQ(runs[0]["folder"], "run-a");
  const json run = json::parse(test::http_get("127.0.0.1", server.port(), "/api/runs/run-a").body);
  EXPECT_EQ(run["files"], json({"report.md", "summary.json"}));
}

TEST_F(DashboardLimitsTest, TextThatIsNotUtf8IsSentAsReplacementCharacters) {
  write(runs_ / "run-a" / "events.log", "0.5 fault drive.knee: bad \xff\xfe bytes <img src=x onerror=alert(1)>\n");
  DashboardServer server(options());
  const test::HttpReply past = test::http_get("127.0.0.1", server.port(), "/api/runs/run-a");
  ASSERT_EQ(past.status, 200) << past.body;
  const json run = json::parse(past.body);
  EXPECT_EQ(run["events"][0]["text"], "bad \xEF\xBF\xBD\xEF\xBF\xBD bytes <img src=x onerror=alert(1)>");

  // A run on the DDS domain with such a name (any participant can publish one): the server's thread
  // goes on, its feed and API say U+FFFD.
  test::WebSocketOptions ws;
  ws.port = server.port();
  ws.target = "/ws";
  test::WebSocketClient client(ws);
  telemetry::ReceivedBatch batch;
  telemetry::Received<telemetry::RunInfoSample> info;
  info.run_id = "run-\xff";
  info.sample.bench = "bench \"7\"";
  info.sample.scenario = "\xc3<script>";  // a truncated UTF-8 sequence
  batch.run_infos.push_back(info);
  server.deliver(batch);
  std::optional<json> announced;
  const auto deadline = std::chrono::steady_clock::now() + kReplyTimeout;
  while (!announced && std::chrono::steady_clock::now() < deadline) {
    const auto m = client.read(100ms);
    if (!m) continue;
    const json value = json::parse(m->data);
    if (value["type"] == "run" && value.contains("scenario")) announced = value;
  }
  ASSERT_TRUE(announced.has_value()) << "no run message with its scenario on the feed";
  EXPECT_EQ((*announced)["scenario"], "\xEF\xBF\xBD<script>");
  EXPECT_EQ((*announced)["bench"], "bench \"7\"");
  const test::HttpReply live = test::http_get("127.0.0.1", server.port(), "/api/live");
  ASSERT_EQ(live.status, 200);
  EXPECT_EQ(json::parse(live.body)["runs"][0]["run"], "run-\xEF\xBF\xBD") << live.body;
}

TEST_F(DashboardLimitsTest, AWebSocketMessageOverTheLimitClosesWith1009) {
  DashboardOptions o = options();
  o.websocket_message_max_bytes = 1024;
  DashboardServer server(o);
  for (const std::string& subprotocol : {std::string(), std::string("foxglove.websocket.v1")}) {
    test::WebSocketOptions ws;
    ws.port = server.port();
    ws.target = subprotocol.empty() ? "/ws" : "/";
    ws.subprotocol = subprotocol;
    test::WebSocketClient client(ws);
    client.send_text(std::string(1000, 'a'));  // under the limit: nothing happens
    try {
      client.send_text(std::string(64 * 1024, 'a'));
    } catch (const std::runtime_error&) {
      // the server may close before the whole message is out
    }
    const auto deadline = std::chrono::steady_clock::now() + kReplyTimeout;
    while (!client.closed() && std::chrono::steady_clock::now() < deadline) client.read(100ms);
    EXPECT_TRUE(client.closed()) << subprotocol;
    EXPECT_EQ(client.close_code(), 1009) << subprotocol;
  }
}

TEST_F(DashboardLimitsTest, SlowAndIdleConnectionsAreClosed) {
  DashboardOptions o = options();
  o.request_timeout = 300ms;
  DashboardServer server(o);
  RawConnection idle(server.port());
  RawConnection slow(server.port());
  slow.send("GET / HTTP/1.1\r\n");
  // A header line every 50 ms, the head never ending: closed by the server, not held for ever.
  const auto deadline = std::chrono::steady_clock::now() + kReplyTimeout;
  while (std::chrono::steady_clock::now() < deadline && slow.send("X-Slow: 1\r\n")) {
    slow.read_some(1, 50ms);
    if (slow.closed()) break;
  }
  EXPECT_TRUE(slow.closed() || !slow.send("X: 1\r\n")) << "a trickled head kept its connection";
  idle.read_until_closed(kReplyTimeout);
  EXPECT_TRUE(idle.closed()) << "an idle connection stayed open";
  EXPECT_EQ(status_of(server.port(), "/"), 200);
}

TEST_F(DashboardLimitsTest, OverTheConnectionCapClientsAreRefusedWith503UntilOthersClose) {
  DashboardOptions o = options();
  o.max_connections = 4;
  DashboardServer server(o);
  // Four connections, each shown to be taken by a request answered on it (and kept alive).
  std::vector<std::unique_ptr<RawConnection>> held;
  for (int i = 0; i < 4; ++i) {
    held.push_back(std::make_unique<RawConnection>(server.port()));
    held.back()->send(get("/api/live", true));
    ASSERT_EQ(http_status(held.back()->read_some(12, kReplyTimeout)), 200) << "connection " << i;
  }
  const std::string refused = ask(server.port(), get("/"));
  EXPECT_EQ(http_status(refused), 503) << refused;
  EXPECT_NE(refused.find("Retry-After"), std::string::npos) << refused;
  held.clear();
  // Once they are closed (which the server sees as soon as it reads them), new clients are served.
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + kReplyTimeout;
  while ((status = status_of(server.port(), "/api/clients")) != 200 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(status, 200);
  const json clients = json::parse(test::http_get("127.0.0.1", server.port(), "/api/clients").body);
  EXPECT_EQ(clients["max_connections"], 4);
  EXPECT_GE(clients["refused"].get<int>(), 1);
}

}  // namespace
}  // namespace legbench::dashboard
