#pragma once
// The timing side of the heartbeat protocol (CiA 301 7.2.8.3.2.2), on virtual time: nothing here
// reads a clock or owns a timer; the caller passes `now` (any monotonic nanoseconds, e.g. the bench
// loop's time or lockstep virtual time).
//   - HeartbeatConsumer: the master watching one node, as object 1016h configures it. Monitoring
//     starts with the first heartbeat received, or earlier with watch_from(): from the moment the
//     producer was configured, so that a heartbeat that never comes is a timeout too (CiA 301 only
//     starts at the first heartbeat, which leaves a node silent from the start unwatched). A
//     heartbeat event (timeout) is reported once when no heartbeat arrived within the consumer time,
//     and the node counts as resumed with its next one.
//   - HeartbeatProducer: a node's heartbeat every producer time (object 1017h).
// Neither allocates.

#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string_view>

#include <legbench/drivers/canopen/nmt.h>

namespace legbench::canopen {

struct HeartbeatEvent {
  enum class Kind : std::uint8_t {
    state_changed,  // a heartbeat with a state other than the last one (or the first heartbeat)
    boot_up,        // the node (re)started: it needs configuring again; monitoring pauses until
                    // its next heartbeat, since its producer time is back at its default
    timeout,        // no heartbeat within the consumer time (the CiA 301 heartbeat event)
    resumed,        // the first heartbeat after a timeout
  };
  Kind kind;
  NodeId node;
  std::optional<NmtState> state;           // the state reported; for a timeout the last one known
  std::optional<NmtState> previous_state;  // before this heartbeat (state_changed, resumed)
  std::chrono::nanoseconds at{};
  friend bool operator==(const HeartbeatEvent&, const HeartbeatEvent&) = default;
};

std::string_view to_string(HeartbeatEvent::Kind kind);
std::ostream& operator<<(std::ostream& out, const HeartbeatEvent& event);

class HeartbeatConsumer {
 public:
  // consumer_time 0 disables monitoring (as in 1016h); negative times are taken as 0.
  HeartbeatConsumer(NodeId producer, std::chrono::nanoseconds consumer_time);

  // Any frame from the bus: heartbeats of the producer are taken in, everything else (other nodes,
  // other services, malformed error-control frames) is ignored and returns nothing.
  std::optional<HeartbeatEvent> feed(const CanFrame& frame, std::chrono::nanoseconds now);
  // The timeout event, once, as soon as `now` is later than the last heartbeat plus the consumer
  // time (a heartbeat exactly at the deadline is in time, whichever of feed/check comes first).
  std::optional<HeartbeatEvent> check(std::chrono::nanoseconds now);
  // Starts monitoring now as if a heartbeat had arrived at `now`: the next one is due within the
  // consumer time (call it when the producer has been configured, e.g. 1017h written). A boot-up
  // pauses monitoring again until the next heartbeat or the next watch_from.
  void watch_from(std::chrono::nanoseconds now);

  NodeId producer() const { return producer_; }
  std::chrono::nanoseconds consumer_time() const { return consumer_time_; }
  std::optional<NmtState> last_state() const { return last_state_; }
  bool monitoring() const { return last_heartbeat_.has_value() && consumer_time_.count() > 0; }
  bool timed_out() const { return timed_out_; }
  // The latest time a heartbeat may arrive at, while monitoring.
  std::optional<std::chrono::nanoseconds> deadline() const;

 private:
  NodeId producer_;
  std::chrono::nanoseconds consumer_time_;
  std::optional<std::chrono::nanoseconds> last_heartbeat_;  // armed: monitoring is on
  std::optional<NmtState> last_state_;
  bool timed_out_ = false;
};

class HeartbeatProducer {
 public:
  // period 0 disables the heartbeat (as in 1017h).
  HeartbeatProducer(NodeId node, std::chrono::nanoseconds period, NmtState state = NmtState::pre_operational);

  void set_state(NmtState state) { state_ = state; }
  NmtState state() const { return state_; }
  void set_period(std::chrono::nanoseconds period);

  // The heartbeat when one is due: on the first call, then every period. Late calls do not make
  // up for lost heartbeats; the schedule restarts from the late one.
  std::optional<CanFrame> due(std::chrono::nanoseconds now);
  std::optional<std::chrono::nanoseconds> next_due() const { return next_; }

 private:
  NodeId node_;
  std::chrono::nanoseconds period_;
  NmtState state_;
  std::optional<std::chrono::nanoseconds> next_;
};

}  // namespace legbench::canopen
