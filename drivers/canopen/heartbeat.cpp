#include <legbench/drivers/canopen/heartbeat.h>

#include <algorithm>
#include <ostream>

namespace legbench::canopen {

using std::chrono::nanoseconds;

std::string_view to_string(HeartbeatEvent::Kind kind) {
  switch (kind) {
    case HeartbeatEvent::Kind::state_changed: return "state changed";
    case HeartbeatEvent::Kind::boot_up: return "boot-up";
    case HeartbeatEvent::Kind::timeout: return "heartbeat timeout";
    case HeartbeatEvent::Kind::resumed: return "heartbeat resumed";
  }
  return "unknown heartbeat event";
}

std::ostream& operator<<(std::ostream& out, const HeartbeatEvent& event) {
  out << "node " << unsigned{event.node.value()} << ": " << to_string(event.kind);
  if (event.state) out << " (" << to_string(*event.state) << ")";
  return out << " at " << event.at.count() << " ns";
}

// ---- consumer --------------------------------------------------------------------------------

HeartbeatConsumer::HeartbeatConsumer(NodeId producer, nanoseconds consumer_time)
    : producer_(producer), consumer_time_(std::max(consumer_time, nanoseconds{0})) {}

std::optional<nanoseconds> HeartbeatConsumer::deadline() const {
  if (!monitoring()) return std::nullopt;
  return *last_heartbeat_ + consumer_time_;
}

std::optional<HeartbeatEvent> HeartbeatConsumer::feed(const CanFrame& frame, nanoseconds now) {
  const auto heartbeat = decode_heartbeat(frame);
  if (!heartbeat || heartbeat->node != producer_) return std::nullopt;
  const std::optional<NmtState> previous = last_state_;
  last_state_ = heartbeat->state;

  if (heartbeat->is_boot_up()) {
    // CiA 301 7.2.8.3.2.3: the node has just (re)initialised. Its heartbeat producer time may be
    // back at its default, so watching it with the old deadline would raise false timeouts.
    last_heartbeat_.reset();
    timed_out_ = false;
    return HeartbeatEvent{HeartbeatEvent::Kind::boot_up, producer_, heartbeat->state, previous, now};
  }

  last_heartbeat_ = now;
  if (timed_out_) {
    timed_out_ = false;
    return HeartbeatEvent{HeartbeatEvent::Kind::resumed, producer_, heartbeat->state, previous, now};
  }
  if (previous != heartbeat->state) {
    return HeartbeatEvent{HeartbeatEvent::Kind::state_changed, producer_, heartbeat->state, previous, now};
  }
  return std::nullopt;
}

std::optional<HeartbeatEvent> HeartbeatConsumer::check(nanoseconds now) {
  const std::optional<nanoseconds> limit = deadline();
  if (!limit || timed_out_ || now <= *limit) return std::nullopt;
  timed_out_ = true;
  return HeartbeatEvent{HeartbeatEvent::Kind::timeout, producer_, last_state_, std::nullopt, now};
}

void HeartbeatConsumer::watch_from(nanoseconds now) {
  last_heartbeat_ = now;
  timed_out_ = false;
}

// ---- producer --------------------------------------------------------------------------------

HeartbeatProducer::HeartbeatProducer(NodeId node, nanoseconds period, NmtState state)
    : node_(node), period_(std::max(period, nanoseconds{0})), state_(state) {}

void HeartbeatProducer::set_period(nanoseconds period) {
  period_ = std::max(period, nanoseconds{0});
  next_.reset();  // the new period starts with a heartbeat
}

std::optional<CanFrame> HeartbeatProducer::due(nanoseconds now) {
  if (period_.count() == 0) return std::nullopt;
  if (next_ && now < *next_) return std::nullopt;
  // On schedule: the next one a period after this one was due (no drift). Late by a period or
  // more: start again from now.
  next_ = (next_ && now - *next_ < period_) ? *next_ + period_ : now + period_;
  return encode_heartbeat(node_, state_);
}

}  // namespace legbench::canopen
