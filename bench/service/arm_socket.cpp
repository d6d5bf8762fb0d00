// ArmSocket: see arm_socket.h.

#include <legbench/bench/service/arm_socket.h>

#include <grp.h>
#include <poll.h>
#include <pwd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace legbench::service {

namespace {

constexpr std::size_t kMaxLine = 256;

bool in_group(uid_t uid, gid_t group) {
  const passwd* user = ::getpwuid(uid);
  if (user == nullptr) return false;
  if (user->pw_gid == group) return true;
  int count = 64;
  std::vector<gid_t> groups(static_cast<std::size_t>(count));
  if (::getgrouplist(user->pw_name, user->pw_gid, groups.data(), &count) < 0) {
    groups.resize(static_cast<std::size_t>(count));
    if (::getgrouplist(user->pw_name, user->pw_gid, groups.data(), &count) < 0) return false;
  }
  for (int i = 0; i < count; ++i) {
    if (groups[static_cast<std::size_t>(i)] == group) return true;
  }
  return false;
}

void answer(int client, const std::string& line) {
  const std::string text = line + "\n";
  (void)!::send(client, text.data(), text.size(), MSG_NOSIGNAL);
}

}  // namespace

std::string default_arm_socket() {
  if (::geteuid() == 0) return "/run/legbench/arm.sock";
  return "/tmp/legbench-arm-" + std::to_string(::getuid()) + ".sock";
}

std::string request_arm(const std::filesystem::path& socket, const std::string& request_id) {
  sockaddr_un address{};
  if (socket.string().size() >= sizeof address.sun_path) return socket.string() + ": too long a socket path";
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return std::string("socket: ") + std::strerror(errno);
  address.sun_family = AF_UNIX;
  std::memcpy(address.sun_path, socket.c_str(), socket.string().size());
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    const std::string reason = std::strerror(errno);
    ::close(fd);
    return socket.string() + ": " + reason + " (is `legbench serve` arming runs on this host, and are you in its group?)";
  }
  const std::string line = "arm " + request_id + "\n";
  (void)!::send(fd, line.data(), line.size(), MSG_NOSIGNAL);
  std::string reply;
  char buffer[kMaxLine];
  for (int waited_ms = 0; waited_ms < 5000 && reply.find('\n') == std::string::npos && reply.size() < 4 * kMaxLine;) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) {
      waited_ms += 100;
      continue;
    }
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) break;
    reply.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  reply = reply.substr(0, reply.find('\n'));
  if (reply.rfind("ok", 0) == 0) return {};
  if (reply.rfind("error ", 0) == 0) return reply.substr(6);
  return "the service did not answer";
}

ArmSocket::ArmSocket(std::filesystem::path path, const std::string& group) : path_(std::move(path)) {
  group_ = ::getgid();
  if (!group.empty()) {
    const ::group* g = ::getgrnam(group.c_str());
    if (g == nullptr) throw std::runtime_error("--arm-group " + group + ": no such group");
    group_ = g->gr_gid;
  }
  sockaddr_un address{};
  if (path_.string().size() >= sizeof address.sun_path) throw std::runtime_error(path_.string() + ": too long a socket path");
  std::error_code ec;
  std::filesystem::create_directories(path_.parent_path(), ec);
  ::unlink(path_.c_str());  // a socket left by a service that died
  fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(path_.string() + ": socket: " + std::strerror(errno));
  address.sun_family = AF_UNIX;
  std::memcpy(address.sun_path, path_.c_str(), path_.string().size());
  // Made with no permissions, then opened to owner and group: no moment in which others could connect.
  const mode_t old_mask = ::umask(0777);
  const int bound = ::bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address);
  ::umask(old_mask);
  if (bound != 0 || ::chown(path_.c_str(), static_cast<uid_t>(-1), group_) != 0 || ::chmod(path_.c_str(), 0660) != 0 ||
      ::listen(fd_, 8) != 0) {
    const std::string reason = std::strerror(errno);
    ::close(fd_);
    throw std::runtime_error(path_.string() + ": the arm socket cannot be made: " + reason);
  }
}

ArmSocket::~ArmSocket() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(path_.c_str());
  }
}

void ArmSocket::serve_one(const std::function<std::string(const std::string&, const std::string&)>& arm) {
  const int client = ::accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC);
  if (client < 0) return;
  ucred peer{};
  socklen_t length = sizeof peer;
  if (::getsockopt(client, SOL_SOCKET, SO_PEERCRED, &peer, &length) != 0 ||
      !(peer.uid == 0 || peer.uid == ::getuid() || in_group(peer.uid, group_))) {
    answer(client, "error not permitted: only the bench's operators (its group) may arm a run");
    ::close(client);
    return;
  }
  std::string line;
  char buffer[kMaxLine];
  for (int waited_ms = 0; waited_ms < 1000 && line.find('\n') == std::string::npos && line.size() < kMaxLine;) {
    pollfd fd{client, POLLIN, 0};
    if (::poll(&fd, 1, 100) <= 0) {
      waited_ms += 100;
      continue;
    }
    const ssize_t n = ::recv(client, buffer, sizeof buffer, 0);
    if (n <= 0) break;
    line.append(buffer, static_cast<std::size_t>(n));
  }
  line = line.substr(0, line.find('\n'));
  const passwd* user = ::getpwuid(peer.uid);
  const std::string who = user != nullptr ? user->pw_name : "uid " + std::to_string(peer.uid);
  if (line.rfind("arm ", 0) != 0 || line.size() <= 4) {
    answer(client, "error expected one line: arm REQUEST_ID");
  } else {
    const std::string refused = arm(line.substr(4), who);
    answer(client, refused.empty() ? "ok armed " + line.substr(4) + " by " + who : "error " + refused);
  }
  ::close(client);
}

}  // namespace legbench::service
