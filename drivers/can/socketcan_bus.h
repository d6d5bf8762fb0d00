#pragma once
// The SocketCAN backend: one CAN_RAW socket bound to one interface (can0 on the bench, vcan0 in
// tests).
//   - CAN FD frames are enabled (CAN_RAW_FD_FRAMES) when the interface MTU is CANFD_MTU or more;
//     otherwise sending one is SendStatus::not_supported.
//   - All error classes are subscribed (CAN_RAW_ERR_FILTER), so bus-off and error-passive show up
//     as error frames and in error_state().
//   - Receive timestamps come from the kernel: SO_TIMESTAMPING software receive stamps, or
//     SO_TIMESTAMPNS where that is refused; both are CLOCK_REALTIME.
//   - Frames the socket buffer dropped (the reader was too slow) are counted with SO_RXQ_OVFL.
//   - Filters are kernel filters (CAN_RAW_FILTER).

#include <linux/can.h>
#include <sys/socket.h>

#include <array>
#include <cstdint>
#include <string>

#include <legbench/drivers/can/bus.h>
#include <legbench/drivers/can/file_descriptor.h>

namespace legbench::can {

class SocketCanBus final : public Bus {
 public:
  // Opens and binds the socket. Throws BusError with one sentence if the kernel has no CAN
  // support, the interface does not exist, is not a CAN interface, or is down.
  explicit SocketCanBus(const std::string& interface_name);

  std::string_view name() const override { return name_; }
  bool supports_fd() const override { return fd_frames_; }
  SendResult send(const CanFrame& frame) override;
  ReceiveResult receive(CanFrame& frame, std::chrono::nanoseconds timeout) override;
  int poll_fd() const override { return socket_.get(); }
  void set_filters(std::span<const CanFilter> filters) override;
  ErrorState error_state() const override { return error_state_; }

  const std::string& interface_name() const { return interface_; }
  // Frames the kernel dropped because this socket's receive buffer was full (SO_RXQ_OVFL).
  std::uint32_t receive_overflows() const { return receive_overflows_; }
  // Which kernel timestamps the socket delivers: "SO_TIMESTAMPING" or "SO_TIMESTAMPNS".
  std::string_view timestamp_source() const { return timestamp_source_; }

 private:
  // Reads one datagram if one is waiting; false with errno set if not.
  bool read_one(CanFrame& frame, bool& got_frame);

  std::string interface_;
  std::string name_;
  FileDescriptor socket_;
  bool fd_frames_ = false;
  ErrorState error_state_ = ErrorState::error_active;
  std::uint32_t receive_overflows_ = 0;
  std::string_view timestamp_source_;
  // recvmsg buffers live in the object so that receive() allocates nothing.
  canfd_frame receive_buffer_{};
  alignas(cmsghdr) std::array<std::byte, 256> control_buffer_{};
};

}  // namespace legbench::can
