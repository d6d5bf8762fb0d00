#pragma once
// The Foxglove WebSocket protocol, v1 (subprotocol "foxglove.websocket.v1"), as far as a read-only
// server needs it: what the server says (serverInfo, advertise, status — JSON text frames; message
// data — binary frames) and what a client asks (subscribe, unsubscribe). Socket-free, so it is tested
// on its own; dashboard_server.cpp speaks it over Beast.
//
// Every legbench topic is one channel (id = Topic index + 1, topic "/legbench/JointState", ...),
// encoding "json" with the JSON Schema of sample_json.h, so Foxglove Studio and Lichtblick can plot
// every field. Message data: opcode 0x01, subscription id (uint32 LE), timestamp (uint64 LE, ns:
// the writer's source time, CLOCK_REALTIME), then the sample's JSON.
// Spec: github.com/foxglove/ws-protocol, docs/spec.md.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <legbench/bench/telemetry/dds_topics.h>

namespace legbench::dashboard::foxglove {

inline constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";
inline constexpr std::uint8_t kMessageDataOpcode = 0x01;

std::uint32_t channel_id(telemetry::Topic topic);
std::optional<telemetry::Topic> channel_topic(std::uint32_t channel_id);
std::string channel_topic_name(telemetry::Topic topic);  // "/legbench/JointState"

std::string server_info(std::string_view session_id);
std::string advertise_all();
// level 0 info, 1 warning, 2 error
std::string status(int level, std::string_view message);

// Binary message data for one subscription.
std::string message_data(std::uint32_t subscription_id, std::uint64_t timestamp_ns, std::string_view payload);

struct Subscribe {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> subscriptions;  // (subscription id, channel id)
};
struct Unsubscribe {
  std::vector<std::uint32_t> subscription_ids;
};
struct Unsupported {
  std::string op;  // a valid operation this server does not take (e.g. publishing: it is read-only)
};
struct Malformed {
  std::string reason;
};
using ClientMessage = std::variant<Subscribe, Unsubscribe, Unsupported, Malformed>;
ClientMessage parse_client_message(std::string_view text);

// The subscriptions of one client: which subscription ids want which channel.
class Subscriptions {
 public:
  // Returns the warnings to send back (unknown channel, duplicate id).
  std::vector<std::string> apply(const Subscribe& subscribe);
  void apply(const Unsubscribe& unsubscribe);
  // The subscription ids that want the topic.
  std::vector<std::uint32_t> of(telemetry::Topic topic) const;
  bool any() const { return !by_id_.empty(); }
  bool wants(telemetry::Topic topic) const;

 private:
  std::map<std::uint32_t, telemetry::Topic> by_id_;
};

}  // namespace legbench::dashboard::foxglove
