#include <legbench/bench/timing/latency_histogram.h>

#include <algorithm>
#include <cmath>
#include <thread>

namespace legbench::timing {

namespace histogram_layout {

std::uint64_t percentile_rank(double percentile, std::uint64_t count) {
  if (count == 0) {
    return 0;
  }
  const double p = std::clamp(percentile, 0.0, 100.0);
  constexpr double kShrink = 1.0 - 1e-12;  // a few ulps at the ranks a run can reach (< 1e12)
  const double exact = p / 100.0 * static_cast<double>(count) * kShrink;
  const auto rank = static_cast<std::uint64_t>(std::ceil(exact));
  return std::clamp<std::uint64_t>(rank, 1, count);
}

}  // namespace histogram_layout

namespace {

using histogram_layout::kHighestTrackableNs;

// What a sample counts as: negatives become 0, and the bucket and the sum see at most 10 s.
struct ClampedSample {
  std::int64_t value_ns;    // >= 0, what min and max see
  std::int64_t tracked_ns;  // 0..kHighestTrackableNs, what the bucket and the sum see
  bool negative;
  bool saturated;
};

ClampedSample clamp_sample(std::int64_t value_ns) {
  ClampedSample s{};
  s.negative = value_ns < 0;
  s.value_ns = s.negative ? 0 : value_ns;
  s.saturated = s.value_ns > kHighestTrackableNs;
  s.tracked_ns = s.saturated ? kHighestTrackableNs : s.value_ns;
  return s;
}

}  // namespace

// ------------------------------------------------------------------------------------------------
// LatencySnapshot

void LatencySnapshot::record(std::int64_t value_ns) {
  const ClampedSample s = clamp_sample(value_ns);
  ++counts_[histogram_layout::bucket_index(s.tracked_ns)];
  min_ns_ = count_ == 0 ? s.value_ns : std::min(min_ns_, s.value_ns);
  max_ns_ = count_ == 0 ? s.value_ns : std::max(max_ns_, s.value_ns);
  ++count_;
  sum_ns_ += static_cast<std::uint64_t>(s.tracked_ns);
  saturated_ += s.saturated ? 1 : 0;
  negative_ += s.negative ? 1 : 0;
}

void LatencySnapshot::merge(const LatencySnapshot& other) {
  if (other.count_ == 0) {
    return;
  }
  for (std::size_t i = 0; i < counts_.size(); ++i) {
    counts_[i] += other.counts_[i];
  }
  min_ns_ = count_ == 0 ? other.min_ns_ : std::min(min_ns_, other.min_ns_);
  max_ns_ = count_ == 0 ? other.max_ns_ : std::max(max_ns_, other.max_ns_);
  count_ += other.count_;
  sum_ns_ += other.sum_ns_;
  saturated_ += other.saturated_;
  negative_ += other.negative_;
}

void LatencySnapshot::reset() { *this = LatencySnapshot{}; }

double LatencySnapshot::mean_ns() const {
  return count_ == 0 ? 0.0 : static_cast<double>(sum_ns_) / static_cast<double>(count_);
}

std::int64_t LatencySnapshot::percentile_ns(double percentile) const {
  if (count_ == 0) {
    return 0;
  }
  if (percentile <= 0.0) {
    return min_ns_;
  }
  const std::uint64_t rank = histogram_layout::percentile_rank(percentile, count_);
  if (rank == count_) {
    return max_ns_;  // the top rank is the max, known exactly (also when it is beyond 10 s)
  }
  const std::size_t saturation_bucket = histogram_layout::bucket_index(kHighestTrackableNs);
  std::uint64_t below_and_in = 0;
  for (std::size_t i = 0; i < counts_.size(); ++i) {
    below_and_in += counts_[i];
    if (below_and_in >= rank) {
      // Saturated samples are only known to be beyond 10 s: the max is the one bound never below.
      if (i == saturation_bucket && saturated_ > 0) {
        return max_ns_;
      }
      // The bucket's top, but never above what was seen: the highest bucket is also where the max is.
      return std::min(histogram_layout::bucket_highest_ns(i), max_ns_);
    }
  }
  return max_ns_;  // unreachable while count_ equals the sum of the buckets
}

// ------------------------------------------------------------------------------------------------
// LatencyHistogram

namespace {

constexpr auto kRelaxed = std::memory_order_relaxed;

// The single writer's increment: a load and a store, no locked read-modify-write.
template <typename T>
void add_relaxed(std::atomic<T>& counter, T amount) {
  counter.store(counter.load(kRelaxed) + amount, kRelaxed);
}

}  // namespace

// Boehm's seqlock for C++ ("Can seqlocks get along with programming language memory models?",
// 2012): the odd sequence is published before the data stores by a release fence, the even one
// after them by a release store; the reader pairs them with an acquire load and an acquire fence.
void LatencyHistogram::begin_write() noexcept {
  sequence_.store(sequence_.load(kRelaxed) + 1, kRelaxed);
  std::atomic_thread_fence(std::memory_order_release);
}

void LatencyHistogram::end_write() noexcept {
  sequence_.store(sequence_.load(kRelaxed) + 1, std::memory_order_release);
}

void LatencyHistogram::record(std::int64_t value_ns) noexcept {
  const ClampedSample s = clamp_sample(value_ns);
  const std::uint64_t count = count_.load(kRelaxed);
  begin_write();
  add_relaxed<std::uint64_t>(counts_[histogram_layout::bucket_index(s.tracked_ns)], 1);
  if (count == 0 || s.value_ns < min_ns_.load(kRelaxed)) {
    min_ns_.store(s.value_ns, kRelaxed);
  }
  if (count == 0 || s.value_ns > max_ns_.load(kRelaxed)) {
    max_ns_.store(s.value_ns, kRelaxed);
  }
  add_relaxed<std::uint64_t>(sum_ns_, static_cast<std::uint64_t>(s.tracked_ns));
  if (s.saturated) {
    add_relaxed<std::uint64_t>(saturated_, 1);
  }
  if (s.negative) {
    add_relaxed<std::uint64_t>(negative_, 1);
  }
  count_.store(count + 1, kRelaxed);
  end_write();
}

void LatencyHistogram::merge(const LatencySnapshot& other) noexcept {
  if (other.count_ == 0) {
    return;
  }
  const std::uint64_t count = count_.load(kRelaxed);
  begin_write();
  for (std::size_t i = 0; i < counts_.size(); ++i) {
    if (other.counts_[i] != 0) {
      add_relaxed(counts_[i], other.counts_[i]);
    }
  }
  if (count == 0 || other.min_ns_ < min_ns_.load(kRelaxed)) {
    min_ns_.store(other.min_ns_, kRelaxed);
  }
  if (count == 0 || other.max_ns_ > max_ns_.load(kRelaxed)) {
    max_ns_.store(other.max_ns_, kRelaxed);
  }
  add_relaxed(sum_ns_, other.sum_ns_);
  add_relaxed(saturated_, other.saturated_);
  add_relaxed(negative_, other.negative_);
  count_.store(count + other.count_, kRelaxed);
  end_write();
}

void LatencyHistogram::reset() noexcept {
  begin_write();
  for (auto& bucket : counts_) {
    bucket.store(0, kRelaxed);
  }
  count_.store(0, kRelaxed);
  sum_ns_.store(0, kRelaxed);
  min_ns_.store(0, kRelaxed);
  max_ns_.store(0, kRelaxed);
  saturated_.store(0, kRelaxed);
  negative_.store(0, kRelaxed);
  end_write();
}

bool LatencyHistogram::read(LatencySnapshot& out, int max_attempts) const noexcept {
  for (int attempt = 0; attempt < max_attempts; ++attempt) {
    const std::uint64_t before = sequence_.load(std::memory_order_acquire);
    if ((before & 1U) != 0) {
      // The writer is between its stores. Give it the CPU rather than spend the attempts within
      // the few nanoseconds of one record (the reader is a slow thread; yielding costs it nothing).
      std::this_thread::yield();
      continue;
    }
    for (std::size_t i = 0; i < counts_.size(); ++i) {
      out.counts_[i] = counts_[i].load(kRelaxed);
    }
    out.count_ = count_.load(kRelaxed);
    out.sum_ns_ = sum_ns_.load(kRelaxed);
    out.min_ns_ = min_ns_.load(kRelaxed);
    out.max_ns_ = max_ns_.load(kRelaxed);
    out.saturated_ = saturated_.load(kRelaxed);
    out.negative_ = negative_.load(kRelaxed);
    std::atomic_thread_fence(std::memory_order_acquire);
    if (sequence_.load(kRelaxed) == before) {
      return true;
    }
    std::this_thread::yield();
  }
  return false;
}

}  // namespace legbench::timing
