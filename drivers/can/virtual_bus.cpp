#include <legbench/drivers/can/virtual_bus.h>

#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <ctime>
#include <optional>

#include <legbench/drivers/can/bus_error.h>
#include <legbench/drivers/can/readiness_wait.h>
#include <legbench/drivers/can/unix_seqpacket.h>

namespace legbench::can {

namespace {

constexpr std::string_view kScheme = "virtual:";

Timestamp realtime_now() {
  timespec now{};
  ::clock_gettime(CLOCK_REALTIME, &now);
  return std::chrono::seconds(now.tv_sec) + std::chrono::nanoseconds(now.tv_nsec);
}

bool is_disconnect(int error_number) {
  return error_number == EPIPE || error_number == ECONNRESET || error_number == ENOTCONN;
}

}  // namespace

VirtualBus::VirtualBus(const std::string& socket_path)
    : socket_path_(socket_path), name_(std::string(kScheme) + socket_path) {
  const sockaddr_un address = unix_socket_address(socket_path_, name_);
  int error_number = 0;
  socket_ = connect_seqpacket(address, error_number);
  if (!socket_) {
    if (error_number == ENOENT || error_number == ECONNREFUSED) {
      throw BusError(name_ + ": no virtual CAN hub is running at " + socket_path_ + " (" +
                     system_error_text("connect", error_number) + "); start the hub first");
    }
    throw BusError(name_ + ": cannot connect to the virtual CAN hub (" +
                   system_error_text("connect", error_number) + ")");
  }
}

SendResult VirtualBus::send(const CanFrame& frame) {
  // Error frames come from controllers; on the virtual bus the hub makes them (its control socket).
  if (frame.is_error()) return {SendStatus::not_supported, 0};
  alignas(canfd_frame) std::array<std::byte, kFdWireSize> packet;
  const std::size_t size = frame.encode(packet);
  for (;;) {
    const ssize_t written = ::send(socket_.get(), packet.data(), size, MSG_DONTWAIT | MSG_NOSIGNAL);
    if (written == static_cast<ssize_t>(size)) return {SendStatus::sent, 0};
    if (written >= 0) return {SendStatus::failed, EIO};  // a packet is all or nothing
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return {SendStatus::would_block, errno};
    if (is_disconnect(errno)) return {SendStatus::link_down, errno};
    return {SendStatus::failed, errno};
  }
}

VirtualBus::ReadOutcome VirtualBus::read_one(CanFrame& frame) {
  const ssize_t size = ::recv(socket_.get(), receive_buffer_.data(), receive_buffer_.size(), MSG_DONTWAIT);
  if (size < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return ReadOutcome::would_block;
    return is_disconnect(errno) ? ReadOutcome::closed : ReadOutcome::failed;
  }
  if (size == 0) return ReadOutcome::closed;  // the hub closed the connection
  const Timestamp arrival = realtime_now();
  std::optional<CanFrame> decoded =
      CanFrame::try_decode(std::span<const std::byte>(receive_buffer_.data(), static_cast<std::size_t>(size)));
  if (!decoded) return ReadOutcome::skipped;  // the hub validates; this is only defensive
  decoded->set_timestamp(arrival);
  if (decoded->is_error()) {
    error_state_ = next_error_state(error_state_, *decoded);
  } else if (!passes_filters(*decoded)) {
    return ReadOutcome::skipped;
  }
  frame = *decoded;
  return ReadOutcome::frame;
}

ReceiveResult VirtualBus::receive(CanFrame& frame, std::chrono::nanoseconds timeout) {
  std::optional<std::chrono::steady_clock::time_point> deadline;
  for (;;) {
    switch (read_one(frame)) {
      case ReadOutcome::frame: return {ReceiveStatus::received, 0};
      case ReadOutcome::skipped: continue;
      case ReadOutcome::closed: return {ReceiveStatus::link_down, ECONNRESET};
      case ReadOutcome::failed: return {ReceiveStatus::failed, errno};
      case ReadOutcome::would_block: break;
    }
    if (const auto waited = wait_to_receive(socket_.get(), timeout, deadline)) return *waited;
  }
}

bool VirtualBus::passes_filters(const CanFrame& frame) const {
  return std::ranges::any_of(filters_, [&](const CanFilter& filter) { return filter.matches(frame); });
}

void VirtualBus::set_filters(std::span<const CanFilter> filters) { filters_.assign(filters.begin(), filters.end()); }

}  // namespace legbench::can
