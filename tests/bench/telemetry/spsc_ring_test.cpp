// SpscRing: order and completeness across two threads, overflow drops the new sample and counts
// it, and neither side allocates. Run it under -DLEGBENCH_SANITIZE=thread too (build-dds-tsan).

#include <legbench/bench/telemetry/spsc_ring.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <thread>
#include <vector>

#include "tests/support/allocation_counter.h"

namespace {

using legbench::telemetry::SpscRing;

// A payload whose parts must arrive together: a torn or stale slot breaks check == ~seq.
struct Payload {
  std::uint64_t seq = 0;
  std::uint64_t check = 0;
  double values[6] = {};
};

TEST(SpscRing, RejectsCapacitiesThatAreNotPowersOfTwo) {
  EXPECT_THROW(SpscRing<int>(0), std::invalid_argument);
  EXPECT_THROW(SpscRing<int>(1), std::invalid_argument);
  EXPECT_THROW(SpscRing<int>(1000), std::invalid_argument);
  EXPECT_EQ(SpscRing<int>(1024).capacity(), 1024u);
}

TEST(SpscRing, FullRingDropsTheNewSampleAndCountsIt) {
  // Given a ring of 4 filled with 0..3
  SpscRing<int> ring(4);
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(ring.try_push(i));
  // When two more are pushed
  EXPECT_FALSE(ring.try_push(100));
  EXPECT_FALSE(ring.try_push(101));
  // Then both are counted as overflows, and the ring still holds the old 0..3 in order
  EXPECT_EQ(ring.overflow_count(), 2u);
  EXPECT_EQ(ring.pushed_count(), 4u);
  EXPECT_EQ(ring.size(), 4u);
  int value = -1;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(ring.try_pop(value));
    EXPECT_EQ(value, i);
  }
  EXPECT_FALSE(ring.try_pop(value));
  // And room frees up again after the pops
  EXPECT_TRUE(ring.try_push(5));
  ASSERT_TRUE(ring.try_pop(value));
  EXPECT_EQ(value, 5);
}

TEST(SpscRing, WrapsAroundManyTimesInOrder) {
  SpscRing<std::uint64_t> ring(8);
  std::uint64_t next_out = 0;
  std::uint64_t value = 0;
  for (std::uint64_t i = 0; i < 1000; ++i) {
    ASSERT_TRUE(ring.try_push(i));
    if (i % 3 != 0) {  // drain slower than filling for a while, so the ring is often partly full
      ASSERT_TRUE(ring.try_pop(value));
      EXPECT_EQ(value, next_out++);
    }
    while (ring.size() > 6) {
      ASSERT_TRUE(ring.try_pop(value));
      EXPECT_EQ(value, next_out++);
    }
  }
  while (ring.try_pop(value)) EXPECT_EQ(value, next_out++);
  EXPECT_EQ(next_out, 1000u);
  EXPECT_EQ(ring.overflow_count(), 0u);
}

TEST(SpscRing, TwoThreadsPassEverySampleInOrderAndCountEveryRefusal) {
  // Given a small ring, so the producer often finds it full
  constexpr std::uint64_t kSamples = 50'000;
  SpscRing<Payload> ring(256);
  // Spin a little before yielding: on two cores shared with builds a yield can cost a time slice.
  const auto back_off = [](unsigned& misses) {
    if (++misses % 64 == 0) std::this_thread::yield();
  };
  std::uint64_t refused = 0;
  // When one thread pushes 0..N-1 (retrying a refused sample) and another pops
  std::thread producer([&] {
    unsigned misses = 0;
    for (std::uint64_t seq = 0; seq < kSamples;) {
      Payload p;
      p.seq = seq;
      p.check = ~seq;
      p.values[5] = static_cast<double>(seq);
      if (ring.try_push(p)) {
        ++seq;
      } else {
        ++refused;
        back_off(misses);
      }
    }
  });
  std::vector<std::uint64_t> bad;
  std::uint64_t expected = 0;
  Payload p;
  unsigned misses = 0;
  while (expected < kSamples) {
    if (!ring.try_pop(p)) {
      back_off(misses);
      continue;
    }
    if (p.seq != expected || p.check != ~expected || p.values[5] != static_cast<double>(expected)) bad.push_back(expected);
    ++expected;
  }
  producer.join();
  // Then every sample arrived once, whole and in order, and each refusal was counted
  EXPECT_TRUE(bad.empty()) << bad.size() << " samples out of order or torn, first at " << bad.front();
  EXPECT_EQ(ring.pushed_count(), kSamples);
  EXPECT_EQ(ring.popped_count(), kSamples);
  EXPECT_EQ(ring.overflow_count(), refused);
  EXPECT_FALSE(ring.try_pop(p));
}

TEST(SpscRing, PushAndPopAllocateNothing) {
  SpscRing<Payload> ring(16);
  Payload p;
  std::uint64_t allocations = 0;
  {
    const legbench::test::AllocationWindow window;
    for (std::uint64_t i = 0; i < 100; ++i) {
      p.seq = i;
      ring.try_push(p);
      ring.try_push(p);  // fills up: the overflow path too
      ring.try_pop(p);
    }
    allocations = window.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(ring.overflow_count(), 0u);  // the overflow path was taken
}

}  // namespace
