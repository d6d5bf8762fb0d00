#pragma once
// SpscRing: the lock-free hand-off from the real-time loop (one producer) to the telemetry writer
// thread (one consumer). Storage is allocated once, in the constructor; try_push and try_pop never
// allocate, never block and never take a lock, so the loop pays a few loads and one store per sample
// whatever the DDS side is doing.
//
// When the ring is full, try_push drops the NEW sample and counts it (overflow_count()): the loop
// must not wait, and keeping the older samples keeps a recorded stream gap-free up to the gap.
// Normal runs must show 0 overflows; a non-zero count is a finding, reported in the run's stats.
//
// Indices are 64-bit counters that only grow (slot = index & mask, capacity a power of two), so
// full and empty are told apart without a spare slot and they never wrap in practice. Each side
// keeps a cached copy of the other side's index and reads the shared one (acquire) only when the
// cached copy says full / empty, which keeps the indices' cache lines from bouncing on every call.
// Producer fields, consumer fields and the shared indices sit on separate cache lines.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace legbench::telemetry {

// One destructive-interference size for x86-64 and most ARM cores. (Not
// std::hardware_destructive_interference_size: GCC warns that its value may differ between
// compilations, which would change this class's layout across translation units.)
inline constexpr std::size_t kCacheLineBytes = 64;

template <typename T>
class SpscRing {
  static_assert(std::is_nothrow_copy_assignable_v<T> && std::is_nothrow_default_constructible_v<T>,
                "samples are copied into preallocated slots; copying must not throw");

 public:
  // `capacity`: a power of two, at least 2. Throws std::invalid_argument otherwise.
  explicit SpscRing(std::size_t capacity) : mask_(capacity - 1) {
    if (capacity < 2 || (capacity & (capacity - 1)) != 0) {
      throw std::invalid_argument("SpscRing capacity must be a power of two >= 2, not " + std::to_string(capacity));
    }
    slots_ = std::make_unique<T[]>(capacity);
  }
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  std::size_t capacity() const noexcept { return mask_ + 1; }

  // Producer thread only. False (and the sample dropped and counted) when the ring is full.
  bool try_push(const T& value) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - producer_cached_tail_ > mask_) {
      producer_cached_tail_ = tail_.load(std::memory_order_acquire);  // the consumer's pops
      if (head - producer_cached_tail_ > mask_) {
        overflows_.store(overflows_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
        return false;
      }
    }
    slots_[head & mask_] = value;
    head_.store(head + 1, std::memory_order_release);  // publishes the slot to the consumer
    return true;
  }

  // Consumer thread only. False when the ring is empty.
  bool try_pop(T& out) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == consumer_cached_head_) {
      consumer_cached_head_ = head_.load(std::memory_order_acquire);  // the producer's slot writes
      if (tail == consumer_cached_head_) return false;
    }
    out = slots_[tail & mask_];
    tail_.store(tail + 1, std::memory_order_release);  // gives the slot back to the producer
    return true;
  }

  // Any thread; exact when both sides are quiet, a snapshot otherwise.
  std::uint64_t pushed_count() const noexcept { return head_.load(std::memory_order_acquire); }
  std::uint64_t popped_count() const noexcept { return tail_.load(std::memory_order_acquire); }
  std::uint64_t overflow_count() const noexcept { return overflows_.load(std::memory_order_relaxed); }
  std::size_t size() const noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_acquire);
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    return static_cast<std::size_t>(head - tail);
  }

 private:
  // Read by both sides, written by none after construction.
  std::unique_ptr<T[]> slots_;
  const std::uint64_t mask_;
  // Written by the producer.
  alignas(kCacheLineBytes) std::atomic<std::uint64_t> head_{0};  // next index to write
  std::atomic<std::uint64_t> overflows_{0};
  std::uint64_t producer_cached_tail_ = 0;
  // Written by the consumer.
  alignas(kCacheLineBytes) std::atomic<std::uint64_t> tail_{0};  // next index to read
  std::uint64_t consumer_cached_head_ = 0;
  // (The class is aligned to a cache line, so its size is a multiple of one: whatever follows it
  // in memory starts on a line of its own.)
};

}  // namespace legbench::telemetry
