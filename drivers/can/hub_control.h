#pragma once
// A client of the virtual hub's control socket (PATH.ctl): sends one command, waits for its reply.
// The commands are listed in hub_command.h. Tests and the bench use it; any SOCK_SEQPACKET client
// (socat) can do the same.

#include <chrono>
#include <string>
#include <string_view>

#include <legbench/drivers/can/file_descriptor.h>

namespace legbench::can {

// The control socket of the hub serving `socket_path`.
std::string control_socket_path(const std::string& socket_path);

class HubControl {
 public:
  // Connects to `control_path` (PATH.ctl); BusError if no hub listens there.
  explicit HubControl(const std::string& control_path);

  // The reply ("ok ...", "error: ..."); BusError if the hub does not answer within `timeout`.
  std::string command(std::string_view text, std::chrono::milliseconds timeout = std::chrono::seconds(10));

 private:
  std::string control_path_;
  FileDescriptor socket_;
};

}  // namespace legbench::can
