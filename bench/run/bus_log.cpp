#include <legbench/bench/run/bus_log.h>

#include <poll.h>

#include <array>
#include <chrono>
#include <cstring>
#include <span>
#include <stdexcept>

#include <legbench/drivers/can/candump_log.h>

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

BusLog::BusLog(std::unique_ptr<can::Bus> bus, const std::filesystem::path& path, std::string interface,
               RecordingHealth* health)
    : bus_(std::move(bus)), path_(path), interface_(std::move(interface)), health_(health), file_(path) {
  batch_.reserve(64 * (can::kCandumpLineCapacity + 1));
  thread_ = std::thread([this] { run(); });
}

BusLog::~BusLog() { stop(); }

std::string BusLog::failure() const {
  if (failed_.load(std::memory_order_acquire)) return failure_;
  return write_failed_.load(std::memory_order_acquire) ? write_failure_ : std::string();
}

bool BusLog::drain() {
  std::array<char, can::kCandumpLineCapacity + 1> line{};
  can::CanFrame frame;
  bool any = false;
  std::uint64_t batch_frames = 0;
  batch_.clear();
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
    any = true;
    if (file_.failed()) {
      lost_.fetch_add(1, std::memory_order_relaxed);  // still read, so the count is what the bus carried
      continue;
    }
    batch_.append(line.data(), size + 1);
    ++batch_frames;
  }
  if (batch_frames == 0) return any;
  if (file_.append(batch_)) {
    frames_.fetch_add(batch_frames, std::memory_order_relaxed);
  } else {
    lost_.fetch_add(batch_frames, std::memory_order_relaxed);
    reported_at_failure_ = batch_frames;
    write_failure_ = "writing " + path_.string() + " failed: " + file_.error_text();
    write_failed_.store(true, std::memory_order_release);
    if (health_ != nullptr) health_->report("bus.log", batch_frames, "frames", file_.error_text());
  }
  return any;
}

void BusLog::run() {
  int quiet = 0;
  while (!failed_.load(std::memory_order_acquire)) {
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
  const bool failed_before = file_.failed();
  if (!file_.finish() && !failed_before) {
    write_failure_ = "writing " + path_.string() + " failed: " + file_.error_text();
    write_failed_.store(true, std::memory_order_release);
    if (health_ != nullptr) health_->report("bus.log", 0, "frames", file_.error_text());
  }
  // The frames after the first failure, which the thread counted but did not report one by one.
  if (health_ != nullptr && failed_before) {
    const std::uint64_t reported = reported_at_failure_;
    if (lost_.load() > reported) health_->report("bus.log", lost_.load() - reported, "frames", "");
  }
  bus_.reset();
}

}  // namespace legbench::bench
