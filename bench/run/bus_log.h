#pragma once
// BusLog: the candump log of a run's bus (bus.log in the run folder), as `candump -L` would write it
// on the same bus: "(seconds.micros) IFACE ID#DATA", one line per frame, error frames included. It
// listens on a connection of its own (a second SocketCAN socket sees every frame the daemon's socket
// sends, as the kernel loops them back to other sockets; a second client of the virtual hub gets the
// same fan-out as any other), so the loop knows nothing of it. Its thread writes every batch it reads
// at once (AppendFile, one write(2) per batch), so that a run that ends badly keeps its log up to the
// end. A write that fails is reported to the run's RecordingHealth; the log keeps its whole lines,
// takes no more, and counts the frames it could not record (frames_lost()).

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include <legbench/bench/run/append_file.h>
#include <legbench/bench/run/recording_health.h>
#include <legbench/drivers/can/bus.h>

namespace legbench::bench {

class BusLog {
 public:
  // Starts recording `bus` into `path` (truncated) under the interface name `interface` (1-15
  // characters, e.g. can0). std::runtime_error naming the file when it cannot be opened. Write
  // failures go to `health` when given.
  BusLog(std::unique_ptr<can::Bus> bus, const std::filesystem::path& path, std::string interface,
         RecordingHealth* health = nullptr);
  ~BusLog();  // stop()
  BusLog(const BusLog&) = delete;
  BusLog& operator=(const BusLog&) = delete;

  // Takes what the bus still holds (until it has been quiet for a moment), closes the file. Idempotent.
  void stop();

  std::uint64_t frames() const { return frames_.load(std::memory_order_relaxed); }
  // Frames the bus carried that are not in the file (its writes failed).
  std::uint64_t frames_lost() const { return lost_.load(std::memory_order_relaxed); }
  const std::filesystem::path& path() const { return path_; }
  // Empty, or why the log ended early (the bus went away) or is incomplete (a write failed).
  std::string failure() const;

 private:
  void run();
  bool drain();  // true when it read anything

  std::unique_ptr<can::Bus> bus_;
  std::filesystem::path path_;
  std::string interface_;
  RecordingHealth* health_;
  AppendFile file_;
  std::string batch_;
  std::atomic<std::uint64_t> lost_{0};
  std::atomic<bool> stopping_{false};
  std::atomic<std::uint64_t> frames_{0};
  std::atomic<bool> failed_{false};
  std::string failure_;  // written by the thread before failed_ is set
  std::atomic<bool> write_failed_{false};
  std::string write_failure_;  // written by the thread before write_failed_ is set
  std::uint64_t reported_at_failure_ = 0;  // frames reported with the failure (the thread's; read after the join)
  std::thread thread_;
};

// The interface name of a bus URL's log: the SocketCAN interface, or "vcan0" for a virtual bus
// (a candump log needs one; replayed with canplayer it maps onto the user's interface anyway).
std::string log_interface_name(const std::string& bus_url);

}  // namespace legbench::bench
