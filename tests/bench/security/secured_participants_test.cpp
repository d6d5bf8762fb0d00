// Who may move the leg, with real secured participants: each role's participant a process of its own
// (secured_dds_peer, made by make_participant with the files of `legbench security init`), on a domain
// of its own. An operator's request reaches the service; a viewer cannot even make the request topic,
// and the service, whose reader is there, gets nothing from it; the service cannot write requests; a
// viewer reads the telemetry; a participant without security discovers no endpoint of the secured
// ones and receives nothing, while a secured reader beside it gets every sample. Every negative result
// is read after a positive one on the same domain proved that the data flowed.

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/bench/security/security_test_support.h"
#include "tests/support/background_process.h"
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using legbench::test::BackgroundProcess;
using legbench::test::CliRun;
using legbench::test::peer_command;
using legbench::test::run_command;

// Bounds on waits for another process, never asserted on: they only keep a failing test from hanging.
constexpr auto kReadyBound = 30s;
constexpr auto kEndBound = 90s;

constexpr const char* kRunRequest = "legbench/RunRequest";
constexpr const char* kJointState = "legbench/JointState";

// The last JSON line of a peer's stdout (its result).
nlohmann::json result_of(const std::string& out) {
  const std::size_t end = out.find_last_not_of('\n');
  if (end == std::string::npos) return nlohmann::json::object();
  const std::size_t start = out.rfind('\n', end);
  const std::string line = out.substr(start == std::string::npos ? 0 : start + 1, end + 1 - (start == std::string::npos ? 0 : start + 1));
  const nlohmann::json result = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
  return result.is_object() ? result : nlohmann::json::object();
}

class SecuredParticipants : public ::testing::Test {
 protected:
  legbench::test::TestDirectory dir_{"legbench_secured_"};
  fs::path lab_ = legbench::test::make_lab(dir_.dir());
  std::uint32_t domain_ = legbench::test::security_test_domain();
  int peers_ = 0;

  std::string peer(const std::string& role, const std::string& args) const { return peer_command(domain_, lab_, role, args); }

  // A peer that runs to its end (a writer, or one refused at once): its exit code and its result.
  std::pair<int, nlohmann::json> run_peer(const std::string& role, const std::string& args) {
    const fs::path capture = dir_.dir() / ("peer" + std::to_string(peers_++));
    fs::create_directories(capture);
    const CliRun run = run_command(peer(role, args), capture);
    return {run.exit_code, result_of(run.out)};
  }

  // A peer beside the test (a reader, a discoverer), once it says it is ready.
  std::unique_ptr<BackgroundProcess> start_peer(const std::string& role, const std::string& args) {
    auto process = std::make_unique<BackgroundProcess>(peer(role, args), dir_.dir(), "peer" + std::to_string(peers_++));
    EXPECT_TRUE(process->wait_for_output("ready", kReadyBound)) << process->out() << process->err();
    return process;
  }

  // Its result once it ended (by itself, or after SIGTERM when `stop`).
  static nlohmann::json finish(BackgroundProcess& process, bool stop) {
    if (stop) process.terminate();
    const std::optional<int> exit = process.wait_for_exit(kEndBound);
    EXPECT_EQ(exit.value_or(-1), 0) << process.out() << process.err();
    return result_of(process.out());
  }
};

TEST_F(SecuredParticipants, AnOperatorsRequestReachesTheService) {
  auto service = start_peer("service", std::string("--read ") + kRunRequest + " --expect 20");
  const auto [exit, written] = run_peer("operator", std::string("--write ") + kRunRequest + " --count 20");
  EXPECT_EQ(exit, 0) << written;
  EXPECT_EQ(written.value("written", -1), 20);
  EXPECT_EQ(finish(*service, false).value("received", -1), 20);
}

TEST_F(SecuredParticipants, TheCiMayRequestToo) {
  auto service = start_peer("service", std::string("--read ") + kRunRequest + " --expect 1");
  EXPECT_EQ(run_peer("ci", std::string("--write ") + kRunRequest + " --count 1").first, 0);
  EXPECT_EQ(finish(*service, false).value("received", -1), 1);
}

TEST_F(SecuredParticipants, AViewersRequestIsNeverDelivered) {
  auto service = start_peer("service", std::string("--read ") + kRunRequest);
  // Cyclone's access control refuses the viewer the topic itself, so it has no writer to write with.
  const auto [viewer_exit, viewer] = run_peer("viewer", std::string("--write ") + kRunRequest + " --count 20");
  EXPECT_EQ(viewer_exit, 4) << viewer;
  EXPECT_EQ(viewer.value("refused", ""), "topic");
  EXPECT_EQ(viewer.value("reason", ""), "Not Allowed By Security");
  // The service itself may read requests but not write them: its writer is refused.
  const auto [service_exit, service_writer] = run_peer("service", std::string("--write ") + kRunRequest + " --count 1");
  EXPECT_EQ(service_exit, 4) << service_writer;
  EXPECT_EQ(service_writer.value("refused", ""), "writer");
  // Then an operator's one request: the service's reader worked all along, and it got that one only.
  EXPECT_EQ(run_peer("operator", std::string("--write ") + kRunRequest + " --count 1").first, 0);
  const nlohmann::json got = finish(*service, true);
  EXPECT_EQ(got.value("received", -1), 1) << got;
  EXPECT_EQ(got.value("matched_writers", -1), 1) << got;  // the operator's; never a viewer's
}

TEST_F(SecuredParticipants, AViewerReadsTelemetryButNotRequests) {
  auto viewer = start_peer("viewer", std::string("--read ") + kJointState + " --expect 50");
  const auto [exit, written] = run_peer("service", std::string("--write ") + kJointState + " --count 50");
  EXPECT_EQ(exit, 0) << written;
  EXPECT_EQ(finish(*viewer, false).value("received", -1), 50);
  // Nor may it write telemetry, or read the requests.
  EXPECT_EQ(run_peer("viewer", std::string("--write ") + kJointState + " --count 1").second.value("refused", ""), "writer");
  // (--seconds: a reader wrongly made ends, and the test fails, instead of waiting for ever.)
  EXPECT_EQ(run_peer("viewer", std::string("--read ") + kRunRequest + " --seconds 10").second.value("refused", ""), "topic");
}

TEST_F(SecuredParticipants, AnUnauthenticatedParticipantDiscoversNoSecuredReaderOrWriter) {
  auto plain = start_peer("", "--discover");
  auto viewer = start_peer("viewer", std::string("--read ") + kJointState + " --expect 50");
  EXPECT_EQ(run_peer("service", std::string("--write ") + kJointState + " --count 50").first, 0);
  EXPECT_EQ(finish(*viewer, false).value("received", -1), 50);
  // The secured endpoints' announcements are encrypted: none reached the plain participant. (DDS
  // Security leaves the participant announcements themselves in clear, for authentication to start
  // from: docs/security.md, "What is protected".)
  const nlohmann::json seen = finish(*plain, true);
  EXPECT_EQ(seen.value("publications", -1), 0) << plain->out();
  EXPECT_EQ(seen.value("subscriptions", -1), 0) << plain->out();
  EXPECT_EQ(plain->out().find("seen_topic"), std::string::npos) << plain->out();
}

TEST_F(SecuredParticipants, AnUnauthenticatedParticipantReceivesNothingAndReachesNoOne) {
  auto plain_reader = start_peer("", std::string("--read ") + kJointState);
  auto viewer = start_peer("viewer", std::string("--read ") + kJointState + " --expect 50");
  // The service writes once a reader matched (the viewer), and waits for every acknowledgement.
  EXPECT_EQ(run_peer("service", std::string("--write ") + kJointState + " --count 50").first, 0);
  EXPECT_EQ(finish(*viewer, false).value("received", -1), 50);
  const nlohmann::json plain = finish(*plain_reader, true);
  EXPECT_EQ(plain.value("received", -1), 0) << plain;
  EXPECT_EQ(plain.value("matched_writers", -1), 0) << plain;

  // A plain participant's request: no reader ever matches it, and the service gets nothing.
  auto service = start_peer("service", std::string("--read ") + kRunRequest);
  const auto [exit, request] = run_peer("", std::string("--write ") + kRunRequest + " --count 1 --match-seconds 5");
  EXPECT_EQ(exit, 5) << request;
  EXPECT_EQ(request.value("matched_readers", -1), 0) << request;
  // The same reader takes an operator's request: it was listening.
  EXPECT_EQ(run_peer("operator", std::string("--write ") + kRunRequest + " --count 1").first, 0);
  const nlohmann::json requests = finish(*service, true);
  EXPECT_EQ(requests.value("received", -1), 1) << requests;
  EXPECT_EQ(requests.value("matched_writers", -1), 1) << requests;
}

}  // namespace
