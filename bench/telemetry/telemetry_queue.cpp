// TelemetryQueue: see telemetry_queue.h.

#include <legbench/bench/telemetry/telemetry_queue.h>

#include <thread>

namespace legbench::telemetry {

TelemetryQueue::TelemetryQueue(const TelemetryQueueOptions& options)
    : loop_wait_for_space_(options.loop_wait_for_space), loop_(options.loop_capacity), status_(options.status_capacity) {}

void TelemetryQueue::wait_for_loop_space() noexcept {
  const auto deadline = std::chrono::steady_clock::now() + loop_wait_for_space_;
  while (loop_.size() >= loop_.capacity() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
}

bool TelemetryQueue::post(const StatusSample& sample) {
  const std::lock_guard lock(status_producers_);  // several posting threads make one producer
  return status_.try_push(sample);
}

TelemetryQueueCounts TelemetryQueue::counts() const noexcept {
  TelemetryQueueCounts counts;
  counts.loop_pushed = loop_.pushed_count();
  counts.loop_overflows = loop_.overflow_count();
  counts.status_posted = status_.pushed_count();
  counts.status_overflows = status_.overflow_count();
  return counts;
}

}  // namespace legbench::telemetry
