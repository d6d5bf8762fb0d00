// TelemetryQueue: see telemetry_queue.h.

#include "bench/telemetry/telemetry_queue.h"

namespace legbench::telemetry {

TelemetryQueue::TelemetryQueue(const TelemetryQueueOptions& options)
    : loop_(options.loop_capacity), status_(options.status_capacity) {}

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
