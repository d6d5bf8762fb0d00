#pragma once
// Helpers shared by the virtual hub tests: unique socket paths, receiving with a generous upper
// bound (a test that fails waits at most that long; nothing asserts how fast anything is).

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <optional>
#include <string>
#include <thread>

#include <legbench/drivers/can/bus.h>

namespace legbench::can::testing {

inline constexpr std::chrono::seconds kPatience{20};

inline std::string unique_socket_path(const std::string& tag) {
  static std::atomic<int> counter{0};
  return "/tmp/lb-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".sock";
}

// The next frame, or nothing if none came within the patience bound (or the bus failed).
inline std::optional<CanFrame> next_frame(Bus& bus, std::chrono::nanoseconds limit = kPatience) {
  CanFrame frame;
  if (!bus.receive(frame, limit).ok()) return std::nullopt;
  return frame;
}

// The next data (or remote) frame, skipping error frames.
inline std::optional<CanFrame> next_data_frame(Bus& bus) {
  for (;;) {
    auto frame = next_frame(bus);
    if (!frame || !frame->is_error()) return frame;
  }
}

// Polls `condition` until it holds or the patience bound passes.
template <typename Condition>
bool eventually(Condition condition) {
  const auto deadline = std::chrono::steady_clock::now() + kPatience;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

// Sends, waiting out back-pressure (would_block) within the patience bound.
inline SendResult send_patiently(Bus& bus, const CanFrame& frame) {
  const auto deadline = std::chrono::steady_clock::now() + kPatience;
  for (;;) {
    const SendResult result = bus.send(frame);
    if (result.status != SendStatus::would_block || std::chrono::steady_clock::now() > deadline) return result;
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
}

}  // namespace legbench::can::testing
