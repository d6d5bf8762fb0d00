#pragma once
// EmulatorRunner: a DriveEmulator (drive_emulator.h) on a can::Bus, in its own std::jthread, until stopped.
// The one part of the emulator that does I/O. The thread polls the bus' poll_fd(), the hub's control
// channel (below) and a wake-up eventfd; it hands every frame to the emulator, sends what the emulator
// answers (a full transmit queue is waited out on POLLOUT, frames kept in order in a fixed ring: nothing
// is dropped for lack of room short of 1024 frames behind), and calls on_time when a deadline is due.
//
// Clock: real-time mode passes steady_clock time; lockstep mode (the emulator's option) passes nothing
// meaningful (the emulator runs on virtual time) and polls without a timeout: the master's SYNC paces it,
// and on_time runs after every batch of frames.
//
// Control channel: when the bus is `virtual:PATH`, the runner connects to the hub's control socket
// PATH.ctl and sends `listen` (hub_command.h); every `emulator fault SPEC` sent to the hub is then relayed
// to it as the line `fault SPEC`, parsed (fault_spec.h) and injected at once, or at its time. Other lines
// and bad specs are reported through on_message. A hub without the channel (an older one) is reported too,
// and the runner runs on without it.
//
// The callbacks run on the runner's thread. The emulator must not be touched by others while it runs.

#include <sys/types.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

#include <legbench/drivers/can/bus.h>
#include <legbench/drivers/can/file_descriptor.h>
#include <legbench/drivers/emulator/drive_emulator.h>

namespace legbench::emulator {

struct RunnerOptions {
  bool use_control_channel = true;                       // listen on PATH.ctl for a virtual: bus
  std::function<void(const EmulatorEvent&)> on_event;    // NMT / CiA 402 changes, faults, injections
  std::function<void(std::string_view)> on_message;      // control lines, bad specs, bus trouble
  // SCHED_FIFO priority of the runner's thread (real-time runs of emulated drives: real drives never lag
  // behind a loaded host); empty = the default policy. Refused: reported through on_message, runs on.
  std::optional<int> realtime_priority;
};

class EmulatorRunner {
 public:
  // Connects the control channel (when asked and possible), then starts the thread, which sends the
  // boot-up messages first. Both references must outlive the runner.
  EmulatorRunner(DriveEmulator& emulator, can::Bus& bus, RunnerOptions options = {});
  EmulatorRunner(const EmulatorRunner&) = delete;
  EmulatorRunner& operator=(const EmulatorRunner&) = delete;
  ~EmulatorRunner();  // stop()

  void stop();  // returns once the thread has ended; safe to call twice
  bool running() const { return !finished_.load(); }
  bool listening() const { return control_.valid(); }

  std::uint64_t frames_received() const { return frames_received_.load(); }
  std::uint64_t frames_sent() const { return frames_sent_.load(); }
  std::uint64_t frames_refused() const { return frames_refused_.load(); }  // not_supported, failed
  std::uint64_t control_lines() const { return control_lines_.load(); }
  // Does the drive on this axis answer SYNCs (on the bus, operational, the thread running)? Published
  // after every pass of the thread, for a daemon in the same process to tell a drive that withholds its
  // TPDOs (a fault, a rehearsal) from one the host has not run yet. Any thread; never blocks.
  bool answers_syncs(int axis) const noexcept;
  // Why the thread ended by itself (the bus went away); empty while it runs or when stopped.
  std::string end_reason() const;

 private:
  void run(std::stop_token stop);
  void connect_control(const std::string& bus_name);
  void serve_control();
  void message(std::string_view text) const;
  void publish_answering();

  DriveEmulator& emulator_;
  can::Bus& bus_;
  RunnerOptions options_;
  can::FileDescriptor control_;
  can::FileDescriptor wake_;
  std::atomic<std::uint64_t> frames_received_{0};
  std::atomic<std::uint64_t> frames_sent_{0};
  std::atomic<std::uint64_t> frames_refused_{0};
  std::atomic<std::uint64_t> control_lines_{0};
  std::atomic<bool> finished_{false};
  std::array<std::atomic<bool>, kAxisCount> answering_{};
  std::string end_reason_;  // written by the thread before finished_
  std::jthread thread_;
};

}  // namespace legbench::emulator
