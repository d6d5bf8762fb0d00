// TelemetryQueue: the loop's lock-free side allocates nothing; posts from several threads all
// arrive (or are counted); counts add up.

#include <legbench/bench/telemetry/telemetry_queue.h>

#include <gtest/gtest.h>

#include <thread>
#include <variant>
#include <vector>

#include "tests/support/allocation_counter.h"

namespace {

using namespace legbench::telemetry;

TEST(TelemetryQueue, LoopPushesOfEveryKindAllocateNothing) {
  TelemetryQueue queue({.loop_capacity = 64, .status_capacity = 4});
  JointStateSample joints;
  joints.joints[1].actual_position_rad = 0.5;
  EventSample event;
  event.severity = Severity::fault;
  event.source = "supervisor";
  event.text = "following error on knee";
  std::uint64_t allocations = 0;
  {
    const legbench::test::AllocationWindow window;
    for (int i = 0; i < 20; ++i) {
      queue.try_push(joints);
      queue.try_push(DriveStatusSample{});
      queue.try_push(ContactSample{});
      queue.try_push(event);
    }
    allocations = window.count();
  }
  EXPECT_EQ(allocations, 0u);
  const TelemetryQueueCounts counts = queue.counts();
  EXPECT_EQ(counts.loop_pushed, 64u);
  EXPECT_EQ(counts.loop_overflows, 16u);
  LoopSample out;
  ASSERT_TRUE(queue.try_pop(out));
  ASSERT_TRUE(std::holds_alternative<JointStateSample>(out));
  EXPECT_EQ(std::get<JointStateSample>(out).joints[1].actual_position_rad, 0.5);
}

TEST(TelemetryQueue, PostsFromSeveralThreadsAllArrive) {
  TelemetryQueue queue({.loop_capacity = 2, .status_capacity = 512});
  constexpr int kThreads = 4;
  constexpr int kPerThread = 100;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&queue, t] {
      for (int i = 0; i < kPerThread; ++i) {
        EventSample e;
        e.code = static_cast<std::uint32_t>(t * 1000 + i);
        queue.post(e);
      }
    });
  }
  for (std::thread& t : threads) t.join();
  std::vector<int> next(kThreads, 0);
  StatusSample out;
  int taken = 0;
  while (queue.try_pop(out)) {
    const std::uint32_t code = std::get<EventSample>(out).code;
    const int t = static_cast<int>(code / 1000);
    EXPECT_EQ(static_cast<int>(code % 1000), next[t]) << "per-thread order kept";
    ++next[t];
    ++taken;
  }
  EXPECT_EQ(taken, kThreads * kPerThread);
  EXPECT_EQ(queue.counts().status_posted, static_cast<std::uint64_t>(kThreads * kPerThread));
  EXPECT_EQ(queue.counts().status_overflows, 0u);
  EXPECT_TRUE(queue.empty());
}

TEST(TelemetryText, CutsLongTextAndStaysTerminated) {
  FixedText<8> text("abcdefghijk");
  EXPECT_EQ(text.view(), "abcdefg");
  EXPECT_EQ(text.c_str()[7], '\0');
  text.assign("hi");
  EXPECT_EQ(text.view(), "hi");
}

TEST(TelemetryText, AcceptanceResultRefusesTooManyChecksAndFails) {
  AcceptanceResultSample result;
  result.passed = true;
  for (std::size_t i = 0; i < kMaxAcceptanceChecks; ++i) ASSERT_TRUE(result.add({"c", 1, 2, CheckState::passed, "count"}));
  EXPECT_TRUE(result.passed);
  EXPECT_FALSE(result.add({"one too many", 1, 2, CheckState::passed, "count"}));
  EXPECT_FALSE(result.passed);
  EXPECT_EQ(result.check_count, kMaxAcceptanceChecks);
}

}  // namespace
