// The operator actions' security over plain HTTP, against the built `legbench dashboard` (issue 15):
// without the operator token, from another site, with a path for a scenario or a body too large, an
// action is refused and nothing is sent to a bench.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include <legbench/bench/commands/child_process.h>
#include "tests/support/background_process.h"
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"
#include "tests/support/websocket_client.h"

namespace legbench::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;
using Headers = std::vector<std::pair<std::string, std::string>>;

// `legbench dashboard` with `extra` options on a domain of its own (or a service's); its port once it listens.
class Dashboard {
 public:
  Dashboard(const fs::path& dir, const std::vector<std::string>& extra, std::uint32_t domain = process_test_domain())
      : dir_(dir) {
    std::vector<std::string> argv{LEGBENCH_CLI, "dashboard", "--domain", std::to_string(domain), "--port", "0",
                                  "--port-file", (dir / "port").string(), "--runs", dir.string()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    child_ = std::make_unique<commands::ChildProcess>(argv, dir / "dashboard.out", dir / "dashboard.err");
  }
  std::uint16_t port() {
    const auto bound = std::chrono::steady_clock::now() + 60s;
    while (read_file(dir_ / "port").empty() && std::chrono::steady_clock::now() < bound) std::this_thread::sleep_for(50ms);
    const std::string text = read_file(dir_ / "port");
    return text.empty() ? 0 : static_cast<std::uint16_t>(std::stoi(text));
  }
  std::string err() const { return read_file(dir_ / "dashboard.err"); }

 private:
  fs::path dir_;
  std::unique_ptr<commands::ChildProcess> child_;
};

const Headers kOperator = {{"X-Legbench-Operator", "act"}, {"Content-Type", "application/json"}};
const std::string kRun = R"({"scenario": "acceptance_gait.yaml", "lockstep": true, "cycles": 1})";

std::string error_of(const HttpReply& reply) {
  const json answer = json::parse(reply.body, nullptr, false);
  return answer.is_object() ? answer.value("error", "") : reply.body;
}

TEST(DashboardActions, AreRefusedWithoutTheOperatorTokenFromAnotherSiteOrWithAPath) {
  const TestDirectory dir("dashboard_actions_");
  Dashboard dashboard(dir.dir(), {"--operator-token", "act"});
  const std::uint16_t port = dashboard.port();
  ASSERT_NE(port, 0) << dashboard.err();
  const auto post = [&](const std::string& route, const std::string& body, const Headers& headers) {
    return http_post("127.0.0.1", port, route, body, headers);
  };

  const HttpReply none = post("/api/run", kRun, {{"Content-Type", "application/json"}});
  EXPECT_EQ(none.status, 403) << none.body;
  EXPECT_EQ(post("/api/run", kRun, {{"X-Legbench-Operator", "guess"}, {"Content-Type", "application/json"}}).status, 403);
  // The operator token where a browser would put it by itself, or a link would: not taken.
  EXPECT_EQ(post("/api/run", kRun, {{"Cookie", "X-Legbench-Operator=act"}, {"Content-Type", "application/json"}}).status, 403);
  EXPECT_EQ(post("/api/run?operator=act", kRun, {{"Content-Type", "application/json"}}).status, 403);
  EXPECT_EQ(post("/api/run", kRun, {{"Authorization", "Bearer act"}, {"Content-Type", "application/json"}}).status, 403);
  // From a page of another site (its script cannot set the header without a preflight, but says where it is).
  Headers cross = kOperator;
  cross.emplace_back("Origin", "http://attacker.invalid");
  const HttpReply foreign = post("/api/run", kRun, cross);
  EXPECT_EQ(foreign.status, 403) << foreign.body;
  EXPECT_NE(error_of(foreign).find("another origin"), std::string::npos) << foreign.body;
  // A form's body, not JSON.
  EXPECT_EQ(post("/api/run", "scenario=acceptance_gait.yaml", {{"X-Legbench-Operator", "act"},
                                                                {"Content-Type", "application/x-www-form-urlencoded"}}).status,
            415);

  // A scenario is a plain name in the scenarios folder, never a path
  for (const std::string& name : std::vector<std::string>{"../scenarios/acceptance_gait.yaml", "/etc/passwd",
                                                          std::string(LEGBENCH_SOURCE_DIR) + "/scenarios/acceptance_gait.yaml"}) {
    const HttpReply path = post("/api/run", json{{"scenario", name}}.dump(), kOperator);
    EXPECT_EQ(path.status, 400) << name << ": " << path.body;
  }
  EXPECT_EQ(post("/api/run", R"({"scenario": "no_such_scenario.yaml"})", kOperator).status, 404);
  // and a body is small
  EXPECT_EQ(post("/api/run", std::string(5000, ' ') + kRun, kOperator).status, 413);

  // Arming is not on the service yet; the routes take only their method
  const HttpReply arm = post("/api/arm", R"({"request": "dashboard-1"})", kOperator);
  EXPECT_EQ(arm.status, 501) << arm.body;
  EXPECT_EQ(error_of(arm), "arming is not available on this bench");
  EXPECT_EQ(http_get("127.0.0.1", port, "/api/run", kOperator).status, 405);
  EXPECT_EQ(post("/api/runs", "{}", kOperator).status, 405);

  // What the operator may start: the shipped scenarios, by name
  const HttpReply scenarios = http_get("127.0.0.1", port, "/api/operator", kOperator);
  ASSERT_EQ(scenarios.status, 200) << scenarios.body;
  const json names = json::parse(scenarios.body)["scenarios"];
  EXPECT_NE(std::find(names.begin(), names.end(), "acceptance_gait.yaml"), names.end()) << scenarios.body;
  EXPECT_EQ(http_get("127.0.0.1", port, "/api/operator").status, 403);

  // A well-formed action is sent (202), with an id of its own, though no bench may be there to hear it
  const HttpReply sent = post("/api/cancel", R"({"request": "dashboard-1"})", kOperator);
  EXPECT_EQ(sent.status, 202) << sent.body;
}

TEST(DashboardActions, AReadOnlyDashboardRefusesEveryAction) {
  const TestDirectory dir("dashboard_read_only_");
  Dashboard dashboard(dir.dir(), {"--token", "look"});
  const std::uint16_t port = dashboard.port();
  ASSERT_NE(port, 0) << dashboard.err();
  Headers headers = kOperator;
  headers.emplace_back("Authorization", "Bearer look");
  for (const char* route : {"/api/run", "/api/cancel", "/api/arm"}) {
    const HttpReply refused = http_post("127.0.0.1", port, route, kRun, headers);
    EXPECT_EQ(refused.status, 403) << route << ": " << refused.body;
    EXPECT_NE(error_of(refused).find("read-only"), std::string::npos) << refused.body;
  }
  // The read token still comes first
  EXPECT_EQ(http_post("127.0.0.1", port, "/api/run", kRun, kOperator).status, 401);
  const HttpReply bench = http_get("127.0.0.1", port, "/api/bench", {{"Authorization", "Bearer look"}});
  ASSERT_EQ(bench.status, 200) << bench.body;
  EXPECT_EQ(json::parse(bench.body)["operator_actions"], false);
}

// The dashboard lives longer than any request: one that has finished must not stay in its writer's
// history, where a service started later (which does not know the id) would take it and run it again.
TEST(DashboardActions, ARestartedServiceIsNotHandedAFinishedRequestAgain) {
  const TestDirectory dir("dashboard_restart_");
  const std::uint32_t domain = process_test_domain();
  const auto serve = [&](const std::string& name) {
    return std::make_unique<BackgroundProcess>(shell_quote(LEGBENCH_CLI) + " serve --domain " + std::to_string(domain) +
                                                   " --out " + shell_quote((dir.dir() / name).string()),
                                               dir.dir(), name);
  };
  auto first = serve("first");
  ASSERT_TRUE(first->wait_for_output("bench idle", 120000ms)) << first->err();
  Dashboard dashboard(dir.dir(), {"--operator-token", "act"}, domain);
  const std::uint16_t port = dashboard.port();
  ASSERT_NE(port, 0) << dashboard.err();

  // Given a request from the dashboard that ran to its end, and whose end the dashboard has heard
  const HttpReply sent = http_post("127.0.0.1", port, "/api/run", kRun, kOperator);
  ASSERT_EQ(sent.status, 202) << sent.body;
  const std::string request = json::parse(sent.body)["request"].get<std::string>();
  ASSERT_TRUE(first->wait_for_output("request " + request + ": finished", 240000ms)) << first->err();
  const auto heard = [&] {
    const json bench = json::parse(http_get("127.0.0.1", port, "/api/bench").body);
    for (const json& reply : bench["replies"]) {
      if (reply["request"] == request && reply["kind"] == "finished") return true;
    }
    return false;
  };
  const auto heard_bound = std::chrono::steady_clock::now() + 60s;
  while (!heard() && std::chrono::steady_clock::now() < heard_bound) std::this_thread::sleep_for(100ms);
  ASSERT_TRUE(heard());
  first->terminate();
  ASSERT_TRUE(first->wait_for_exit(60000ms).has_value()) << first->err();

  // When the service starts again and runs another request (after it has matched the dashboard)
  auto second = serve("second");
  ASSERT_TRUE(second->wait_for_output("bench idle", 120000ms)) << second->err();
  const CliRun probe = run_command(shell_quote(LEGBENCH_CLI) + " submit " +
                                       shell_quote(std::string(LEGBENCH_SOURCE_DIR) + "/scenarios/acceptance_gait.yaml") +
                                       " --lockstep --cycles 1 --timeout 60 --domain " + std::to_string(domain),
                                   dir.dir());
  EXPECT_EQ(probe.exit_code, 0) << probe.err;
  second->terminate();
  ASSERT_TRUE(second->wait_for_exit(60000ms).has_value()) << second->err();

  // Then it never took the dashboard's finished request
  EXPECT_EQ(second->err().find("request " + request), std::string::npos) << second->err();
  EXPECT_NE(second->err().find(" from "), std::string::npos) << second->err();  // it took the probe
}

// The Arm button's route on the bench host: the dashboard given the service's arm socket arms a run
// that waits for an operator (`serve --require-arm`), and the run then happens.
TEST(DashboardActions, AnOperatorArmsARequestedRunThroughTheServicesArmSocket) {
  const TestDirectory dir("dashboard_arm_");
  const std::uint32_t domain = process_test_domain();
  const std::string socket = (dir.dir() / "arm.sock").string();
  BackgroundProcess service(shell_quote(LEGBENCH_CLI) + " serve --require-arm --arm-socket " + shell_quote(socket) +
                                " --domain " + std::to_string(domain) + " --out " + shell_quote((dir.dir() / "runs").string()),
                            dir.dir(), "serve");
  ASSERT_TRUE(service.wait_for_output("bench idle", 120000ms)) << service.err();
  Dashboard dashboard(dir.dir(), {"--operator-token", "act", "--arm-socket", socket}, domain);
  const std::uint16_t port = dashboard.port();
  ASSERT_NE(port, 0) << dashboard.err();

  const HttpReply sent = http_post("127.0.0.1", port, "/api/run", kRun, kOperator);
  ASSERT_EQ(sent.status, 202) << sent.body;
  const std::string request = json::parse(sent.body)["request"].get<std::string>();
  ASSERT_TRUE(service.wait_for_output("request " + request + ": accepted", 60000ms)) << service.err();
  EXPECT_FALSE(service.wait_for_output("request " + request + ": started", 1000ms));  // waits for its arm

  const HttpReply unknown = http_post("127.0.0.1", port, "/api/arm", R"({"request": "no-such-request"})", kOperator);
  EXPECT_EQ(unknown.status, 409) << unknown.body;
  const HttpReply armed = http_post("127.0.0.1", port, "/api/arm", json{{"request", request}}.dump(), kOperator);
  EXPECT_EQ(armed.status, 200) << armed.body;
  EXPECT_TRUE(service.wait_for_output("request " + request + ": finished", 240000ms)) << service.err();
  service.terminate();
  EXPECT_EQ(service.wait_for_exit(60000ms), 0);
}

}  // namespace
}  // namespace legbench::test
