// The dashboard's socket-free parts: the envelope downsampling, the bounded client queue, request
// targets and tokens, the Foxglove protocol's messages, and past runs read from run folders.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <vector>

#include <nlohmann/json.hpp>

#include <legbench/bench/dashboard/envelope_bucket.h>
#include <legbench/bench/dashboard/foxglove_protocol.h>
#include <legbench/bench/dashboard/live_runs.h>
#include <legbench/bench/dashboard/outgoing_queue.h>
#include <legbench/bench/dashboard/past_runs.h>
#include <legbench/bench/dashboard/plot_streams.h>
#include <legbench/bench/dashboard/request_target.h>
#include <legbench/bench/dashboard/sample_json.h>
#include "tests/support/test_directory.h"

namespace legbench::dashboard {
namespace {

using nlohmann::json;

TEST(EnvelopeBucket, KeepsTheSpikeBetweenTwoTakes) {
  EnvelopeBucket bucket(2);
  EXPECT_TRUE(bucket.empty());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  bucket.add(0.000, std::vector<double>{1.0, nan});
  bucket.add(0.002, std::vector<double>{9.0, 3.0});  // the spike
  bucket.add(0.004, std::vector<double>{2.0, -1.0});
  const EnvelopePoint p = bucket.take();
  EXPECT_TRUE(bucket.empty());
  EXPECT_EQ(p.samples, 3u);
  EXPECT_DOUBLE_EQ(p.t_first_s, 0.0);
  EXPECT_DOUBLE_EQ(p.t_last_s, 0.004);
  EXPECT_EQ(p.min, (std::vector<double>{1.0, -1.0}));  // the NaN of the first sample is no minimum
  EXPECT_EQ(p.max, (std::vector<double>{9.0, 3.0}));
  EXPECT_EQ(p.last, (std::vector<double>{2.0, -1.0}));
  EXPECT_THROW(bucket.add(0.0, std::vector<double>{1.0}), std::invalid_argument);
}

Outgoing message(const char* text, bool droppable) {
  return {std::make_shared<const std::string>(text), false, droppable};
}

TEST(OutgoingQueue, DropsTheOldestPlotDataAndKeepsTheEvents) {
  OutgoingQueue queue(2, 5);
  EXPECT_EQ(queue.push(message("p1", true)), OutgoingQueue::Push::queued);
  EXPECT_EQ(queue.push(message("event", false)), OutgoingQueue::Push::queued);
  EXPECT_EQ(queue.push(message("p2", true)), OutgoingQueue::Push::queued);
  EXPECT_EQ(queue.push(message("p3", true)), OutgoingQueue::Push::dropped_oldest);  // p1 goes
  EXPECT_EQ(queue.drops(), 1u);
  std::vector<std::string> order;
  while (!queue.empty()) order.push_back(*queue.pop().data);
  EXPECT_EQ(order, (std::vector<std::string>{"event", "p2", "p3"}));
}

TEST(OutgoingQueue, AClientThatReadsNothingOverflows) {
  OutgoingQueue queue(2, 3);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(queue.push(message("event", false)), OutgoingQueue::Push::queued);
  EXPECT_EQ(queue.push(message("event", false)), OutgoingQueue::Push::overflow);
  EXPECT_EQ(queue.size(), 3u);
}

TEST(RequestTarget, PathQueryAndTokens) {
  const RequestTarget t = parse_request_target("/api/runs/x?token=a%20b%2Bc&flag&empty=");
  EXPECT_EQ(t.path, "/api/runs/x");
  EXPECT_EQ(t.query.at("token"), "a b+c");
  EXPECT_EQ(t.query.at("flag"), "");
  EXPECT_EQ(t.query.at("empty"), "");
  EXPECT_EQ(path_parts("/api/runs/x/"), (std::vector<std::string>{"api", "runs", "x"}));
  EXPECT_TRUE(path_parts("/").empty());
  EXPECT_TRUE(offers_subprotocol("a, foxglove.websocket.v1", "foxglove.websocket.v1"));
  EXPECT_FALSE(offers_subprotocol("foxglove.websocket.v10", "foxglove.websocket.v1"));
  EXPECT_TRUE(equal_in_constant_time("secret", "secret"));
  EXPECT_FALSE(equal_in_constant_time("secret", "secreT"));
  EXPECT_FALSE(equal_in_constant_time("secret", "secret2"));
  EXPECT_FALSE(equal_in_constant_time("", "x"));
}

TEST(RunFolderName, OnlyPlainNamesThatStayInTheRunsFolder) {
  EXPECT_TRUE(is_run_folder_name("20261218T142613Z-acceptance_gait"));
  EXPECT_TRUE(is_run_folder_name("report.md"));
  for (const char* bad : {"", ".", "..", "a/b", "..%2F", "a b", "x\\y"}) EXPECT_FALSE(is_run_folder_name(bad)) << bad;
}

TEST(Foxglove, AdvertisesEveryTopicWithAJsonSchema) {
  const json advertise = json::parse(foxglove::advertise_all());
  EXPECT_EQ(advertise["op"], "advertise");
  ASSERT_EQ(advertise["channels"].size(), telemetry::kTopicCount);
  for (const json& channel : advertise["channels"]) {
    EXPECT_EQ(channel["encoding"], "json");
    EXPECT_EQ(channel["schemaEncoding"], "jsonschema");
    const json schema = json::parse(channel["schema"].get<std::string>());
    EXPECT_EQ(schema["type"], "object");
    EXPECT_TRUE(schema["properties"].contains("run_id")) << channel["topic"];
    const auto topic = foxglove::channel_topic(channel["id"].get<std::uint32_t>());
    ASSERT_TRUE(topic.has_value());
    EXPECT_EQ(channel["topic"], foxglove::channel_topic_name(*topic));
  }
  EXPECT_EQ(json::parse(foxglove::server_info("s1"))["op"], "serverInfo");
}

TEST(Foxglove, MessageDataIsOpcodeSubscriptionTimestampPayload) {
  const std::string frame = foxglove::message_data(0x01020304, 0x1122334455667788ULL, "{}");
  ASSERT_EQ(frame.size(), 1u + 4 + 8 + 2);
  EXPECT_EQ(static_cast<unsigned char>(frame[0]), 0x01);
  EXPECT_EQ(static_cast<unsigned char>(frame[1]), 0x04);  // little-endian
  EXPECT_EQ(static_cast<unsigned char>(frame[4]), 0x01);
  EXPECT_EQ(static_cast<unsigned char>(frame[5]), 0x88);
  EXPECT_EQ(static_cast<unsigned char>(frame[12]), 0x11);
  EXPECT_EQ(frame.substr(13), "{}");
}

TEST(Foxglove, ClientMessagesAndSubscriptions) {
  const auto subscribe = foxglove::parse_client_message(R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":1},{"id":8,"channelId":99}]})");
  ASSERT_TRUE(std::holds_alternative<foxglove::Subscribe>(subscribe));
  foxglove::Subscriptions subscriptions;
  const std::vector<std::string> warnings = subscriptions.apply(std::get<foxglove::Subscribe>(subscribe));
  ASSERT_EQ(warnings.size(), 1u);  // channel 99 does not exist
  EXPECT_TRUE(subscriptions.wants(telemetry::Topic::joint_state));
  EXPECT_EQ(subscriptions.of(telemetry::Topic::joint_state), (std::vector<std::uint32_t>{7}));
  const auto unsubscribe = foxglove::parse_client_message(R"({"op":"unsubscribe","subscriptionIds":[7]})");
  ASSERT_TRUE(std::holds_alternative<foxglove::Unsubscribe>(unsubscribe));
  subscriptions.apply(std::get<foxglove::Unsubscribe>(unsubscribe));
  EXPECT_FALSE(subscriptions.any());
  EXPECT_TRUE(std::holds_alternative<foxglove::Unsupported>(foxglove::parse_client_message(R"({"op":"advertise","channels":[]})")));
  EXPECT_TRUE(std::holds_alternative<foxglove::Malformed>(foxglove::parse_client_message("not json")));
  EXPECT_TRUE(std::holds_alternative<foxglove::Malformed>(foxglove::parse_client_message(R"({"op":"subscribe"})")));
}

TEST(SampleJson, JointStateCarriesTheIdlFieldsInSi) {
  telemetry::Received<telemetry::JointStateSample> s;
  s.run_id = "r1";
  s.seq = 41;
  s.source_time_ns = 123;
  s.sample.run_time_ns = 2'000'000;
  s.sample.phase = "gait";
  s.sample.joints[1].target_position_rad = 0.25;
  s.sample.joints[1].actual_torque_Nm = -3.5;
  const json j = to_json(s);
  EXPECT_EQ(j["run_id"], "r1");
  EXPECT_EQ(j["seq"], 41);
  EXPECT_EQ(j["phase"], "gait");
  EXPECT_EQ(j["joints"][1]["name"], "ankle_pf");
  EXPECT_DOUBLE_EQ(j["joints"][1]["target_position_rad"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(j["joints"][1]["actual_torque_Nm"].get<double>(), -3.5);
  // Every field the schema names is in the sample, and the other way round.
  const json schema = json_schema(telemetry::Topic::joint_state);
  for (const auto& [name, value] : j.items()) EXPECT_TRUE(schema["properties"].contains(name)) << name;
  for (const auto& [name, value] : schema["properties"].items()) EXPECT_TRUE(j.contains(name)) << name;
  const json& joint_schema = schema["properties"]["joints"]["items"]["properties"];
  for (const auto& [name, value] : j["joints"][0].items()) EXPECT_TRUE(joint_schema.contains(name)) << name;
  for (const auto& [name, value] : joint_schema.items()) EXPECT_TRUE(j["joints"][0].contains(name)) << name;
}

// The AcceptanceResult as the page and Foxglove get it: each check's state by name (the IDL's
// CheckState), a not-judged one distinct from a pass and a failure; the schema names the three.
TEST(SampleJson, AcceptanceResultCarriesEachCheckState) {
  telemetry::Received<telemetry::AcceptanceResultSample> s;
  s.run_id = "r1";
  s.sample.passed = true;
  s.sample.add({"faults", 0, 0, telemetry::CheckState::passed, "count"});
  s.sample.add({"telemetry_loss", 0, 0, telemetry::CheckState::not_judged, "count"});
  s.sample.add({"overruns", 3, 0, telemetry::CheckState::failed, "count"});
  const json j = to_json(s);
  ASSERT_EQ(j["checks"].size(), 3u);
  EXPECT_EQ(j["checks"][0]["state"], "passed");
  EXPECT_EQ(j["checks"][1]["state"], "not_judged");
  EXPECT_EQ(j["checks"][2]["state"], "failed");
  const json schema = json_schema(telemetry::Topic::acceptance_result);
  const json& check_schema = schema["properties"]["checks"]["items"]["properties"];
  for (const auto& [name, value] : j["checks"][0].items()) EXPECT_TRUE(check_schema.contains(name)) << name;
  EXPECT_EQ(check_schema["state"]["enum"], json({"passed", "failed", "not_judged"}));
}

// The runs list counts the checks not judged, from `state`; a summary from before it has none.
TEST(PastRuns, ListsHowManyChecksWereNotJudged) {
  test::TestDirectory dir("legbench_past_runs_");
  namespace fs = std::filesystem;
  const fs::path runs = dir.dir() / "runs";
  fs::create_directories(runs / "20261201T000000Z-old");
  fs::create_directories(runs / "20261202T000000Z-new");
  std::ofstream(runs / "20261201T000000Z-old" / "summary.json")
      << R"({"run_id":"o","verdict":{"passed":true,"checks":[{"name":"telemetry_loss","passed":true}]}})";
  std::ofstream(runs / "20261202T000000Z-new" / "summary.json")
      << R"({"run_id":"n","verdict":{"passed":true,"checks":[{"name":"telemetry_loss","state":"not_judged","passed":false},)"
         R"({"name":"overruns","state":"not_judged","passed":false},{"name":"faults","state":"passed","passed":true}]}})";
  const json list = list_past_runs(runs);
  ASSERT_EQ(list.size(), 2u) << list.dump(2);
  EXPECT_EQ(list[0]["run_id"], "n");
  EXPECT_EQ(list[0]["passed"], true);
  EXPECT_EQ(list[0]["not_judged"], 2);
  EXPECT_EQ(list[1]["not_judged"], 0);
}

TEST(PlotStreams, DegreesAndNoFollowingErrorBeforeTracking) {
  telemetry::JointStateSample s;
  s.phase = "home";
  s.joints[0].target_position_rad = 0.5;
  s.joints[0].actual_position_rad = 0.4;
  std::vector<double> values(kJointSeries);
  joint_series_values(s, values);
  EXPECT_NEAR(values[0], 0.5 * 180 / M_PI, 1e-12);
  EXPECT_TRUE(std::isnan(values[2]));
  s.phase = "gait";
  joint_series_values(s, values);
  EXPECT_NEAR(values[2], 0.1 * 180 / M_PI, 1e-9);
  EXPECT_EQ(joint_series_names().size(), kJointSeries);
  EXPECT_EQ(joint_series_names()[2], "knee.following_error_deg");
}

TEST(PastRuns, ListsFoldersNewestFirstAndSaysWhichCannotBeRead) {
  test::TestDirectory dir("legbench_past_runs_");
  namespace fs = std::filesystem;
  const fs::path runs = dir.dir() / "runs";
  fs::create_directories(runs / "20261201T000000Z-a");
  fs::create_directories(runs / "20261202T000000Z-b");
  fs::create_directories(runs / "20261203T000000Z-in-progress");  // no summary.json yet: not listed
  std::ofstream(runs / "20261201T000000Z-a" / "summary.json")
      << R"({"run_id":"a-1","scenario":{"name":"a"},"verdict":{"passed":true},"stop":null,"mode":"lockstep"})";
  std::ofstream(runs / "20261202T000000Z-b" / "summary.json") << "{ broken";
  const json list = list_past_runs(runs);
  ASSERT_EQ(list.size(), 2u) << list.dump(2);
  EXPECT_EQ(list[0]["folder"], "20261202T000000Z-b");
  EXPECT_TRUE(list[0].contains("error"));
  EXPECT_EQ(list[1]["run_id"], "a-1");
  EXPECT_EQ(list[1]["passed"], true);
  EXPECT_EQ(list[1]["lockstep"], true);
  EXPECT_TRUE(list_past_runs(dir.dir() / "nowhere").empty());
  EXPECT_FALSE(load_past_run(runs, "..").has_value());
  EXPECT_FALSE(load_past_run(runs, "20261209T000000Z-none").has_value());
}

}  // namespace
}  // namespace legbench::dashboard

namespace legbench::dashboard {
namespace {

std::vector<nlohmann::json> parsed(const std::vector<FeedMessage>& messages) {
  std::vector<nlohmann::json> out;
  for (const FeedMessage& m : messages) out.push_back(nlohmann::json::parse(m.text));
  return out;
}

// A daemon that dies without a verdict: its run goes "lost" (the page shows "no run") after
// kSilenceForLost, and comes back "live" if it speaks again; a run with its verdict is "ended".
TEST(LiveRuns, ARunWithoutVerdictIsLostAfterSilenceAndEndedWithOne) {
  LiveRuns runs;
  const auto t0 = LiveRuns::Clock::now();
  telemetry::ReceivedBatch batch;
  telemetry::Received<telemetry::JointStateSample> sample;
  sample.run_id = "r-lost";
  sample.sample.phase = "gait";
  batch.joint_states.push_back(sample);
  std::vector<FeedMessage> out;
  runs.take(batch, t0, out);
  const auto first = parsed(out);
  ASSERT_GE(first.size(), 2u);
  EXPECT_EQ(first[0]["type"], "run");
  EXPECT_EQ(first[0]["state"], "live");
  EXPECT_EQ(first[1]["type"], "phase");
  EXPECT_EQ(first[1]["phase"], "gait");
  EXPECT_EQ(runs.live_count(), 1u);

  out.clear();
  runs.flush(t0 + LiveRuns::kSilenceForLost / 2, out);
  for (const auto& m : parsed(out)) EXPECT_NE(m["type"], "run") << "lost too early";
  out.clear();
  runs.flush(t0 + LiveRuns::kSilenceForLost + std::chrono::milliseconds(1), out);
  bool lost = false;
  for (const auto& m : parsed(out)) lost = lost || (m["type"] == "run" && m["state"] == "lost");
  EXPECT_TRUE(lost);
  EXPECT_EQ(runs.live_count(), 0u);

  out.clear();
  runs.take(batch, t0 + std::chrono::seconds(10), out);
  EXPECT_EQ(parsed(out).front()["state"], "live");

  telemetry::ReceivedBatch verdict;
  telemetry::Received<telemetry::AcceptanceResultSample> result;
  result.run_id = "r-lost";
  result.sample.passed = true;
  verdict.acceptance_results.push_back(result);
  out.clear();
  runs.take(verdict, t0 + std::chrono::seconds(11), out);
  out.clear();
  runs.flush(t0 + std::chrono::seconds(60), out);
  for (const auto& m : parsed(out)) EXPECT_NE(m["state"], "lost") << "a run with its verdict is not lost";
  EXPECT_EQ(runs.summary()[0]["state"], "ended");
}

}  // namespace
}  // namespace legbench::dashboard
