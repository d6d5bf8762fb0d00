#include <legbench/drivers/can/hub_control.h>

#include <poll.h>
#include <sys/socket.h>

#include <array>
#include <cerrno>

#include <legbench/drivers/can/bus_error.h>
#include <legbench/drivers/can/readiness_wait.h>
#include <legbench/drivers/can/unix_seqpacket.h>

namespace legbench::can {

namespace {

constexpr std::string_view kControlSuffix = ".ctl";
constexpr std::size_t kMaxReply = 4096;

}  // namespace

std::string control_socket_path(const std::string& socket_path) { return socket_path + std::string(kControlSuffix); }

HubControl::HubControl(const std::string& control_path) : control_path_(control_path) {
  const std::string owner = "virtual hub control " + control_path_;
  int error_number = 0;
  socket_ = connect_seqpacket(unix_socket_address(control_path_, owner), error_number);
  if (!socket_) {
    throw BusError(owner + ": no hub answers there (" + system_error_text("connect", error_number) + ")");
  }
}

std::string HubControl::command(std::string_view text, std::chrono::milliseconds timeout) {
  const auto deadline = deadline_after(timeout);
  for (;;) {
    if (::send(socket_.get(), text.data(), text.size(), MSG_NOSIGNAL) >= 0) break;
    if (errno == EINTR) continue;
    if (errno != EAGAIN || wait_for(socket_.get(), POLLOUT, deadline) != WaitOutcome::ready) {
      throw BusError("virtual hub control " + control_path_ + ": " + system_error_text("send", errno));
    }
  }
  std::array<char, kMaxReply> reply;
  for (;;) {
    const ssize_t size = ::recv(socket_.get(), reply.data(), reply.size(), 0);
    if (size > 0) return std::string(reply.data(), static_cast<std::size_t>(size));
    if (size == 0) throw BusError("virtual hub control " + control_path_ + ": the hub closed the connection");
    if (errno == EINTR) continue;
    if (errno != EAGAIN) {
      throw BusError("virtual hub control " + control_path_ + ": " + system_error_text("recv", errno));
    }
    if (wait_for(socket_.get(), POLLIN, deadline) != WaitOutcome::ready) {
      throw BusError("virtual hub control " + control_path_ + ": no reply to '" + std::string(text) + "' within " +
                     std::to_string(timeout.count()) + " ms");
    }
  }
}

}  // namespace legbench::can
