#pragma once
// VirtualHub: a CAN bus in user space, for CI and laptops. It is a thread serving a UNIX
// SOCK_SEQPACKET socket at PATH; each connection is one node on the bus (VirtualBus is the client).
//
// Wire format (exact; other tools rely on it): every packet, in both directions, is exactly one
// Linux struct can_frame (16 bytes) or struct canfd_frame (72 bytes), in native byte order. Nothing
// else travels on PATH: no handshake, no header. Error frames only go from the hub to clients.
//
// Delivery: each frame goes to every other connected client, never back to its sender. The hub
// puts frames on the bus one at a time into a single log, and every client is sent the log in
// order, so all clients see one global order.
//
// The bus model:
//   - Each client has a transmit queue (client_queue_frames, default 64), like a controller's. The
//     hub stops reading a client whose queue is full; the kernel socket buffer then fills and the
//     client's send() returns would_block: back-pressure, as on a busy real bus.
//   - Arbitration: when the bus is free, the head frames of the queues that are waiting compete
//     and the lowest arbitration key wins (bit_timing.h: lowest identifier; standard before
//     extended; data before remote); equal keys go in arrival order. A client's own frames stay in
//     the order it sent them.
//   - pacing on (default): a frame occupies the bus for its worst-case bit time at the configured
//     bit rates (bit_timing.h gives the formula) and is delivered when its last bit would be, so
//     traffic runs at real-bus speed and bus load is real. pacing off (lockstep, CI): frames are
//     delivered as fast as the hub can move them; bus time is still accounted.
//   - Bus-load accounting: worst-case bits and bus time of every frame, on request (`stats`) and at
//     exit (stop() returns the figures; on_stop is called with them).
//   - Fault injection through the control socket PATH.ctl: drop, corrupt, error frames, bus-off
//     for a time or until restart, pause/resume. The command language is in hub_command.h.
//
// Robustness:
//   - A client that disconnects is removed; the frames it had queued still go out (a node that
//     sent and left), anything it sent beyond its queue is lost with it.
//   - A slow client never blocks the hub or the others: sends to clients are non-blocking. The hub
//     keeps the last backlog_frames (default 16384) frames of the log; a client that falls further
//     behind than that loses the oldest frames it has not read, counted per client and in the
//     `dropped_slow` figure, and is told with an error frame (CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW)
//     in its stream where the gap is, as a real controller reports an overrun.
//   - Packets that are not a valid frame are counted (`rejected`) and ignored.
//   - Allocation happens when the hub is made, when a client connects and for control commands;
//     moving frames does not allocate (tests/drivers/can/no_allocation_test.cpp proves it).

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

#include <legbench/drivers/can/bit_timing.h>
#include <legbench/drivers/can/hub_stats.h>

namespace legbench::can {

struct VirtualHubOptions {
  std::string socket_path;  // PATH; the control socket is PATH.ctl
  BitRates bit_rates{};     // 1 Mbit/s nominal, 2 Mbit/s FD data phase
  bool pacing = true;
  std::size_t max_clients = 32;             // connections beyond are closed at once
  std::size_t client_queue_frames = 64;     // per-client transmit queue (see above)
  std::size_t backlog_frames = 16384;       // frames kept for slow receivers; at least 64
  std::function<void(const HubStats&)> on_stop;  // the report at exit, e.g. to print it
  // SCHED_FIFO priority of the hub's thread (an embedded real-time run); empty = the default policy.
  // Refused (not root, no LimitRTPRIO): realtime_error() says why and the hub runs on without.
  std::optional<int> realtime_priority;
};

class VirtualHub {
 public:
  // Creates PATH and PATH.ctl (replacing stale socket files of a hub that died); BusError if a live
  // hub serves PATH or the sockets cannot be made. The hub serves nothing until start().
  explicit VirtualHub(VirtualHubOptions options);
  VirtualHub(const VirtualHub&) = delete;
  VirtualHub& operator=(const VirtualHub&) = delete;
  ~VirtualHub();  // stop()

  void start();  // a hub that was stopped does not start again
  // Stops the thread, closes every connection, removes the socket files and returns the final
  // figures. Safe to call more than once (later calls return the same figures).
  HubStats stop();
  bool running() const { return thread_.joinable(); }

  const std::string& socket_path() const { return socket_path_; }
  const std::string& control_path() const { return control_path_; }

  // A control command over PATH.ctl, exactly as an external tool sends it; returns the reply.
  std::string command(std::string_view text) const;
  HubStats stats() const;  // command("stats"), parsed
  // The errno of a refused realtime_priority, 0 when it was granted or not asked for.
  int realtime_error() const { return realtime_error_; }

 private:
  class Engine;

  std::string socket_path_;
  std::string control_path_;
  std::function<void(const HubStats&)> on_stop_;
  std::optional<int> realtime_priority_;
  int realtime_error_ = 0;
  std::unique_ptr<Engine> engine_;
  std::thread thread_;
  std::optional<HubStats> final_stats_;
};

}  // namespace legbench::can
