// `legbench dashboard` as the built binary, with the real daemon streaming a lockstep run over real
// Cyclone DDS: a live page client gets the run, its phases, plot points and verdict and drops nothing;
// a stalled client (it stops reading) costs a bounded queue whose drops are counted, and slows neither
// the live client nor the daemon (telemetry loss 0); a Foxglove client gets every JointState of the
// run in order; the past runs API serves the run folder the daemon wrote; and the command's defaults
// and warnings (loopback, --bind elsewhere).

#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include <legbench/bench/commands/child_process.h>
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"
#include "tests/support/websocket_client.h"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using legbench::test::read_file;
using legbench::test::shell_quote;
using nlohmann::json;

// Bounds on waits, never asserted on: they only keep a failing test from hanging.
constexpr auto kStartBound = 30s;

// A domain of its own (the other tests' rules: telemetry 1..200 by pid*7, RunCommand 100..199, record
// 201..232; this one by pid*13 over 1..200 — a clash needs two tests with that domain at once).
std::uint32_t dashboard_domain() {
  static std::atomic<std::uint32_t> counter{0};
  return 1 + (static_cast<std::uint32_t>(::getpid()) * 13 + counter.fetch_add(1)) % 200;
}

class DashboardProcess {
 public:
  DashboardProcess(const fs::path& dir, const std::string& args)
      : port_file_(dir / "dashboard.port"), out_(dir / "dashboard.out"), err_(dir / "dashboard.err") {
    std::vector<std::string> argv = {LEGBENCH_CLI, "dashboard", "--port", "0", "--port-file", port_file_.string()};
    std::istringstream words(args);
    for (std::string w; words >> w;) argv.push_back(w);
    child_.emplace(argv, out_, err_);
  }
  // The port once it listens; 0 when it did not within the bound.
  std::uint16_t port() {
    const auto bound = std::chrono::steady_clock::now() + kStartBound;
    while (std::chrono::steady_clock::now() < bound) {
      if (fs::exists(port_file_)) return static_cast<std::uint16_t>(std::stoi(read_file(port_file_)));
      std::this_thread::sleep_for(20ms);
    }
    return 0;
  }
  std::string out() const { return read_file(out_); }
  std::string err() const { return read_file(err_); }

 private:
  fs::path port_file_, out_, err_;
  std::optional<legbench::commands::ChildProcess> child_;
};

json api(std::uint16_t port, const std::string& target) {
  return json::parse(legbench::test::http_get("127.0.0.1", port, target).body);
}

class DashboardRun : public ::testing::Test {
 protected:
  legbench::test::TestDirectory dir_{"legbench_dashboard_run_"};
};

TEST_F(DashboardRun, ALiveClientKeepsUpWhileAStalledOneDropsAndTheDaemonLosesNothing) {
  const std::string domain = std::to_string(dashboard_domain());
  const fs::path runs = dir_.dir() / "runs";
  DashboardProcess dashboard(dir_.dir(), "--domain " + domain + " --runs " + runs.string() + " --client-queue 16 --socket-buffer 4096");
  const std::uint16_t port = dashboard.port();
  ASSERT_NE(port, 0) << dashboard.err();

  legbench::test::WebSocketOptions live_options;
  live_options.port = port;
  live_options.target = "/ws";
  legbench::test::WebSocketClient live(live_options);
  legbench::test::WebSocketOptions stalled_options = live_options;
  // It never reads; with small socket buffers on both sides its backlog is soon in the server's queue
  // (a few KiB against some 200 KiB of plot data in a lockstep run).
  stalled_options.receive_buffer_bytes = 4096;
  legbench::test::WebSocketClient stalled(stalled_options);
  legbench::test::WebSocketOptions foxglove_options = live_options;
  foxglove_options.target = "/";
  foxglove_options.subprotocol = "foxglove.websocket.v1";
  legbench::test::WebSocketClient foxglove(foxglove_options);
  std::uint32_t joint_state_channel = 0;
  for (int i = 0; i < 2 && joint_state_channel == 0; ++i) {
    const auto m = foxglove.read(10s);
    ASSERT_TRUE(m.has_value());
    const json message = json::parse(m->data);
    if (message["op"] != "advertise") continue;
    for (const json& c : message["channels"]) {
      if (c["topic"] == "/legbench/JointState") joint_state_channel = c["id"];
    }
  }
  ASSERT_NE(joint_state_channel, 0u);
  foxglove.send_text(json{{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", joint_state_channel}}}}}.dump());

  // The run starts after the clients connected; the daemon runs in a thread while this one reads.
  legbench::test::CliRun daemon;
  std::atomic<bool> daemon_done{false};
  std::thread run([&] {
    daemon = legbench::test::run_legbench("run scenarios/acceptance_gait.yaml --lockstep --quiet --domain " + domain +
                                              " --out " + shell_quote(runs.string()),
                                          dir_.dir());
    daemon_done.store(true);
  });
  std::string run_id;
  std::vector<std::string> phases;
  std::size_t points = 0, samples_in_points = 0;
  std::optional<json> acceptance;
  std::uint64_t live_drops = 0;
  std::vector<std::uint64_t> foxglove_seq;
  const auto bound = std::chrono::steady_clock::now() + 120s;
  while (std::chrono::steady_clock::now() < bound && !(acceptance && daemon_done.load())) {
    // Both live clients are read; the stalled one is not.
    for (int i = 0; i < 200; ++i) {
      const auto m = live.read(i == 0 ? 20ms : 0ms);
      if (!m) break;
      const json message = json::parse(m->data);
      const std::string type = message["type"];
      if (type == "run" && run_id.empty()) run_id = message["run"];
      if (type == "phase") phases.push_back(message["phase"]);
      if (type == "series" && message["stream"] == "joints") {
        for (const json& p : message["points"]) {
          ++points;
          samples_in_points += p["n"].get<std::size_t>();
        }
      }
      if (type == "acceptance") acceptance = message;
      if (type == "client") live_drops = message["drops"];
    }
    for (int i = 0; i < 2000; ++i) {
      const auto m = foxglove.read(0ms);
      if (!m) break;
      if (m->binary && m->data.size() > 13) {
        const json payload = json::parse(m->data.substr(13));
        foxglove_seq.push_back(payload["seq"]);
      }
    }
  }
  run.join();
  // What is still on its way to the Foxglove client.
  for (auto m = foxglove.read(500ms); m; m = foxglove.read(500ms)) {
    if (m->binary && m->data.size() > 13) foxglove_seq.push_back(json::parse(m->data.substr(13))["seq"]);
  }
  ASSERT_EQ(daemon.exit_code, 0) << daemon.err;
  ASSERT_TRUE(acceptance.has_value()) << "no verdict on the live client";
  EXPECT_EQ((*acceptance)["passed"], true);
  EXPECT_EQ((*acceptance)["run"], run_id);
  // Every phase the loop went through, once each, in order: as the daemon's samples.csv has them (a
  // lockstep run has no cycle in connect: the drives boot before the first SYNC).
  std::vector<std::string> recorded;
  {
    std::istringstream rows(read_file(fs::directory_iterator(runs)->path() / "samples.csv"));
    std::string row;
    std::getline(rows, row);  // the header; phase is the third column
    while (std::getline(rows, row)) {
      const std::size_t a = row.find(',');
      const std::size_t b = row.find(',', a + 1);
      const std::string cell = row.substr(b + 1, row.find(',', b + 1) - b - 1);
      if (recorded.empty() || recorded.back() != cell) recorded.push_back(cell);
    }
  }
  EXPECT_EQ(phases, recorded);
  EXPECT_NE(std::find(phases.begin(), phases.end(), "gait"), phases.end());

  // The daemon's own account: nothing lost on DDS, however the stalled client fared.
  const json report = json::parse(read_file(fs::directory_iterator(runs)->path() / "summary.json"));
  EXPECT_EQ(report["recording"]["lost"], 0);
  const std::size_t cycles = report["cycles"];
  // The live client got every sample of the run inside its points (downsampled, not lost), and no drop.
  EXPECT_GT(points, 10u);
  EXPECT_EQ(samples_in_points, cycles);
  EXPECT_LT(points, cycles / 5) << "the server did not downsample";
  const json clients = api(port, "/api/clients");
  std::uint64_t stalled_drops = 0, live_drops_server = 0, foxglove_drops = 0;
  for (const json& c : clients["clients"]) {
    if (c["kind"] == "foxglove") foxglove_drops = c["drops"];
    if (c["kind"] != "page") continue;
    if (c["client"] == 1) live_drops_server = c["drops"];
    if (c["client"] == 2) stalled_drops = c["drops"];
  }
  std::cout << "[ DASHBOARD ] live client: " << points << " points of " << samples_in_points << " samples, drops "
            << live_drops_server << "; stalled client: drops " << stalled_drops << "; foxglove: "
            << foxglove_seq.size() << " JointState, drops " << foxglove_drops << "\n";
  EXPECT_EQ(live_drops, 0u);
  EXPECT_EQ(live_drops_server, 0u);
  EXPECT_GT(stalled_drops, 0u) << clients.dump(2);
  // Foxglove: the JointStates of the run in order, none twice, and each one either sent or counted as
  // dropped (its queue is the --client-queue 16 of this test, and lockstep streams ~3000 a second).
  ASSERT_FALSE(foxglove_seq.empty());
  for (std::size_t i = 1; i < foxglove_seq.size(); ++i) ASSERT_LT(foxglove_seq[i - 1], foxglove_seq[i]) << i;
  EXPECT_EQ(foxglove_seq.back(), cycles - 1);
  EXPECT_EQ(foxglove_seq.size() + foxglove_drops, cycles);

  // The run folder is a past run now, with its plots from samples.csv.
  const json past = api(port, "/api/runs");
  ASSERT_EQ(past.size(), 1u);
  EXPECT_EQ(past[0]["run_id"], run_id);
  EXPECT_EQ(past[0]["passed"], true);
  const json one = api(port, "/api/runs/" + past[0]["folder"].get<std::string>());
  EXPECT_GT(one["streams"]["joints"]["points"].size(), 100u);
  EXPECT_LE(one["streams"]["joints"]["points"].size(), 1500u);
  EXPECT_NE(std::find(one["files"].begin(), one["files"].end(), "report.md"), one["files"].end());
  const auto file = legbench::test::http_get("127.0.0.1", port, "/runs/" + past[0]["folder"].get<std::string>() + "/summary.json");
  EXPECT_EQ(file.status, 200);
}

// A non-loopback address of this machine, if it has one.
std::optional<std::string> other_address() {
  ifaddrs* list = nullptr;
  if (::getifaddrs(&list) != 0) return std::nullopt;
  std::optional<std::string> found;
  for (ifaddrs* a = list; a != nullptr && !found; a = a->ifa_next) {
    if (a->ifa_addr == nullptr || a->ifa_addr->sa_family != AF_INET) continue;
    char text[INET_ADDRSTRLEN];
    const auto* in = reinterpret_cast<const sockaddr_in*>(a->ifa_addr);
    ::inet_ntop(AF_INET, &in->sin_addr, text, sizeof text);
    if (std::string(text).rfind("127.", 0) != 0) found = text;
  }
  ::freeifaddrs(list);
  return found;
}

TEST_F(DashboardRun, ListensOnLoopbackByDefaultAndWarnsWhenBoundElsewhere) {
  DashboardProcess dashboard(dir_.dir(), "--domain " + std::to_string(dashboard_domain()));
  const std::uint16_t port = dashboard.port();
  ASSERT_NE(port, 0) << dashboard.err();
  EXPECT_EQ(legbench::test::http_get("127.0.0.1", port, "/").status, 200);
  EXPECT_NE(dashboard.out().find("http://127.0.0.1:" + std::to_string(port) + "/"), std::string::npos) << dashboard.out();
  if (const auto address = other_address()) {
    EXPECT_THROW(legbench::test::http_get(*address, port, "/"), std::exception) << "reachable on " << *address;
  } else {
    std::cout << "[   NOTE   ] no non-loopback address on this machine: only the loopback side is checked\n";
  }
  const fs::path other = dir_.dir() / "other";
  fs::create_directories(other);
  DashboardProcess everywhere(other, "--domain " + std::to_string(dashboard_domain()) + " --bind 0.0.0.0");
  ASSERT_NE(everywhere.port(), 0) << everywhere.err();
  EXPECT_NE(everywhere.err().find("not only on this machine"), std::string::npos) << everywhere.err();
}

TEST_F(DashboardRun, BadFlagsAndAPortInUseAreBadInput) {
  const legbench::test::CliRun help = legbench::test::run_legbench("dashboard --help", dir_.dir());
  EXPECT_EQ(help.exit_code, 0);
  for (const char* text : {"--domain", "--bind", "--port", "--runs", "--token", "Foxglove", "Exit status"}) {
    EXPECT_NE(help.out.find(text), std::string::npos) << text;
  }
  DashboardProcess first(dir_.dir(), "--domain " + std::to_string(dashboard_domain()));
  const std::uint16_t port = first.port();
  ASSERT_NE(port, 0);
  const legbench::test::CliRun taken =
      legbench::test::run_legbench("dashboard --port " + std::to_string(port), dir_.dir());
  EXPECT_EQ(taken.exit_code, 2);
  EXPECT_NE(taken.err.find("cannot bind 127.0.0.1:" + std::to_string(port)), std::string::npos) << taken.err;
  EXPECT_EQ(legbench::test::run_legbench("dashboard --bind not-an-address", dir_.dir()).exit_code, 2);
}

}  // namespace
