#pragma once
// ArmSocket: where an operator on the bench host arms a requested run (`legbench arm REQUEST_ID`): a
// UNIX stream socket made with mode 0660, so only its owner and group can connect, and whose peer's
// credentials (SO_PEERCRED) are checked again: root, the service's user, or a member of the socket's
// group. One line in ("arm ID"), one line out ("ok ..." or "error ...").

#include <sys/types.h>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

namespace legbench::service {

// /run/legbench/arm.sock for root (the systemd unit's RuntimeDirectory), else /tmp/legbench-arm-UID.sock.
std::string default_arm_socket();

// `legbench arm`'s side: sends "arm ID" to the socket; "" when armed, else the service's (or the
// connection's) reason.
std::string request_arm(const std::filesystem::path& socket, const std::string& request_id);

class ArmSocket {
 public:
  // `group`: the group that may arm (empty: the service's own). std::runtime_error naming the path.
  ArmSocket(std::filesystem::path path, const std::string& group);
  ~ArmSocket();
  ArmSocket(const ArmSocket&) = delete;
  ArmSocket& operator=(const ArmSocket&) = delete;

  int fd() const { return fd_; }
  const std::filesystem::path& path() const { return path_; }
  // Takes one waiting connection (non-blocking; bounded to 1 s and 256 bytes per client) and answers
  // it with what `arm` returns for its request id: empty = ok, else the reason it was refused.
  void serve_one(const std::function<std::string(const std::string& request_id, const std::string& who)>& arm);

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  gid_t group_ = 0;
};

}  // namespace legbench::service
