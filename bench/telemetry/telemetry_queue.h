#pragma once
// TelemetryQueue: where the bench leaves its telemetry for the DDS writer thread, without knowing
// that DDS exists. Two rings, both allocated when the queue is made:
//   - the loop ring (SpscRing<LoopSample>): the real-time loop is its only producer. try_push() is
//     lock-free, never blocks, never allocates; a full ring drops the new sample and counts it.
//   - the status ring (SpscRing<StatusSample>): any other thread posts into it through post(),
//     which serialises those producers with a mutex (they are not real-time; the mutex is never
//     held by the consumer, so the loop and the writer thread never wait on it).
// The writer thread (DdsPublisher) is the only consumer of both rings.
//
// Capacity: at 500 Hz with JointState, DriveStatus and Contact every tick the loop pushes 1500
// samples/s; 4096 slots bridge a writer thread that stalls for about 2.7 s.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <mutex>

#include <legbench/bench/telemetry/spsc_ring.h>
#include <legbench/bench/telemetry/telemetry_sample.h>

namespace legbench::telemetry {

struct TelemetryQueueOptions {
  std::size_t loop_capacity = 4096;   // power of two
  std::size_t status_capacity = 256;  // power of two
  // Lockstep only: how long try_push waits for a slot in a full loop ring before it drops the sample.
  // Virtual time can wait for the writer thread (and through it for a slow reader); real time must
  // not (zero, the default: never wait).
  std::chrono::nanoseconds loop_wait_for_space{0};
};

struct TelemetryQueueCounts {
  std::uint64_t loop_pushed = 0;
  std::uint64_t loop_overflows = 0;  // samples of the loop dropped because its ring was full
  std::uint64_t status_posted = 0;
  std::uint64_t status_overflows = 0;
};

class TelemetryQueue {
 public:
  explicit TelemetryQueue(const TelemetryQueueOptions& options = {});
  TelemetryQueue(const TelemetryQueue&) = delete;
  TelemetryQueue& operator=(const TelemetryQueue&) = delete;

  // The loop thread only. False when the sample was dropped (ring full, after loop_wait_for_space;
  // counted).
  bool try_push(const LoopSample& sample) noexcept {
    if (loop_wait_for_space_.count() > 0 && loop_.size() >= loop_.capacity()) wait_for_loop_space();
    return loop_.try_push(sample);
  }
  // Any thread except the loop's. False when the sample was dropped (ring full; counted).
  bool post(const StatusSample& sample);

  // The consumer (the writer thread) only.
  bool try_pop(LoopSample& out) noexcept { return loop_.try_pop(out); }
  bool try_pop(StatusSample& out) noexcept { return status_.try_pop(out); }
  bool empty() const noexcept { return loop_.size() == 0 && status_.size() == 0; }

  TelemetryQueueCounts counts() const noexcept;
  std::size_t loop_capacity() const noexcept { return loop_.capacity(); }
  std::size_t status_capacity() const noexcept { return status_.capacity(); }

 private:
  void wait_for_loop_space() noexcept;

  std::chrono::nanoseconds loop_wait_for_space_;
  SpscRing<LoopSample> loop_;
  std::mutex status_producers_;
  SpscRing<StatusSample> status_;
};

}  // namespace legbench::telemetry
