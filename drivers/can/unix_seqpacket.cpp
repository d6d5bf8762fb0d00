#include <legbench/drivers/can/unix_seqpacket.h>

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <legbench/drivers/can/bus_error.h>

namespace legbench::can {

namespace {

constexpr int kListenBacklog = 64;

}  // namespace

sockaddr_un unix_socket_address(const std::string& path, const std::string& owner) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (path.empty()) throw BusError(owner + ": the socket path is empty");
  if (path.size() >= sizeof address.sun_path) {
    throw BusError(owner + ": the socket path is " + std::to_string(path.size()) +
                   " characters long, but a UNIX socket path may have at most " +
                   std::to_string(sizeof address.sun_path - 1) + "; use a shorter one, e.g. under /tmp");
  }
  std::memcpy(address.sun_path, path.data(), path.size());
  return address;
}

FileDescriptor connect_seqpacket(const sockaddr_un& address, int& error_number) {
  FileDescriptor socket(::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0));
  if (!socket) {
    error_number = errno;
    return {};
  }
  // Connect while blocking (a UNIX connect completes at once or fails), then switch to
  // non-blocking for the data path.
  int result = 0;
  do {
    result = ::connect(socket.get(), reinterpret_cast<const sockaddr*>(&address), sizeof address);
  } while (result != 0 && errno == EINTR);
  if (result != 0) {
    error_number = errno;
    return {};
  }
  const int flags = ::fcntl(socket.get(), F_GETFL);
  ::fcntl(socket.get(), F_SETFL, flags | O_NONBLOCK);
  error_number = 0;
  return socket;
}

FileDescriptor listen_seqpacket(const std::string& path, const std::string& owner) {
  const sockaddr_un address = unix_socket_address(path, owner);
  FileDescriptor socket(::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (!socket) throw BusError(owner + ": " + system_error_text("socket(AF_UNIX, SOCK_SEQPACKET)", errno));
  const auto* raw_address = reinterpret_cast<const sockaddr*>(&address);
  if (::bind(socket.get(), raw_address, sizeof address) != 0) {
    const int bind_error = errno;
    if (bind_error != EADDRINUSE) {
      throw BusError(owner + ": cannot create the socket file " + path + " (" +
                     system_error_text("bind", bind_error) + ")");
    }
    // Something is there. A live hub accepts a connection; a stale socket file refuses it.
    int connect_error = 0;
    if (connect_seqpacket(address, connect_error)) {
      throw BusError(owner + ": another virtual CAN hub already serves " + path +
                     "; stop it or choose another socket path");
    }
    struct stat status {};
    if (connect_error != ECONNREFUSED || ::lstat(path.c_str(), &status) != 0 || !S_ISSOCK(status.st_mode)) {
      throw BusError(owner + ": " + path + " exists and is not a stale hub socket; remove it or choose " +
                     "another socket path");
    }
    ::unlink(path.c_str());
    if (::bind(socket.get(), raw_address, sizeof address) != 0) {
      throw BusError(owner + ": cannot create the socket file " + path + " (" +
                     system_error_text("bind", errno) + ")");
    }
  }
  if (::listen(socket.get(), kListenBacklog) != 0) {
    throw BusError(owner + ": " + system_error_text("listen on " + path, errno));
  }
  return socket;
}

}  // namespace legbench::can
