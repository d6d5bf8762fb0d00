// Heartbeat consumer and producer on virtual time (no sleeps): the consumer's timeout event comes
// once, exactly after the consumer time, and never before the first heartbeat; the producer keeps
// its period without drift.

#include <legbench/drivers/canopen/heartbeat.h>

#include <gtest/gtest.h>

#include "canopen_test_support.h"

namespace legbench::canopen {
namespace {

using namespace std::chrono_literals;
using Kind = HeartbeatEvent::Kind;
using testing::frame;

class HeartbeatConsumerTest : public ::testing::Test {
 protected:
  HeartbeatConsumer consumer{NodeId{3}, 150ms};
};

TEST_F(HeartbeatConsumerTest, NothingIsWatchedBeforeTheFirstHeartbeat) {
  EXPECT_FALSE(consumer.monitoring());
  EXPECT_FALSE(consumer.check(10s).has_value());
  EXPECT_FALSE(consumer.deadline().has_value());
}

TEST_F(HeartbeatConsumerTest, WatchFromTimesOutAProducerWhoseFirstHeartbeatNeverComes) {
  consumer.watch_from(40ms);  // the producer time was configured at 40 ms: a heartbeat is due by 190 ms
  EXPECT_TRUE(consumer.monitoring());
  EXPECT_EQ(consumer.deadline(), 190ms);
  EXPECT_FALSE(consumer.check(190ms).has_value());
  const auto timeout = consumer.check(190ms + 1ns);
  ASSERT_TRUE(timeout.has_value());
  EXPECT_EQ(timeout->kind, Kind::timeout);
  EXPECT_EQ(timeout->state, std::nullopt) << "no state was ever reported";
}

TEST_F(HeartbeatConsumerTest, WatchFromThenAHeartbeatInTimeIsTheFirstHeartbeat) {
  consumer.watch_from(40ms);
  const auto event = consumer.feed(encode_heartbeat(3, NmtState::pre_operational), 100ms);
  ASSERT_TRUE(event.has_value());
  EXPECT_EQ(event->kind, Kind::state_changed);
  EXPECT_EQ(consumer.deadline(), 250ms);
  EXPECT_FALSE(consumer.check(250ms).has_value());
}

TEST_F(HeartbeatConsumerTest, FirstHeartbeatStartsMonitoringAndReportsTheState) {
  const auto event = consumer.feed(encode_heartbeat(3, NmtState::pre_operational), 100ms);
  ASSERT_TRUE(event.has_value());
  EXPECT_EQ(event->kind, Kind::state_changed);
  EXPECT_EQ(event->state, NmtState::pre_operational);
  EXPECT_EQ(event->previous_state, std::nullopt);
  EXPECT_EQ(event->at, 100ms);
  EXPECT_TRUE(consumer.monitoring());
  EXPECT_EQ(consumer.deadline(), 250ms);
}

TEST_F(HeartbeatConsumerTest, SameStateAgainIsNoEventAndAStateChangeIs) {
  (void)consumer.feed(encode_heartbeat(3, NmtState::pre_operational), 0ms);
  EXPECT_FALSE(consumer.feed(encode_heartbeat(3, NmtState::pre_operational), 100ms).has_value());
  const auto event = consumer.feed(encode_heartbeat(3, NmtState::operational), 200ms);
  ASSERT_TRUE(event.has_value());
  EXPECT_EQ(event->kind, Kind::state_changed);
  EXPECT_EQ(event->state, NmtState::operational);
  EXPECT_EQ(event->previous_state, NmtState::pre_operational);
}

TEST_F(HeartbeatConsumerTest, TimeoutComesOnceJustAfterTheConsumerTime) {
  (void)consumer.feed(encode_heartbeat(3, NmtState::operational), 1000ms);
  EXPECT_FALSE(consumer.check(1150ms).has_value()) << "the deadline itself is still in time";
  const auto timeout = consumer.check(1150ms + 1ns);
  ASSERT_TRUE(timeout.has_value());
  EXPECT_EQ(timeout->kind, Kind::timeout);
  EXPECT_EQ(timeout->node, NodeId{3});
  EXPECT_EQ(timeout->state, NmtState::operational) << "the last state known";
  EXPECT_TRUE(consumer.timed_out());
  EXPECT_FALSE(consumer.check(2s).has_value()) << "reported once";
  EXPECT_FALSE(consumer.check(20s).has_value());
}

TEST_F(HeartbeatConsumerTest, HeartbeatExactlyAtTheDeadlineIsInTimeWhicheverComesFirst) {
  HeartbeatConsumer check_first{NodeId{3}, 150ms};
  (void)check_first.feed(encode_heartbeat(3, NmtState::operational), 0ms);
  EXPECT_FALSE(check_first.check(150ms).has_value());
  (void)check_first.feed(encode_heartbeat(3, NmtState::operational), 150ms);
  EXPECT_FALSE(check_first.check(300ms).has_value());

  (void)consumer.feed(encode_heartbeat(3, NmtState::operational), 0ms);
  (void)consumer.feed(encode_heartbeat(3, NmtState::operational), 150ms);
  EXPECT_FALSE(consumer.check(150ms).has_value());
  EXPECT_FALSE(consumer.check(300ms).has_value());
}

TEST_F(HeartbeatConsumerTest, NextHeartbeatAfterATimeoutResumes) {
  (void)consumer.feed(encode_heartbeat(3, NmtState::operational), 0ms);
  ASSERT_TRUE(consumer.check(200ms).has_value());
  const auto resumed = consumer.feed(encode_heartbeat(3, NmtState::operational), 300ms);
  ASSERT_TRUE(resumed.has_value());
  EXPECT_EQ(resumed->kind, Kind::resumed);
  EXPECT_FALSE(consumer.timed_out());
  EXPECT_FALSE(consumer.check(450ms).has_value());
  EXPECT_TRUE(consumer.check(451ms).has_value()) << "a second loss is reported again";
}

TEST_F(HeartbeatConsumerTest, BootUpIsReportedAndPausesMonitoring) {
  (void)consumer.feed(encode_heartbeat(3, NmtState::operational), 0ms);
  const auto boot = consumer.feed(encode_boot_up(3), 100ms);
  ASSERT_TRUE(boot.has_value());
  EXPECT_EQ(boot->kind, Kind::boot_up);
  EXPECT_EQ(boot->previous_state, NmtState::operational);
  EXPECT_FALSE(consumer.monitoring());
  EXPECT_FALSE(consumer.check(10s).has_value()) << "no heartbeat since the reset: nothing to miss yet";
  const auto first = consumer.feed(encode_heartbeat(3, NmtState::pre_operational), 11s);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->kind, Kind::state_changed);
  EXPECT_TRUE(consumer.monitoring());
}

TEST_F(HeartbeatConsumerTest, OtherNodesServicesAndMalformedFramesAreIgnored) {
  EXPECT_FALSE(consumer.feed(encode_heartbeat(4, NmtState::operational), 0ms).has_value());
  EXPECT_FALSE(consumer.feed(frame(0x183, {0x05}), 0ms).has_value());
  EXPECT_FALSE(consumer.feed(frame(0x703, {0x05, 0x00}), 0ms).has_value());
  EXPECT_FALSE(consumer.feed(frame(0x703, {0x85}), 0ms).has_value());
  EXPECT_FALSE(consumer.feed(encode_guard_request(3), 0ms).has_value());
  EXPECT_FALSE(consumer.monitoring());
}

TEST(HeartbeatConsumer, ZeroConsumerTimeNeverTimesOut) {
  HeartbeatConsumer consumer{NodeId{3}, 0ms};
  (void)consumer.feed(encode_heartbeat(3, NmtState::operational), 0ms);
  EXPECT_FALSE(consumer.monitoring());
  EXPECT_FALSE(consumer.check(1h).has_value());
  EXPECT_EQ(consumer.last_state(), NmtState::operational);
}

TEST(HeartbeatProducer, SendsOnTheFirstCallThenEveryPeriodWithoutDrift) {
  HeartbeatProducer producer{NodeId{2}, 100ms, NmtState::pre_operational};
  const auto first = producer.due(5ms);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(*first, frame(0x702, {0x7F}));
  EXPECT_FALSE(producer.due(104ms).has_value());
  EXPECT_TRUE(producer.due(105ms).has_value());
  EXPECT_TRUE(producer.due(207ms).has_value()) << "2 ms late";
  EXPECT_EQ(producer.next_due(), 305ms) << "the schedule keeps its phase";
  producer.set_state(NmtState::operational);
  const auto next = producer.due(305ms);
  ASSERT_TRUE(next.has_value());
  EXPECT_EQ(*next, frame(0x702, {0x05}));
}

TEST(HeartbeatProducer, ALateCallRestartsTheScheduleAndSendsOne) {
  HeartbeatProducer producer{NodeId{2}, 100ms};
  ASSERT_TRUE(producer.due(0ms).has_value());
  ASSERT_TRUE(producer.due(550ms).has_value());
  EXPECT_FALSE(producer.due(600ms).has_value()) << "no burst of the missed ones";
  EXPECT_EQ(producer.next_due(), 650ms);
}

TEST(HeartbeatProducer, ZeroPeriodIsOff) {
  HeartbeatProducer producer{NodeId{2}, 0ms};
  EXPECT_FALSE(producer.due(0ms).has_value());
  EXPECT_FALSE(producer.due(1h).has_value());
  producer.set_period(10ms);
  EXPECT_TRUE(producer.due(1h).has_value());
}

TEST(HeartbeatProducerConsumer, ProducerKeepsTheConsumerQuietUntilItStops) {
  HeartbeatProducer producer{NodeId{7}, 100ms, NmtState::operational};
  HeartbeatConsumer consumer{NodeId{7}, 150ms};
  int timeouts = 0;
  for (auto now = 0ms; now < 2000ms; now += 2ms) {  // a 500 Hz loop
    if (now < 1000ms) {
      if (const auto heartbeat = producer.due(now)) (void)consumer.feed(*heartbeat, now);
    }
    if (const auto event = consumer.check(now)) {
      ++timeouts;
      EXPECT_EQ(event->at, 1052ms) << "last heartbeat at 900 ms + 150 ms, first check after it";
    }
  }
  EXPECT_EQ(timeouts, 1);
}

}  // namespace
}  // namespace legbench::canopen
