#include <legbench/drivers/can/hub_stats.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <stdexcept>

namespace legbench::can {

namespace {

double seconds(std::chrono::nanoseconds duration) { return std::chrono::duration<double>(duration).count(); }

std::uint64_t to_number(std::string_view key, std::string_view value) {
  std::uint64_t number = 0;
  const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), number);
  if (error != std::errc{} || end != value.data() + value.size()) {
    throw std::invalid_argument("hub stats: " + std::string(key) + "='" + std::string(value) + "' is not a count");
  }
  return number;
}

}  // namespace

double HubStats::load() const {
  return elapsed.count() > 0 ? static_cast<double>(busy.count()) / static_cast<double>(elapsed.count()) : 0.0;
}

double HubStats::bits_per_second() const {
  return elapsed.count() > 0 ? static_cast<double>(bits) / seconds(elapsed) : 0.0;
}

std::string format_hub_stats(const HubStats& stats) {
  char text[512];
  std::snprintf(text, sizeof text,
                "frames=%llu bits=%llu busy_ns=%lld elapsed_ns=%lld load=%.6f bits_per_s=%.1f error_frames=%llu "
                "dropped_rule=%llu corrupted=%llu dropped_bus_off=%llu dropped_slow=%llu rejected=%llu "
                "clients=%llu pending=%llu bus_off=%d paused=%d",
                static_cast<unsigned long long>(stats.frames), static_cast<unsigned long long>(stats.bits),
                static_cast<long long>(stats.busy.count()), static_cast<long long>(stats.elapsed.count()),
                stats.load(), stats.bits_per_second(), static_cast<unsigned long long>(stats.error_frames),
                static_cast<unsigned long long>(stats.dropped_by_rule),
                static_cast<unsigned long long>(stats.corrupted),
                static_cast<unsigned long long>(stats.dropped_bus_off),
                static_cast<unsigned long long>(stats.dropped_slow_receiver),
                static_cast<unsigned long long>(stats.rejected), static_cast<unsigned long long>(stats.clients),
                static_cast<unsigned long long>(stats.pending), stats.bus_off ? 1 : 0, stats.paused ? 1 : 0);
  return text;
}

HubStats parse_hub_stats(std::string_view text) {
  if (text.starts_with("ok ")) text.remove_prefix(3);
  HubStats stats;
  std::size_t pos = 0;
  while (pos < text.size()) {
    while (pos < text.size() && text[pos] == ' ') ++pos;
    const std::size_t end = std::min(text.find(' ', pos), text.size());
    const std::string_view pair = text.substr(pos, end - pos);
    pos = end;
    const std::size_t equals = pair.find('=');
    if (pair.empty() || equals == std::string_view::npos) continue;
    const std::string_view key = pair.substr(0, equals);
    const std::string_view value = pair.substr(equals + 1);
    if (key == "frames") stats.frames = to_number(key, value);
    else if (key == "bits") stats.bits = to_number(key, value);
    else if (key == "busy_ns") stats.busy = std::chrono::nanoseconds(to_number(key, value));
    else if (key == "elapsed_ns") stats.elapsed = std::chrono::nanoseconds(to_number(key, value));
    else if (key == "error_frames") stats.error_frames = to_number(key, value);
    else if (key == "dropped_rule") stats.dropped_by_rule = to_number(key, value);
    else if (key == "corrupted") stats.corrupted = to_number(key, value);
    else if (key == "dropped_bus_off") stats.dropped_bus_off = to_number(key, value);
    else if (key == "dropped_slow") stats.dropped_slow_receiver = to_number(key, value);
    else if (key == "rejected") stats.rejected = to_number(key, value);
    else if (key == "clients") stats.clients = to_number(key, value);
    else if (key == "pending") stats.pending = to_number(key, value);
    else if (key == "bus_off") stats.bus_off = to_number(key, value) != 0;
    else if (key == "paused") stats.paused = to_number(key, value) != 0;
    // load and bits_per_s are derived; anything else is from a newer hub.
  }
  return stats;
}

}  // namespace legbench::can
