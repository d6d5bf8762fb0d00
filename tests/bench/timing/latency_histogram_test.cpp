// The latency histograms: the bucket layout (every value in exactly one bucket, no bucket wider than
// 1/128 of its lowest value), percentiles against an exact sort of random data, the edge cases
// (empty, one sample, negative, beyond 10 s), merge and reset, the loop-side recorder equal to the
// plain one, no allocation, and a reader copying out while the writer records (no torn copies).

#include <legbench/bench/timing/latency_histogram.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <memory>
#include <random>
#include <thread>
#include <vector>

#include "tests/support/allocation_counter.h"

namespace legbench::timing {
namespace {

namespace layout = histogram_layout;

// The nearest-rank percentile of sorted samples: the reference the histogram is held to.
std::int64_t exact_percentile(const std::vector<std::int64_t>& sorted, double percentile) {
  if (percentile <= 0.0) {
    return sorted.front();
  }
  return sorted[layout::percentile_rank(percentile, sorted.size()) - 1];
}

void expect_within_resolution(const LatencySnapshot& histogram, std::vector<std::int64_t> samples) {
  std::sort(samples.begin(), samples.end());
  for (const double p : {0.0, 0.1, 1.0, 10.0, 25.0, 50.0, 75.0, 90.0, 99.0, 99.9, 99.99, 100.0}) {
    const std::int64_t exact = exact_percentile(samples, p);
    const std::int64_t estimate = histogram.percentile_ns(p);
    // Never below the exact sample, above it by at most the bucket's width.
    EXPECT_GE(estimate, exact) << "p" << p;
    EXPECT_LE(static_cast<double>(estimate - exact), static_cast<double>(exact) * layout::kRelativeResolution)
        << "p" << p << ": exact " << exact << " ns, histogram " << estimate << " ns";
  }
  EXPECT_EQ(histogram.min_ns(), samples.front());
  EXPECT_EQ(histogram.max_ns(), samples.back());
  EXPECT_EQ(histogram.count(), samples.size());
}

double exact_mean(const std::vector<std::int64_t>& samples) {
  long double sum = 0;
  for (const auto s : samples) sum += s;
  return static_cast<double>(sum / static_cast<long double>(samples.size()));
}

// ------------------------------------------------------------------------------------------------
// Layout

TEST(HistogramLayout, EveryBucketHoldsItsOwnRangeAndNoMore) {
  for (std::size_t i = 0; i < layout::kBucketCount; ++i) {
    const std::int64_t low = layout::bucket_lowest_ns(i);
    const std::int64_t high = layout::bucket_highest_ns(i);
    ASSERT_LE(low, high) << i;
    ASSERT_EQ(layout::bucket_index(low), i);
    ASSERT_EQ(layout::bucket_index(high), i);
    if (i + 1 < layout::kBucketCount) {
      ASSERT_EQ(high + 1, layout::bucket_lowest_ns(i + 1)) << "a gap or an overlap after bucket " << i;
    }
    // The resolution: a bucket is at most 1/128 of its lowest value wide (exact below 256 ns).
    if (low < layout::kLinearLimitNs) {
      ASSERT_EQ(low, high);
    } else {
      ASSERT_LE(static_cast<double>(high - low + 1) / static_cast<double>(low), layout::kRelativeResolution) << i;
    }
  }
  EXPECT_EQ(layout::bucket_lowest_ns(0), 0);
  EXPECT_LT(layout::bucket_index(layout::kHighestTrackableNs), layout::kBucketCount);
  EXPECT_GE(layout::bucket_highest_ns(layout::kBucketCount - 1), layout::kHighestTrackableNs);
}

TEST(HistogramLayout, ExactBelow256AndOctavesAbove) {
  EXPECT_EQ(layout::bucket_index(255), 255U);
  EXPECT_EQ(layout::bucket_index(256), 256U);  // [256, 257]: width 2
  EXPECT_EQ(layout::bucket_index(257), 256U);
  EXPECT_EQ(layout::bucket_index(258), 257U);
  EXPECT_EQ(layout::bucket_lowest_ns(256 + 128), 512);  // the next octave, width 4
  EXPECT_EQ(layout::bucket_highest_ns(256 + 128), 515);
}

TEST(HistogramLayout, NearestRank) {
  EXPECT_EQ(layout::percentile_rank(50, 100), 50U);
  EXPECT_EQ(layout::percentile_rank(50, 101), 51U);
  EXPECT_EQ(layout::percentile_rank(99, 100), 99U);
  EXPECT_EQ(layout::percentile_rank(99.9, 1000), 999U);  // 99.9 is not exact in binary
  EXPECT_EQ(layout::percentile_rank(99.9, 1001), 1000U);
  EXPECT_EQ(layout::percentile_rank(99.99, 10000), 9999U);
  EXPECT_EQ(layout::percentile_rank(100, 7), 7U);
  EXPECT_EQ(layout::percentile_rank(0.0001, 7), 1U);
  EXPECT_EQ(layout::percentile_rank(0, 7), 1U);
  EXPECT_EQ(layout::percentile_rank(150, 7), 7U);
  EXPECT_EQ(layout::percentile_rank(50, 0), 0U);
}

// ------------------------------------------------------------------------------------------------
// Percentiles against an exact sort

TEST(LatencySnapshot, LogUniformFrom1NsTo10SWithinResolution) {
  std::mt19937_64 random(20261214);
  std::uniform_real_distribution<double> exponent(0.0, 10.0);  // 10^0 .. 10^10 ns
  std::vector<std::int64_t> samples(200'000);
  LatencySnapshot histogram;
  for (auto& s : samples) {
    s = static_cast<std::int64_t>(std::pow(10.0, exponent(random)));
    histogram.record(s);
  }
  expect_within_resolution(histogram, samples);
  EXPECT_NEAR(histogram.mean_ns(), exact_mean(samples), 1e-9 * exact_mean(samples));
  EXPECT_EQ(histogram.saturated_count(), 0U);
}

TEST(LatencySnapshot, LatencyLikeDataWithATailWithinResolution) {
  // Wake-up latencies as a loaded non-RT kernel gives them: ~20 us, a few ms-long outliers.
  std::mt19937_64 random(7);
  std::normal_distribution<double> body(20'000.0, 4'000.0);
  std::exponential_distribution<double> tail(1.0 / 300'000.0);
  std::bernoulli_distribution outlier(0.002);
  std::vector<std::int64_t> samples(100'000);
  LatencySnapshot histogram;
  for (auto& s : samples) {
    s = std::max<std::int64_t>(1, static_cast<std::int64_t>(outlier(random) ? tail(random) : body(random)));
    histogram.record(s);
  }
  expect_within_resolution(histogram, samples);
}

TEST(LatencySnapshot, SmallValuesAreExact) {
  std::vector<std::int64_t> samples;
  LatencySnapshot histogram;
  for (std::int64_t v = 0; v < 256; ++v) {
    for (int k = 0; k < 3; ++k) {
      samples.push_back(v);
      histogram.record(v);
    }
  }
  std::sort(samples.begin(), samples.end());
  for (const double p : {1.0, 33.0, 50.0, 99.0, 100.0}) {
    EXPECT_EQ(histogram.percentile_ns(p), exact_percentile(samples, p)) << p;
  }
}

// ------------------------------------------------------------------------------------------------
// Edge cases

TEST(LatencySnapshot, EmptyAnswersZero) {
  const LatencySnapshot histogram;
  EXPECT_EQ(histogram.count(), 0U);
  EXPECT_EQ(histogram.min_ns(), 0);
  EXPECT_EQ(histogram.max_ns(), 0);
  EXPECT_EQ(histogram.mean_ns(), 0.0);
  EXPECT_EQ(histogram.percentile_ns(50), 0);
  EXPECT_EQ(histogram.percentile_ns(100), 0);
}

TEST(LatencySnapshot, OneSampleIsEveryPercentile) {
  LatencySnapshot histogram;
  histogram.record(123'456);
  for (const double p : {0.0, 50.0, 99.9, 100.0}) {
    EXPECT_EQ(histogram.percentile_ns(p), 123'456) << p;  // clamped to the exact max, not the bucket top
  }
  EXPECT_EQ(histogram.mean_ns(), 123'456.0);
}

TEST(LatencySnapshot, PercentileOutsideRangeIsClamped) {
  LatencySnapshot histogram;
  for (std::int64_t v = 1; v <= 100; ++v) histogram.record(v);
  EXPECT_EQ(histogram.percentile_ns(-5), 1);
  EXPECT_EQ(histogram.percentile_ns(250), 100);
}

TEST(LatencySnapshot, NegativeIsRecordedAsZeroAndCounted) {
  LatencySnapshot histogram;
  histogram.record(-40);
  histogram.record(100);
  EXPECT_EQ(histogram.negative_count(), 1U);
  EXPECT_EQ(histogram.min_ns(), 0);
  EXPECT_EQ(histogram.bucket_count(0), 1U);
  EXPECT_EQ(histogram.mean_ns(), 50.0);
}

TEST(LatencySnapshot, BeyondTenSecondsSaturatesButMaxIsExact) {
  LatencySnapshot histogram;
  for (int i = 0; i < 99; ++i) histogram.record(1'000);
  histogram.record(25'000'000'000);  // 25 s
  EXPECT_EQ(histogram.saturated_count(), 1U);
  EXPECT_EQ(histogram.max_ns(), 25'000'000'000);
  EXPECT_EQ(histogram.percentile_ns(100), 25'000'000'000);
  EXPECT_EQ(histogram.percentile_ns(99), 1'003);  // the top of bucket [1000, 1003]
  EXPECT_EQ(histogram.bucket_count(layout::bucket_index(layout::kHighestTrackableNs)), 1U);
  // The sum counts the saturated sample as 10 s, and cannot overflow on absurd values.
  EXPECT_DOUBLE_EQ(histogram.mean_ns(), (99 * 1'000.0 + 1e10) / 100);
  for (int i = 0; i < 1000; ++i) histogram.record(std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(histogram.max_ns(), std::numeric_limits<std::int64_t>::max());
  EXPECT_GT(histogram.mean_ns(), 9e9);
}

// ------------------------------------------------------------------------------------------------
// Merge and reset

TEST(LatencySnapshot, MergeOfTwoHalvesIsTheWhole) {
  std::mt19937_64 random(3);
  std::uniform_int_distribution<std::int64_t> value(0, 5'000'000);
  LatencySnapshot whole, first, second;
  for (int i = 0; i < 20'000; ++i) {
    const std::int64_t v = value(random);
    whole.record(v);
    (i % 3 == 0 ? first : second).record(v);
  }
  LatencySnapshot merged;
  merged.merge(first);
  merged.merge(LatencySnapshot{});  // merging nothing changes nothing
  merged.merge(second);
  for (std::size_t i = 0; i < layout::kBucketCount; ++i) {
    ASSERT_EQ(merged.bucket_count(i), whole.bucket_count(i)) << i;
  }
  EXPECT_EQ(merged.count(), whole.count());
  EXPECT_EQ(merged.min_ns(), whole.min_ns());
  EXPECT_EQ(merged.max_ns(), whole.max_ns());
  EXPECT_EQ(merged.mean_ns(), whole.mean_ns());
  EXPECT_EQ(merged.percentile_ns(99.9), whole.percentile_ns(99.9));
}

TEST(LatencySnapshot, MergeKeepsTheSmallerMinOfTheOther) {
  LatencySnapshot a, b;
  a.record(500);
  b.record(20);
  b.record(9'000);
  a.merge(b);
  EXPECT_EQ(a.min_ns(), 20);
  EXPECT_EQ(a.max_ns(), 9'000);
}

TEST(LatencySnapshot, ResetForgetsEverything) {
  LatencySnapshot histogram;
  histogram.record(-1);
  histogram.record(30'000'000'000);
  histogram.reset();
  EXPECT_EQ(histogram.count(), 0U);
  EXPECT_EQ(histogram.saturated_count(), 0U);
  EXPECT_EQ(histogram.negative_count(), 0U);
  histogram.record(77);
  EXPECT_EQ(histogram.min_ns(), 77);
  EXPECT_EQ(histogram.max_ns(), 77);
}

// ------------------------------------------------------------------------------------------------
// The loop-side recorder

TEST(LatencyHistogram, RecordsWhatThePlainOneRecords) {
  std::mt19937_64 random(11);
  std::uniform_int_distribution<std::int64_t> value(-10, 20'000'000'000);
  auto recorder = std::make_unique<LatencyHistogram>();
  LatencySnapshot plain;
  for (int i = 0; i < 10'000; ++i) {
    const std::int64_t v = value(random);
    recorder->record(v);
    plain.record(v);
  }
  LatencySnapshot copy;
  ASSERT_TRUE(recorder->read(copy));
  for (std::size_t i = 0; i < layout::kBucketCount; ++i) {
    ASSERT_EQ(copy.bucket_count(i), plain.bucket_count(i)) << i;
  }
  EXPECT_EQ(copy.count(), plain.count());
  EXPECT_EQ(copy.min_ns(), plain.min_ns());
  EXPECT_EQ(copy.max_ns(), plain.max_ns());
  EXPECT_EQ(copy.mean_ns(), plain.mean_ns());
  EXPECT_EQ(copy.saturated_count(), plain.saturated_count());
  EXPECT_EQ(copy.negative_count(), plain.negative_count());
  EXPECT_EQ(recorder->count(), plain.count());
  EXPECT_EQ(recorder->max_ns(), plain.max_ns());
  EXPECT_EQ(recorder->min_ns(), plain.min_ns());
}

TEST(LatencyHistogram, MergeAndReset) {
  auto recorder = std::make_unique<LatencyHistogram>();
  LatencySnapshot other;
  other.record(10);
  other.record(3'000);
  recorder->record(500);
  recorder->merge(other);
  LatencySnapshot copy;
  ASSERT_TRUE(recorder->read(copy));
  EXPECT_EQ(copy.count(), 3U);
  EXPECT_EQ(copy.min_ns(), 10);
  EXPECT_EQ(copy.max_ns(), 3'000);
  recorder->reset();
  ASSERT_TRUE(recorder->read(copy));
  EXPECT_EQ(copy.count(), 0U);
  EXPECT_EQ(copy.max_ns(), 0);
  recorder->merge(other);  // into an empty one: takes the other's min and max
  ASSERT_TRUE(recorder->read(copy));
  EXPECT_EQ(copy.min_ns(), 10);
}

TEST(LatencyHistogram, RecordAndReadAllocateNothing) {
  auto recorder = std::make_unique<LatencyHistogram>();
  auto copy = std::make_unique<LatencySnapshot>();
  bool read = false;
  std::uint64_t allocations = 0;
  {
    const test::AllocationWindow counter;
    for (std::int64_t i = 0; i < 10'000; ++i) recorder->record(i * 997);
    read = recorder->read(*copy);
    allocations = counter.count();
  }
  EXPECT_TRUE(read);
  EXPECT_EQ(allocations, 0U);
  EXPECT_EQ(copy->count(), 10'000U);
}

// The writer records a known sequence; every copy the reader gets must be a prefix of it: the
// buckets, the count, the sum and the max all of the same n samples. A copy torn by a concurrent
// record would show a count that disagrees with the buckets or the sum.
TEST(LatencyHistogram, AReaderNeverGetsATornCopy) {
  auto recorder = std::make_unique<LatencyHistogram>();
  // Sample i is small (300 ns) when i is even and large (5000 + i ns) when odd: the sum and the max
  // of a prefix then depend on its length.
  const auto sample = [](std::uint64_t i) {
    return i % 2 == 0 ? std::int64_t{300} : static_cast<std::int64_t>(5000 + i);
  };
  constexpr std::uint64_t kMinimumSamples = 200'000;
  constexpr std::uint64_t kMaximumSamples = 500'000'000;
  constexpr std::uint64_t kWantedReads = 2000;
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> good_reads{0};
  std::uint64_t failed_reads = 0;
  std::uint64_t inconsistent = 0;
  std::thread reader([&] {
    auto copy = std::make_unique<LatencySnapshot>();
    while (!done.load(std::memory_order_acquire)) {
      if (!recorder->read(*copy, 4)) {
        ++failed_reads;
        continue;
      }
      const std::uint64_t n = copy->count();
      std::uint64_t in_buckets = 0;
      for (std::size_t i = 0; i < layout::kBucketCount; ++i) in_buckets += copy->bucket_count(i);
      const std::uint64_t evens = (n + 1) / 2;
      const std::uint64_t odds = n / 2;  // i = 1, 3, ..., 2 odds - 1: their sum is odds^2
      const std::uint64_t sum = 300 * evens + 5000 * odds + odds * odds;
      const bool consistent = in_buckets == n && copy->bucket_count(layout::bucket_index(300)) == evens &&
                              (n < 2 || copy->max_ns() == sample(n % 2 == 0 ? n - 1 : n - 2)) &&
                              (n == 0 || std::fabs(copy->mean_ns() * static_cast<double>(n) -
                                                   static_cast<double>(sum)) < 0.5);
      inconsistent += consistent ? 0 : 1;
      good_reads.fetch_add(1, std::memory_order_relaxed);
    }
  });
  // Keep writing until the reader has copied often enough while the writer was busy. On a loaded
  // machine the reader may hardly be scheduled: the writer yields between bursts of records (the copies
  // still overlap the writes), and the count of samples only bounds a reader that never runs.
  std::uint64_t written = 0;
  while (written < kMaximumSamples &&
         (written < kMinimumSamples || good_reads.load(std::memory_order_relaxed) < kWantedReads)) {
    recorder->record(sample(written++));
    if (written % 1000 == 0) std::this_thread::yield();
  }
  done.store(true, std::memory_order_release);
  reader.join();
  LatencySnapshot last;
  ASSERT_TRUE(recorder->read(last));
  EXPECT_EQ(last.count(), written);
  EXPECT_GE(good_reads.load(), kWantedReads) << "the reader hardly ever got a copy";
  EXPECT_EQ(inconsistent, 0U) << good_reads.load() << " good reads, " << failed_reads << " failed";
  std::cout << "[          ] " << written << " records; " << good_reads.load() << " consistent copies, "
            << failed_reads << " reads that gave up after 4 attempts\n";
}

}  // namespace
}  // namespace legbench::timing
