#pragma once
// Bus: the one interface between CAN users (the CANopen master, the drive emulator, recorders) and
// a CAN bus, whichever backend carries it: SocketCAN (socketcan_bus.h) on the bench, the user-space
// virtual hub (virtual_bus.h) in CI. Open one from a URL with open_bus() (bus_url.h).
//
// Semantics every backend keeps:
//   - send() never blocks. A full transmit queue is SendStatus::would_block; wait for POLLOUT on
//     poll_fd() (or just try again on the next cycle).
//   - A bus does not receive the frames it sent itself (SocketCAN's default), but receives every
//     other sender's frames that pass its filters, in bus order.
//   - receive() sets the frame's timestamp: CLOCK_REALTIME, taken as the frame arrived at this host
//     (by the kernel for SocketCAN, by the client for the virtual bus).
//   - Error frames are always delivered (filters do not apply to them) and move error_state().
//   - poll_fd() is readable when receive() may have a frame, for an event loop. It can wake for a
//     frame that the filters then discard; receive(frame, 0ns) then says timed_out.
//   - send() and receive() allocate nothing. One thread at a time per bus object.

#include <chrono>
#include <cstdint>
#include <span>
#include <string_view>

#include <legbench/drivers/can/can_filter.h>
#include <legbench/drivers/can/can_frame.h>
#include <legbench/drivers/can/error_state.h>

namespace legbench::can {

enum class SendStatus : std::uint8_t {
  sent,           // handed to the bus (it may still be waiting for arbitration)
  would_block,    // transmit queue full; nothing was sent
  not_supported,  // this bus cannot carry the frame: CAN FD on a classic bus, or an error frame
  link_down,      // the interface is down or the virtual hub has gone
  failed,         // any other error; os_error says which
};

enum class ReceiveStatus : std::uint8_t {
  received,
  timed_out,  // nothing within the timeout (for timeout 0: nothing waiting)
  link_down,  // the interface went down or the virtual hub closed the connection
  failed,     // any other error; os_error says which
};

struct SendResult {
  SendStatus status = SendStatus::sent;
  int os_error = 0;  // errno of the failed system call, if that is where the status came from
  bool ok() const { return status == SendStatus::sent; }
};

struct ReceiveResult {
  ReceiveStatus status = ReceiveStatus::received;
  int os_error = 0;
  bool ok() const { return status == ReceiveStatus::received; }
};

std::string_view to_string(SendStatus status);
std::string_view to_string(ReceiveStatus status);

class Bus {
 public:
  // For receive(): wait until a frame arrives, however long that takes.
  static constexpr std::chrono::nanoseconds kWaitForever = std::chrono::nanoseconds::max();

  Bus() = default;
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;
  virtual ~Bus() = default;

  // The URL it was opened with, e.g. "socketcan:can0" or "virtual:/tmp/legbench.sock".
  virtual std::string_view name() const = 0;
  virtual bool supports_fd() const = 0;

  virtual SendResult send(const CanFrame& frame) = 0;
  // Waits up to `timeout` (0: only look; kWaitForever) for the next frame that passes the filters.
  virtual ReceiveResult receive(CanFrame& frame, std::chrono::nanoseconds timeout) = 0;
  virtual int poll_fd() const = 0;

  // Replaces the receive filters; a frame passes if any filter matches it. The default after
  // opening is CanFilter::accept_all(); an empty list lets no data frame through (error frames
  // still come). Throws BusError if the backend cannot take the list (SocketCAN: at most 512).
  virtual void set_filters(std::span<const CanFilter> filters) = 0;

  // From the error frames received so far; error-active at opening.
  virtual ErrorState error_state() const = 0;
};

}  // namespace legbench::can
