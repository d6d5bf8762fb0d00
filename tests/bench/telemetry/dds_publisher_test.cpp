// DdsPublisher and DdsRecorder with real Cyclone participants in one process, each test on a domain
// of its own: the stream arrives complete and in order, late joiners get the status topics, and the
// run id ties a run's samples together.

#include <legbench/bench/telemetry/dds_publisher.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>

#include <legbench/bench/telemetry/dds_recorder.h>
#include "tests/bench/telemetry/telemetry_test_support.h"

namespace {

using namespace legbench::telemetry;
using namespace std::chrono_literals;
using legbench::telemetry::test::unique_domain;
using legbench::telemetry::test::unique_run_id;

// Generous bounds for a loaded 2-core machine; they only limit how long a failing test hangs.
constexpr auto kDiscoveryTimeout = 10s;
constexpr auto kDeliveryTimeout = 3s;

// Sample i has values no other sample has, so a swapped or stale one is seen.
JointStateSample joint_state(std::uint64_t i) {
  JointStateSample s;
  s.run_time_ns = static_cast<std::int64_t>(i) * 2'000'000;  // 500 Hz
  s.wall_time_ns = 1'800'000'000'000'000'000 + static_cast<std::int64_t>(i);
  s.scenario_time_ns = static_cast<std::int64_t>(i) * 1'999'999 - 7;  // a warped clock: not the run's
  s.phase = i % 2 == 0 ? "gait" : "rest";
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const double x = static_cast<double>(i) + 0.125 * static_cast<double>(j);
    s.joints[j] = {x * 1e-3, x * 1e-3 + 1e-6, -x, x * 0.5, x * 0.25, std::ldexp(x, -30), -x * 0.01,
                   static_cast<std::uint16_t>(0x0237 + i + j)};
  }
  return s;
}

RunStatusSample run_status(const char* phase, std::uint32_t cycle) {
  RunStatusSample s;
  s.bench = "bench-ci";
  s.scenario = "acceptance_gait";
  s.phase = phase;
  s.progress = 0.1 * cycle;
  s.cycle = cycle;
  s.cycles = 10;
  s.wakeup_latency = {12.5, 40.0, 80.25, 101.0};
  s.compute_time = {30.0, 45.0, 50.0, 61.5};
  s.overruns = cycle;
  s.planned_gait_cycles = 1250;
  return s;
}

RunInfoSample run_info() {
  RunInfoSample s;
  s.bench = "bench-ci";
  s.scenario = "acceptance_gait";
  s.set_scenario_yaml("name: acceptance_gait\ncycles: 4\n# a comment, with a comma\n");
  s.lockstep = true;
  s.period_s = 0.002;
  s.legbench_version = "0.9.1";
  return s;
}

TEST(DdsPublisher, FiveThousandJointStatesAtFullSpeedArriveCompleteAndInOrder) {
  // Given a recorder and a publisher on a fresh domain, matched
  const std::uint32_t domain = unique_domain();
  const std::string run = unique_run_id("stream");
  DdsRecorder recorder({.domain_id = domain, .run_id = run});
  TelemetryQueue queue({.loop_capacity = 8192, .status_capacity = 16});
  DdsPublisher publisher(queue, {.domain_id = domain, .run_id = run});
  ASSERT_TRUE(publisher.wait_for_readers(Topic::joint_state, 1, kDiscoveryTimeout));
  publisher.start();
  // When the "loop" pushes 5000 JointStates as fast as it can
  constexpr std::uint64_t kSamples = 5000;
  for (std::uint64_t i = 0; i < kSamples; ++i) ASSERT_TRUE(queue.try_push(joint_state(i)));
  // Then the recorder gets all of them, seq 0..4999 in order, values and run id intact
  ASSERT_TRUE(recorder.wait_until([&](const DdsRecorder& r) { return r.joint_states().size() >= kSamples; },
                                  kDeliveryTimeout))
      << recorder.joint_states().size() << " of " << kSamples;
  publisher.stop();
  recorder.poll();
  ASSERT_EQ(recorder.joint_states().size(), kSamples);
  std::uint64_t mismatches = 0;
  for (std::uint64_t i = 0; i < kSamples; ++i) {
    const Received<JointStateSample>& got = recorder.joint_states()[i];
    if (got.seq != i || got.run_id != run || !(got.sample == joint_state(i))) ++mismatches;
  }
  EXPECT_EQ(mismatches, 0u);
  const DdsPublisherStats stats = publisher.stats();
  EXPECT_EQ(stats.written[topic_index(Topic::joint_state)], kSamples);
  EXPECT_EQ(stats.samples_written, kSamples);
  EXPECT_EQ(stats.write_errors, 0u);
  EXPECT_EQ(stats.queue.loop_overflows, 0u);
  EXPECT_EQ(stats.queue.loop_pushed, kSamples);
}

TEST(DdsPublisher, EveryTopicRoundTripsItsValues) {
  const std::uint32_t domain = unique_domain();
  const std::string run = unique_run_id("roundtrip");
  DdsRecorder recorder({.domain_id = domain, .run_id = run});
  TelemetryQueue queue;
  DdsPublisher publisher(queue, {.domain_id = domain, .run_id = run});
  ASSERT_TRUE(publisher.wait_for_readers(Topic::drive_status, 1, kDiscoveryTimeout));
  ASSERT_TRUE(publisher.wait_for_readers(Topic::contact, 1, kDiscoveryTimeout));

  DriveStatusSample drives;
  drives.run_time_ns = 123'456'789;
  drives.drives[0] = {6, 0x0237, 8, 0, 1.25, 41.5};
  drives.drives[1] = {2, 0x0250, -3, 0x8611, -0.5, 38.0};
  drives.drives[2] = {7, 0x0227, 10, 0x3210, 3.75, 55.25};
  ContactSample contact;
  contact.run_time_ns = 5;
  contact.heel_force_N = {1.5, 700.25, -3.0};
  contact.toe_force_N = {-2.5, 120.0, 0.125};
  contact.hip_measured = true;
  contact.hip_position_m = {0.0125, -0.0275};
  EventSample loop_event;
  loop_event.run_time_ns = 42;
  loop_event.severity = Severity::fault;
  loop_event.source = "supervisor";
  loop_event.code = 0x8611;
  loop_event.text = "knee: following error 0.052 rad > 0.050 rad";
  EventSample other_event;
  other_event.severity = Severity::warning;
  other_event.source = "runner";
  other_event.text = "ramp took 1.2 s";
  AcceptanceResultSample acceptance;
  acceptance.passed = false;
  acceptance.add({"knee peak torque", 38.5, 40.0, CheckState::passed, "N m"});
  acceptance.add({"wake-up latency p99", 260.0, 250.0, CheckState::failed, "us"});
  acceptance.add({"telemetry_loss", 0.0, 0.0, CheckState::not_judged, "count"});

  ASSERT_TRUE(queue.try_push(drives));
  ASSERT_TRUE(queue.try_push(contact));
  ASSERT_TRUE(queue.try_push(loop_event));
  ASSERT_TRUE(queue.post(other_event));
  ASSERT_TRUE(queue.post(run_status("gait", 3)));
  ASSERT_TRUE(queue.post(acceptance));
  ASSERT_TRUE(queue.post(run_info()));
  EXPECT_EQ(publisher.drain_now(), 7u);  // no writer thread: this thread writes

  ASSERT_TRUE(recorder.wait_until(
      [](const DdsRecorder& r) {
        return r.drive_statuses().size() == 1 && r.contacts().size() == 1 && r.events().size() == 2 &&
               r.run_statuses().size() == 1 && r.acceptance_results().size() == 1 && r.run_infos().size() == 1;
      },
      kDeliveryTimeout));
  EXPECT_EQ(recorder.drive_statuses()[0].sample, drives);
  EXPECT_EQ(recorder.contacts()[0].sample, contact);
  EXPECT_EQ(recorder.events()[0].sample, loop_event);  // the loop ring is drained first
  EXPECT_EQ(recorder.events()[1].sample, other_event);
  EXPECT_EQ(recorder.run_statuses()[0].sample, run_status("gait", 3));
  EXPECT_EQ(recorder.acceptance_results()[0].sample, acceptance);
  EXPECT_EQ(recorder.acceptance_results()[0].sample.checks[1].name.view(), "wake-up latency p99");
  EXPECT_EQ(recorder.acceptance_results()[0].sample.checks[1].unit.view(), "us");
  // Each of the three states crosses the wire as itself (the IDL's CheckState, not a boolean).
  EXPECT_EQ(recorder.acceptance_results()[0].sample.check_count, 3u);
  EXPECT_EQ(recorder.acceptance_results()[0].sample.checks[0].state, CheckState::passed);
  EXPECT_EQ(recorder.acceptance_results()[0].sample.checks[1].state, CheckState::failed);
  EXPECT_EQ(recorder.acceptance_results()[0].sample.checks[2].state, CheckState::not_judged);
  EXPECT_EQ(recorder.run_infos()[0].sample, run_info());
  EXPECT_FALSE(recorder.run_infos()[0].sample.scenario_yaml_truncated);
  // Written in this order by one thread: the source timestamps say so across topics.
  EXPECT_LE(recorder.drive_statuses()[0].source_time_ns, recorder.contacts()[0].source_time_ns);
  EXPECT_LE(recorder.acceptance_results()[0].source_time_ns, recorder.run_infos()[0].source_time_ns);
  const DdsPublisherStats stats = publisher.stats();
  EXPECT_EQ(stats.samples_written, 7u);
  EXPECT_EQ(stats.written[topic_index(Topic::event)], 2u);
  EXPECT_EQ(stats.write_errors, 0u);
}

TEST(DdsPublisher, LateJoinerGetsTheLatestRunStatusTheEventsTheAcceptanceResultAndTheRunInfo) {
  // Given a publisher that has written three RunStatus, two Events and an AcceptanceResult, with no
  // reader anywhere
  const std::uint32_t domain = unique_domain();
  const std::string run = unique_run_id("late");
  TelemetryQueue queue;
  DdsPublisher publisher(queue, {.domain_id = domain, .run_id = run});
  ASSERT_TRUE(queue.post(run_status("home", 0)));
  ASSERT_TRUE(queue.post(run_status("enable", 0)));
  ASSERT_TRUE(queue.post(run_status("gait", 7)));
  EventSample first;
  first.code = 1;
  first.text = "homed";
  EventSample second;
  second.code = 2;
  second.severity = Severity::warning;
  second.text = "overrun";
  ASSERT_TRUE(queue.post(first));
  ASSERT_TRUE(queue.post(second));
  AcceptanceResultSample acceptance;
  acceptance.passed = true;
  acceptance.add({"cycles completed", 10, 10, CheckState::passed, "count"});
  ASSERT_TRUE(queue.post(acceptance));
  ASSERT_TRUE(queue.post(run_info()));
  ASSERT_EQ(publisher.drain_now(), 7u);
  // When a recorder joins afterwards
  DdsRecorder recorder({.domain_id = domain, .run_id = run});
  ASSERT_TRUE(recorder.wait_until(
      [](const DdsRecorder& r) {
        return !r.run_statuses().empty() && r.events().size() >= 2 && !r.acceptance_results().empty() &&
               !r.run_infos().empty();
      },
      kDeliveryTimeout))
      << recorder.run_statuses().size() << " RunStatus, " << recorder.events().size() << " Events, "
      << recorder.acceptance_results().size() << " AcceptanceResults";
  // Then it has the latest RunStatus only (keep-last 1), both events in order, and the result
  EXPECT_EQ(recorder.run_statuses().size(), 1u);
  EXPECT_EQ(recorder.run_statuses().back().sample, run_status("gait", 7));
  ASSERT_EQ(recorder.events().size(), 2u);
  EXPECT_EQ(recorder.events()[0].sample, first);
  EXPECT_EQ(recorder.events()[1].sample, second);
  ASSERT_EQ(recorder.acceptance_results().size(), 1u);
  EXPECT_EQ(recorder.acceptance_results()[0].sample, acceptance);
  EXPECT_EQ(recorder.acceptance_results()[0].run_id, run);
  // and the RunInfo: a recorder that starts late can still judge the run
  ASSERT_EQ(recorder.run_infos().size(), 1u);
  EXPECT_EQ(recorder.run_infos()[0].sample, run_info());
}

TEST(DdsPublisher, ALateJoinerGetsTheLastStreamSamplesFromTheirStart) {
  // The stream topics are transient-local with a depth of kStreamHistoryDepth per run: a reader that
  // matches after more than that many samples gets exactly the last ones, in order.
  const std::uint32_t domain = unique_domain();
  const std::string run = unique_run_id("late");
  TelemetryQueue queue;
  DdsPublisher publisher(queue, {.domain_id = domain, .run_id = run});
  const std::uint32_t written = static_cast<std::uint32_t>(kStreamHistoryDepth) + 500;
  for (std::uint32_t i = 0; i < written; ++i) {
    ASSERT_TRUE(queue.try_push(joint_state(i)));
    if (i % 1000 == 999) publisher.drain_now();  // the ring holds fewer than are written
  }
  publisher.drain_now();
  DdsRecorder recorder({.domain_id = domain, .run_id = run});
  ASSERT_TRUE(recorder.wait_until(
      [](const DdsRecorder& r) { return r.joint_states().size() >= static_cast<std::size_t>(kStreamHistoryDepth); },
      kDeliveryTimeout));
  ASSERT_EQ(recorder.joint_states().size(), static_cast<std::size_t>(kStreamHistoryDepth));
  for (std::size_t k = 0; k < recorder.joint_states().size(); ++k) {
    ASSERT_EQ(recorder.joint_states()[k].seq, written - kStreamHistoryDepth + k);
  }
  EXPECT_EQ(recorder.joint_states().back().sample, joint_state(written - 1));
}

TEST(DdsPublisher, RunIdTiesEachRunsSamplesTogether) {
  // Given two runs publishing on one domain at the same time
  const std::uint32_t domain = unique_domain();
  const std::string run_a = unique_run_id("a");
  const std::string run_b = unique_run_id("b");
  DdsRecorder only_a({.domain_id = domain, .run_id = run_a});
  DdsRecorder every_run({.domain_id = domain, .run_id = ""});
  TelemetryQueue queue_a;
  TelemetryQueue queue_b;
  DdsPublisher a(queue_a, {.domain_id = domain, .run_id = run_a});
  DdsPublisher b(queue_b, {.domain_id = domain, .run_id = run_b});
  ASSERT_TRUE(a.wait_for_readers(Topic::joint_state, 2, kDiscoveryTimeout));
  ASSERT_TRUE(b.wait_for_readers(Topic::joint_state, 2, kDiscoveryTimeout));
  // When A writes 30 JointStates and B 20, interleaved
  for (std::uint64_t i = 0; i < 30; ++i) {
    ASSERT_TRUE(queue_a.try_push(joint_state(i)));
    if (i < 20) {
      ASSERT_TRUE(queue_b.try_push(joint_state(1000 + i)));
    }
  }
  a.start();
  b.start();
  a.stop();
  b.stop();
  // Then the filtered recorder has A's only, and each run counts its own seq from 0
  ASSERT_TRUE(every_run.wait_until([](const DdsRecorder& r) { return r.joint_states().size() >= 50; },
                                   kDeliveryTimeout));
  ASSERT_TRUE(only_a.wait_until([](const DdsRecorder& r) { return r.joint_states().size() >= 30; },
                                kDeliveryTimeout));
  only_a.poll();
  EXPECT_EQ(only_a.joint_states().size(), 30u);
  for (std::size_t i = 0; i < only_a.joint_states().size(); ++i) {
    EXPECT_EQ(only_a.joint_states()[i].run_id, run_a);
    EXPECT_EQ(only_a.joint_states()[i].seq, i);
  }
  std::uint64_t next_a = 0;
  std::uint64_t next_b = 0;
  for (const Received<JointStateSample>& got : every_run.joint_states()) {
    if (got.run_id == run_a) {
      EXPECT_EQ(got.seq, next_a);
      EXPECT_EQ(got.sample, joint_state(next_a));
      ++next_a;
    } else {
      ASSERT_EQ(got.run_id, run_b);
      EXPECT_EQ(got.seq, next_b);
      EXPECT_EQ(got.sample, joint_state(1000 + next_b));
      ++next_b;
    }
  }
  EXPECT_EQ(next_a, 30u);
  EXPECT_EQ(next_b, 20u);
}

TEST(DdsPublisher, SummaryNamesEveryTopicAndTheLosses) {
  DdsPublisherStats stats;
  stats.written = {5000, 4999, 4998, 2, 12, 1, 1};
  stats.samples_written = 15013;
  stats.queue.loop_overflows = 3;
  stats.write_errors = 1;
  stats.last_write_error = -10;  // DDS_RETCODE_TIMEOUT
  EXPECT_EQ(summary("r1", stats),
            "telemetry run r1: 15013 samples written (JointState 5000, DriveStatus 4999, Contact 4998, Event 2, "
            "RunStatus 12, AcceptanceResult 1, RunInfo 1), 3 ring overflows, 1 write errors (last: Timeout)");
}

TEST(DdsPublisher, AScenarioLongerThanRunInfoHoldsIsCutAndSaysSo) {
  RunInfoSample info;
  info.set_scenario_yaml(std::string(kMaxScenarioYamlBytes + 10, '#'));
  EXPECT_TRUE(info.scenario_yaml_truncated);
  EXPECT_EQ(info.scenario_yaml.view().size(), kMaxScenarioYamlBytes);
  info.set_scenario_yaml("name: short\n");
  EXPECT_FALSE(info.scenario_yaml_truncated);
}

TEST(DdsPublisher, AnEmptyRunIdIsRefused) {
  TelemetryQueue queue;
  EXPECT_THROW(DdsPublisher(queue, {.domain_id = unique_domain(), .run_id = ""}), std::runtime_error);
}

}  // namespace
