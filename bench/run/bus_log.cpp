#include "bench/run/bus_log.h"

#include <poll.h>

#include <array>
#include <chrono>
#include <cstring>
#include <span>
#include <stdexcept>

#include "drivers/can/candump_log.h"

namespace legbench::bench {

namespace {

constexpr std::string_view kSocketCanPrefix = "socketcan:";
constexpr int kPollTimeout_ms = 20;
// stop(): the daemon's last frames (the disable commands, the drives' answers) may still be on their
// way through the hub; the log ends once the bus has been quiet this long.
constexpr int kQuietPolls = 3;

}  // namespace

std::string log_interface_name(const std::string& bus_url) {
  if (bus_url.starts_with(kSocketCanPrefix)) return bus_url.substr(kSocketCanPrefix.size(), can::kMaxInterfaceNameLength);
  return "vcan0";
}

BusLog::BusLog(std::unique_ptr<can::Bus> bus, const std::filesystem::path& path, std::string interface)
    : bus_(std::move(bus)), path_(path), interface_(std::move(interface)) {
  file_ = std::fopen(path_.c_str(), "w");
  if (file_ == nullptr) throw std::runtime_error(path_.string() + ": cannot write the bus log: " + std::strerror(errno));
  thread_ = std::thread([this] { run(); });
}

BusLog::~BusLog() { stop(); }

std::string BusLog::failure() const { return failed_.load(std::memory_order_acquire) ? failure_ : std::string(); }

bool BusLog::drain() {
  std::array<char, can::kCandumpLineCapacity + 1> line{};
  can::CanFrame frame;
  bool any = false;
  for (;;) {
    const can::ReceiveResult result = bus_->receive(frame, std::chrono::nanoseconds::zero());
    if (result.status == can::ReceiveStatus::timed_out) break;
    if (!result.ok()) {
      failure_ = result.status == can::ReceiveStatus::link_down ? "the bus went away" : "receiving failed";
      failed_.store(true, std::memory_order_release);
      break;
    }
    const std::size_t size = can::format_candump_line(
        frame, interface_, std::span<char, can::kCandumpLineCapacity>(line.data(), can::kCandumpLineCapacity));
    line[size] = '\n';
    if (std::fwrite(line.data(), 1, size + 1, file_) != size + 1) {
      failure_ = "writing " + path_.string() + " failed";
      failed_.store(true, std::memory_order_release);
      break;
    }
    frames_.fetch_add(1, std::memory_order_relaxed);
    any = true;
  }
  if (any) std::fflush(file_);
  return any;
}

void BusLog::run() {
  int quiet = 0;
  while (!failed_.load(std::memory_order_relaxed)) {
    pollfd fd{bus_->poll_fd(), POLLIN, 0};
    (void)::poll(&fd, 1, kPollTimeout_ms);
    const bool read = drain();
    if (!stopping_.load(std::memory_order_acquire)) continue;
    quiet = read ? 0 : quiet + 1;
    if (quiet >= kQuietPolls) break;
  }
}

void BusLog::stop() {
  if (!thread_.joinable()) return;
  stopping_.store(true, std::memory_order_release);
  thread_.join();
  std::fclose(file_);
  file_ = nullptr;
  bus_.reset();
}

}  // namespace legbench::bench
