// DashboardServer in this process over real sockets: the page's feed and the Foxglove protocol seen
// by a real WebSocket client (tests/support/websocket_client.h), HTTP routes, the token, and that the
// server is read-only. The samples are handed to it as its DDS subscriber hands them (deliver()).

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include <legbench/bench/dashboard/dashboard_server.h>
#include <legbench/bench/dashboard/foxglove_protocol.h>
#include "tests/support/test_directory.h"
#include "tests/support/websocket_client.h"

namespace legbench::dashboard {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using test::WebSocketClient;

telemetry::ReceivedBatch a_run(const std::string& run_id, int samples) {
  telemetry::ReceivedBatch batch;
  telemetry::Received<telemetry::RunInfoSample> info;
  info.run_id = run_id;
  info.sample.bench = "bench-7";
  info.sample.scenario = "seed_swing";
  info.sample.lockstep = true;
  info.sample.period_s = 0.002;
  batch.run_infos.push_back(info);
  for (int i = 0; i < samples; ++i) {
    telemetry::Received<telemetry::JointStateSample> s;
    s.run_id = run_id;
    s.seq = static_cast<std::uint64_t>(i);
    s.source_time_ns = 1'700'000'000'000'000'000LL + i * 2'000'000LL;
    s.sample.run_time_ns = i * 2'000'000LL;
    s.sample.phase = "gait";
    s.sample.joints[0].target_position_rad = 0.001 * i;
    s.sample.joints[0].actual_position_rad = i == 5 ? 1.0 : 0.001 * i;  // one spike
    batch.joint_states.push_back(s);
  }
  telemetry::Received<telemetry::EventSample> event;
  event.run_id = run_id;
  event.sample.severity = telemetry::Severity::fault;
  event.sample.source = "supervisor";
  event.sample.text = "knee drive is in CiA 402 Fault";
  batch.events.push_back(event);
  telemetry::Received<telemetry::AcceptanceResultSample> result;
  result.run_id = run_id;
  result.sample.passed = false;
  result.sample.add({"following_error_knee", 0.7, 0.5, telemetry::CheckState::failed, "deg"});
  batch.acceptance_results.push_back(result);
  return batch;
}

class DashboardServerTest : public ::testing::Test {
 protected:
  DashboardOptions options() {
    DashboardOptions o;
    o.port = 0;
    o.runs_dir = dir_.dir() / "runs";
    o.web_dir = default_web_dir();
    return o;
  }
  test::WebSocketOptions ws(std::uint16_t port, const std::string& target = "/ws") {
    test::WebSocketOptions o;
    o.port = port;
    o.target = target;
    return o;
  }
  // Reads feed messages until one of `type` (for `run`, when given) comes; nullopt after the timeout.
  static std::optional<json> until(WebSocketClient& client, const std::string& type, std::chrono::milliseconds timeout = 5s) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      const auto m = client.read(100ms);
      if (!m) continue;
      json value = json::parse(m->data);
      if (value["type"] == type) return value;
    }
    return std::nullopt;
  }
  test::TestDirectory dir_{"legbench_dashboard_"};
};

TEST_F(DashboardServerTest, ThePageFeedSaysHelloThenTheRunItsEventsPointsAndVerdict) {
  DashboardServer server(options());
  WebSocketClient client(ws(server.port()));
  const auto hello = until(client, "hello");
  ASSERT_TRUE(hello.has_value());
  server.deliver(a_run("run-1", 10));
  const auto run = until(client, "run");
  ASSERT_TRUE(run.has_value());
  EXPECT_EQ((*run)["run"], "run-1");
  const auto event = until(client, "event");
  ASSERT_TRUE(event.has_value());
  EXPECT_EQ((*event)["severity"], "fault");
  EXPECT_EQ((*event)["source"], "supervisor");
  const auto acceptance = until(client, "acceptance");
  ASSERT_TRUE(acceptance.has_value());
  EXPECT_EQ((*acceptance)["passed"], false);
  EXPECT_EQ((*acceptance)["checks"][0]["name"], "following_error_knee");
  EXPECT_EQ((*acceptance)["checks"][0]["unit"], "deg");
  // The ten samples come as one envelope point (the next flush, within 20 ms): the spike survives.
  const auto series = until(client, "series");
  ASSERT_TRUE(series.has_value());
  EXPECT_EQ((*series)["stream"], "joints");
  const json& point = (*series)["points"][0];
  EXPECT_EQ(point["n"], 10);
  EXPECT_NEAR(point["max"][1].get<double>(), 1.0 * 180 / M_PI, 1e-9);  // knee.actual_deg
  EXPECT_NEAR(point["last"][1].get<double>(), 0.009 * 180 / M_PI, 1e-9);
  EXPECT_NEAR(point["t"][1].get<double>(), 0.018, 1e-12);
}

TEST_F(DashboardServerTest, AClientThatComesLateGetsTheRunSoFar) {
  DashboardServer server(options());
  server.deliver(a_run("run-2", 10));
  {
    // Wait until the server has taken it (its API says so).
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (std::chrono::steady_clock::now() < deadline &&
           json::parse(test::http_get("127.0.0.1", server.port(), "/api/live").body)["runs"].empty()) {
      std::this_thread::sleep_for(20ms);
    }
  }
  std::this_thread::sleep_for(100ms);  // a few flushes: the points are made
  WebSocketClient client(ws(server.port()));
  EXPECT_TRUE(until(client, "run").has_value());
  EXPECT_TRUE(until(client, "event").has_value());
  EXPECT_TRUE(until(client, "series").has_value());
  EXPECT_TRUE(until(client, "acceptance").has_value());
}

TEST_F(DashboardServerTest, FoxgloveHandshakeAdvertiseSubscribeAndMessageData) {
  DashboardServer server(options());
  test::WebSocketOptions o = ws(server.port(), "/");
  o.subprotocol = std::string(foxglove::kSubprotocol);
  WebSocketClient client(o);
  EXPECT_EQ(client.subprotocol(), foxglove::kSubprotocol);
  const auto info = client.read(5s);
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(json::parse(info->data)["op"], "serverInfo");
  const auto advertise = client.read(5s);
  ASSERT_TRUE(advertise.has_value());
  const json channels = json::parse(advertise->data)["channels"];
  std::uint32_t joint_state_channel = 0;
  for (const json& c : channels) {
    if (c["topic"] == "/legbench/JointState") joint_state_channel = c["id"];
  }
  ASSERT_NE(joint_state_channel, 0u) << advertise->data;
  client.send_text(json{{"op", "subscribe"}, {"subscriptions", {{{"id", 42}, {"channelId", joint_state_channel}}}}}.dump());
  std::this_thread::sleep_for(200ms);  // the subscription is in before the samples
  server.deliver(a_run("run-3", 3));
  for (int i = 0; i < 3; ++i) {
    const auto m = client.read(5s);
    ASSERT_TRUE(m.has_value()) << "message data " << i;
    ASSERT_TRUE(m->binary);
    ASSERT_GT(m->data.size(), 13u);
    const auto byte = [&](std::size_t k) { return static_cast<std::uint64_t>(static_cast<unsigned char>(m->data[k])); };
    EXPECT_EQ(byte(0), foxglove::kMessageDataOpcode);
    std::uint64_t subscription = 0, timestamp = 0;
    for (int k = 0; k < 4; ++k) subscription |= byte(1 + k) << (8 * k);
    for (int k = 0; k < 8; ++k) timestamp |= byte(5 + k) << (8 * k);
    EXPECT_EQ(subscription, 42u);
    EXPECT_EQ(timestamp, 1'700'000'000'000'000'000ULL + i * 2'000'000ULL);
    const json payload = json::parse(m->data.substr(13));
    EXPECT_EQ(payload["run_id"], "run-3");
    EXPECT_EQ(payload["seq"], i);
    EXPECT_DOUBLE_EQ(payload["joints"][0]["target_position_rad"].get<double>(), 0.001 * i);
  }
  // After unsubscribing nothing more comes; a publish attempt is answered with a status.
  client.send_text(R"({"op":"unsubscribe","subscriptionIds":[42]})");
  std::this_thread::sleep_for(200ms);
  server.deliver(a_run("run-4", 3));
  client.send_text(R"({"op":"clientAdvertise","channels":[]})");
  const auto status = client.read(5s);
  ASSERT_TRUE(status.has_value());
  EXPECT_FALSE(status->binary) << "message data after unsubscribe";
  EXPECT_EQ(json::parse(status->data)["op"], "status");
  EXPECT_FALSE(client.read(300ms).has_value());
}

TEST_F(DashboardServerTest, ATokenIsAskedOfEveryRequest) {
  DashboardOptions o = options();
  o.token = "lab secret";
  DashboardServer server(o);
  EXPECT_EQ(test::http_get("127.0.0.1", server.port(), "/").status, 401);
  EXPECT_EQ(test::http_get("127.0.0.1", server.port(), "/api/runs").status, 401);
  EXPECT_EQ(test::http_get("127.0.0.1", server.port(), "/?token=wrong").status, 401);
  EXPECT_EQ(test::http_get("127.0.0.1", server.port(), "/?token=lab%20secret").status, 200);
  EXPECT_EQ(test::http_get("127.0.0.1", server.port(), "/api/runs", {{"Authorization", "Bearer lab secret"}}).status, 200);
  // The page's scripts and style hold no data, and a browser's <script src> cannot carry the token.
  EXPECT_EQ(test::http_get("127.0.0.1", server.port(), "/static/dashboard.js").status, 200);
  EXPECT_THROW(WebSocketClient(ws(server.port())), std::runtime_error);
  test::WebSocketOptions with_token = ws(server.port(), "/ws?token=lab%20secret");
  WebSocketClient client(with_token);
  EXPECT_TRUE(until(client, "hello").has_value());
}

TEST_F(DashboardServerTest, ServesThePageChartJsAndNothingElse) {
  DashboardServer server(options());
  const test::HttpReply page = test::http_get("127.0.0.1", server.port(), "/");
  EXPECT_EQ(page.status, 200);
  EXPECT_NE(page.body.find("legbench dashboard"), std::string::npos);
  EXPECT_EQ(page.headers.at("content-type"), "text/html; charset=utf-8");
  EXPECT_EQ(test::http_get("127.0.0.1", server.port(), "/static/dashboard.js").status, 200);
  const test::HttpReply chart = test::http_get("127.0.0.1", server.port(), "/vendor/chart.js");
  if (std::filesystem::exists(default_chart_js())) {
    EXPECT_EQ(chart.status, 200);
    EXPECT_NE(chart.body.find("Chart"), std::string::npos);
  } else {
    EXPECT_EQ(chart.status, 404);
    EXPECT_NE(chart.body.find("libjs-chart.js"), std::string::npos);
  }
  EXPECT_EQ(test::http_get("127.0.0.1", server.port(), "/static/..%2F..%2Fetc%2Fpasswd").status, 404);
  EXPECT_EQ(test::http_get("127.0.0.1", server.port(), "/runs/../x").status, 404);
  EXPECT_EQ(test::http_get("127.0.0.1", server.port(), "/nothing").status, 404);
  EXPECT_EQ(test::http_get("127.0.0.1", server.port(), "/api/runs").body, "[]");
}

TEST(DashboardDefaults, ListensOnLoopbackOnly) {
  EXPECT_EQ(DashboardOptions{}.bind, "127.0.0.1");
}

}  // namespace
}  // namespace legbench::dashboard
