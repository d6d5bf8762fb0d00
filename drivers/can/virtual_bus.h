#pragma once
// The client of a virtual CAN hub (virtual_hub.h): a Bus over one connection to the hub's UNIX
// SOCK_SEQPACKET socket. Every packet is one struct can_frame (16 bytes) or struct canfd_frame
// (72 bytes); the hub forwards what we send to every other client and never echoes it back.
//   - Always FD-capable: the hub carries both sizes.
//   - Timestamps: CLOCK_REALTIME read right after the packet is received.
//   - Filters are applied here, in user space, with the kernel's rule (can_filter.h).
//   - send() fails with would_block when the hub is not taking frames (its per-client queue and the
//     socket buffer are full, e.g. a paced bus at 100 % load), and link_down when the hub is gone.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <legbench/drivers/can/bus.h>
#include <legbench/drivers/can/file_descriptor.h>

namespace legbench::can {

class VirtualBus final : public Bus {
 public:
  // Connects to the hub at `socket_path`; BusError if there is none.
  explicit VirtualBus(const std::string& socket_path);

  std::string_view name() const override { return name_; }
  bool supports_fd() const override { return true; }
  SendResult send(const CanFrame& frame) override;
  ReceiveResult receive(CanFrame& frame, std::chrono::nanoseconds timeout) override;
  int poll_fd() const override { return socket_.get(); }
  void set_filters(std::span<const CanFilter> filters) override;
  ErrorState error_state() const override { return error_state_; }

  const std::string& socket_path() const { return socket_path_; }

 private:
  enum class ReadOutcome { frame, skipped, would_block, closed, failed };
  ReadOutcome read_one(CanFrame& frame);
  bool passes_filters(const CanFrame& frame) const;

  std::string socket_path_;
  std::string name_;
  FileDescriptor socket_;
  std::vector<CanFilter> filters_{CanFilter::accept_all()};
  ErrorState error_state_ = ErrorState::error_active;
  // One byte more than the largest packet, so that an oversized one is seen as such.
  alignas(canfd_frame) std::array<std::byte, kFdWireSize + 1> receive_buffer_{};
};

}  // namespace legbench::can
