// The Foxglove WebSocket protocol: see foxglove_protocol.h.

#include <legbench/bench/dashboard/foxglove_protocol.h>

#include <nlohmann/json.hpp>

#include <legbench/bench/dashboard/sample_json.h>

namespace legbench::dashboard::foxglove {

using nlohmann::json;
using telemetry::Topic;

std::uint32_t channel_id(Topic topic) { return static_cast<std::uint32_t>(telemetry::topic_index(topic)) + 1; }

std::optional<Topic> channel_topic(std::uint32_t id) {
  if (id == 0 || id > telemetry::kTopicCount) return std::nullopt;
  return static_cast<Topic>(id - 1);
}

std::string channel_topic_name(Topic topic) {
  std::string name("/");  // appended, not "/" + ...: GCC 12 warns falsely (-Wrestrict) on that form
  name += telemetry::topic_name(topic);
  return name;
}

std::string server_info(std::string_view session_id) {
  return json{{"op", "serverInfo"},
              {"name", "legbench dashboard " LEGBENCH_VERSION},
              {"capabilities", json::array()},
              {"supportedEncodings", json::array()},
              {"metadata", {{"read_only", "true"}}},
              {"sessionId", session_id}}
      .dump();
}

std::string advertise_all() {
  json channels = json::array();
  for (std::size_t i = 0; i < telemetry::kTopicCount; ++i) {
    const Topic topic = static_cast<Topic>(i);
    channels.push_back({{"id", channel_id(topic)},
                        {"topic", channel_topic_name(topic)},
                        {"encoding", "json"},
                        {"schemaName", schema_name(topic)},
                        {"schema", json_schema(topic).dump()},
                        {"schemaEncoding", "jsonschema"}});
  }
  return json{{"op", "advertise"}, {"channels", std::move(channels)}}.dump();
}

std::string status(int level, std::string_view message) {
  return json{{"op", "status"}, {"level", level}, {"message", message}}.dump();
}

std::string message_data(std::uint32_t subscription_id, std::uint64_t timestamp_ns, std::string_view payload) {
  std::string frame;
  frame.reserve(1 + 4 + 8 + payload.size());
  frame.push_back(static_cast<char>(kMessageDataOpcode));
  for (int i = 0; i < 4; ++i) frame.push_back(static_cast<char>((subscription_id >> (8 * i)) & 0xFF));
  for (int i = 0; i < 8; ++i) frame.push_back(static_cast<char>((timestamp_ns >> (8 * i)) & 0xFF));
  frame.append(payload);
  return frame;
}

ClientMessage parse_client_message(std::string_view text) {
  const json message = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (message.is_discarded() || !message.is_object()) return Malformed{"not a JSON object"};
  const auto op = message.find("op");
  if (op == message.end() || !op->is_string()) return Malformed{"no \"op\""};
  try {
    if (*op == "subscribe") {
      Subscribe out;
      for (const json& s : message.at("subscriptions")) {
        out.subscriptions.emplace_back(s.at("id").get<std::uint32_t>(), s.at("channelId").get<std::uint32_t>());
      }
      return out;
    }
    if (*op == "unsubscribe") {
      return Unsubscribe{message.at("subscriptionIds").get<std::vector<std::uint32_t>>()};
    }
  } catch (const json::exception& error) {
    return Malformed{std::string(op->get<std::string>()) + ": " + error.what()};
  }
  return Unsupported{op->get<std::string>()};
}

std::vector<std::string> Subscriptions::apply(const Subscribe& subscribe) {
  std::vector<std::string> warnings;
  for (const auto& [id, channel] : subscribe.subscriptions) {
    const std::optional<Topic> topic = channel_topic(channel);
    if (!topic) {
      warnings.push_back("no channel " + std::to_string(channel));
      continue;
    }
    if (!by_id_.emplace(id, *topic).second) warnings.push_back("subscription id " + std::to_string(id) + " is taken");
  }
  return warnings;
}

void Subscriptions::apply(const Unsubscribe& unsubscribe) {
  for (const std::uint32_t id : unsubscribe.subscription_ids) by_id_.erase(id);
}

std::vector<std::uint32_t> Subscriptions::of(Topic topic) const {
  std::vector<std::uint32_t> ids;
  for (const auto& [id, t] : by_id_) {
    if (t == topic) ids.push_back(id);
  }
  return ids;
}

bool Subscriptions::wants(Topic topic) const {
  for (const auto& [id, t] : by_id_) {
    if (t == topic) return true;
  }
  return false;
}

}  // namespace legbench::dashboard::foxglove
