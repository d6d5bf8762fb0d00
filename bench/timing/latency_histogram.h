#pragma once
// Latency histograms of the bench loop, HdrHistogram-like: log-linear buckets with a relative
// resolution of 1/128 (better than 2 significant decimal digits) from 1 ns to 10 s, so that
// p50 / p99 / p99.9 of a long run cost a fixed 28 KiB and O(1) per sample instead of keeping every
// sample. Two types share the bucket layout:
//   - LatencySnapshot: a plain value (record, percentile, min, max, mean, merge, reset), for one
//     thread: reports, offline analysis, the copy a slow thread reads out.
//   - LatencyHistogram: what the loop records into. One writer (the loop thread) and any number of
//     readers on other threads. record() is O(1), allocates nothing and takes no lock; a reader copies
//     it out with read() under a seqlock, retrying when the writer was in the middle of a record, so
//     the reader never blocks the writer (the writer never waits for anything).
//
// Bucket layout (HdrHistogram's, with 256 sub-buckets): values 0..255 ns each have their own
// bucket; above, every power-of-two range [2^k, 2^(k+1)) is split into 128 equal sub-buckets of
// width 2^(k-7), so a bucket is at most 1/128 of its lowest value wide. percentile_ns() answers
// the highest value of the bucket that holds the sample of that rank (clamped to the exact max):
// never below the exact answer, and above it by less than 1/128 of it. Values above 10 s
// (kHighestTrackableNs) go into the last bucket and are counted as saturated; max is kept exactly.
// Negative values (a clock that went backwards) are recorded as 0 and counted.

#include <array>
#include <atomic>
#include <bit>
#include <cstddef>
#include <cstdint>

namespace legbench::timing {

// The bucket arithmetic, shared by both types and by the tests.
namespace histogram_layout {

inline constexpr int kSubBucketBits = 7;                                          // 128 per octave
inline constexpr std::int64_t kSubBucketHalfCount = std::int64_t{1} << kSubBucketBits;  // 128
inline constexpr std::int64_t kLinearLimitNs = 2 * kSubBucketHalfCount;           // 256: exact below
inline constexpr std::int64_t kHighestTrackableNs = 10'000'000'000;               // 10 s
// Octaves above the linear range until kHighestTrackableNs is covered: 2^(8 + 26) > 1e10.
inline constexpr int kOctaves = 26;
inline constexpr std::size_t kBucketCount =
    static_cast<std::size_t>(kLinearLimitNs + kOctaves * kSubBucketHalfCount);  // 3584
// The relative width of the widest bucket (relative to its lowest value): the error bound.
inline constexpr double kRelativeResolution = 1.0 / static_cast<double>(kSubBucketHalfCount);

static_assert((kLinearLimitNs << kOctaves) > kHighestTrackableNs, "the buckets must reach 10 s");

// The bucket of a value in 0..kHighestTrackableNs (callers clamp first).
constexpr std::size_t bucket_index(std::int64_t value_ns) {
  if (value_ns < kLinearLimitNs) {
    return static_cast<std::size_t>(value_ns);
  }
  const auto value = static_cast<std::uint64_t>(value_ns);
  const int top_bit = std::bit_width(value) - 1;  // >= 8 here
  const int shift = top_bit - kSubBucketBits;     // sub-bucket width is 2^shift
  const auto sub = static_cast<std::int64_t>(value >> shift);  // 128..255
  return static_cast<std::size_t>(kLinearLimitNs + (top_bit - 8) * kSubBucketHalfCount +
                                  (sub - kSubBucketHalfCount));
}

// The smallest value that falls into bucket `index`.
constexpr std::int64_t bucket_lowest_ns(std::size_t index) {
  const auto i = static_cast<std::int64_t>(index);
  if (i < kLinearLimitNs) {
    return i;
  }
  const std::int64_t octave = (i - kLinearLimitNs) / kSubBucketHalfCount;  // top bit = 8 + octave
  const std::int64_t sub = kSubBucketHalfCount + (i - kLinearLimitNs) % kSubBucketHalfCount;
  return sub << (octave + 1);
}

// The largest value that falls into bucket `index`.
constexpr std::int64_t bucket_highest_ns(std::size_t index) {
  if (index + 1 >= kBucketCount) {
    return bucket_lowest_ns(index) + (bucket_lowest_ns(index) - bucket_lowest_ns(index - 1)) - 1;
  }
  return bucket_lowest_ns(index + 1) - 1;
}

// The nearest rank of `percentile` (0..100) among `count` samples: ceil(p/100 · count), at least 1.
// The product is shrunk by a few ulps first, so that a percentile such as 99.9 that is not exact
// in binary does not push an exact rank (99.9 % of 1000 = 999) one up.
std::uint64_t percentile_rank(double percentile, std::uint64_t count);

}  // namespace histogram_layout

class LatencySnapshot {
 public:
  LatencySnapshot() = default;

  void record(std::int64_t value_ns);
  // Adds every sample of `other` (e.g. the runs of several benches, or a run in parts).
  void merge(const LatencySnapshot& other);
  void reset();

  std::uint64_t count() const { return count_; }
  // The exact smallest / largest sample; 0 when empty.
  std::int64_t min_ns() const { return count_ == 0 ? 0 : min_ns_; }
  std::int64_t max_ns() const { return count_ == 0 ? 0 : max_ns_; }
  // Exact for samples up to 10 s (the sum is kept in full); 0 when empty. Negative samples count
  // as 0, saturated ones as 10 s (so that no run can overflow the sum).
  double mean_ns() const;
  // The value at or below which `percentile` % of the samples lie (nearest rank: the sample of rank
  // ceil(p/100 · count)), as the highest value of its bucket, clamped to max_ns(). The top rank
  // (percentile 100) and a rank among saturated samples answer max_ns(); percentile 0 is min_ns();
  // outside 0..100 it is clamped. 0 when empty.
  std::int64_t percentile_ns(double percentile) const;
  // Samples above kHighestTrackableNs (their percentiles are only known to be above 10 s).
  std::uint64_t saturated_count() const { return saturated_; }
  // Negative samples, recorded as 0.
  std::uint64_t negative_count() const { return negative_; }

  std::uint64_t bucket_count(std::size_t index) const { return counts_[index]; }

 private:
  friend class LatencyHistogram;

  std::array<std::uint64_t, histogram_layout::kBucketCount> counts_{};
  std::uint64_t count_ = 0;
  std::uint64_t sum_ns_ = 0;
  std::int64_t min_ns_ = 0;
  std::int64_t max_ns_ = 0;
  std::uint64_t saturated_ = 0;
  std::uint64_t negative_ = 0;
};

// "No locks" holds only if the counters are lock-free atomics, as they are on every 64-bit target.
static_assert(std::atomic<std::uint64_t>::is_always_lock_free && std::atomic<std::int64_t>::is_always_lock_free);

class LatencyHistogram {
 public:
  LatencyHistogram() = default;
  LatencyHistogram(const LatencyHistogram&) = delete;
  LatencyHistogram& operator=(const LatencyHistogram&) = delete;

  // --- The writer (the loop thread) only. None of these allocates, locks or waits.
  void record(std::int64_t value_ns) noexcept;
  void merge(const LatencySnapshot& other) noexcept;
  void reset() noexcept;

  // --- Any thread.
  // Copies a consistent state into `out` (every sample either fully in or not at all). Retries
  // while the writer is recording, at most `max_attempts` times; false if every attempt was torn
  // (`out` then holds garbage). A copy takes a few microseconds, so with one record per loop cycle
  // the first attempt almost always succeeds.
  bool read(LatencySnapshot& out, int max_attempts = kDefaultReadAttempts) const noexcept;
  // Cheap single values, read without the seqlock: each is a value the writer stored, but they may
  // belong to different moments.
  std::uint64_t count() const { return count_.load(std::memory_order_relaxed); }
  std::int64_t max_ns() const { return count() == 0 ? 0 : max_ns_.load(std::memory_order_relaxed); }
  std::int64_t min_ns() const { return count() == 0 ? 0 : min_ns_.load(std::memory_order_relaxed); }

  static constexpr int kDefaultReadAttempts = 64;

 private:
  // The seqlock: odd while the writer is between the two stores of a change.
  void begin_write() noexcept;
  void end_write() noexcept;

  // Only the writer stores; every access is atomic so that a reader that races with it reads
  // values (then discarded by the sequence check) rather than undefined behaviour. The writer's
  // updates are a relaxed load and store, not a read-modify-write: there is only one writer.
  std::atomic<std::uint64_t> sequence_{0};
  std::array<std::atomic<std::uint64_t>, histogram_layout::kBucketCount> counts_{};
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::uint64_t> sum_ns_{0};
  std::atomic<std::int64_t> min_ns_{0};
  std::atomic<std::int64_t> max_ns_{0};
  std::atomic<std::uint64_t> saturated_{0};
  std::atomic<std::uint64_t> negative_{0};
};

}  // namespace legbench::timing
