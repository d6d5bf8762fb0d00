#include <legbench/drivers/can/socketcan_bus.h>

#include <linux/can/raw.h>
#include <net/if_arp.h>
#include <linux/net_tstamp.h>
#include <net/if.h>
#include <sys/ioctl.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <optional>
#include <vector>

#include <legbench/drivers/can/bus_error.h>
#include <legbench/drivers/can/readiness_wait.h>

namespace legbench::can {

namespace {

constexpr std::string_view kScheme = "socketcan:";
constexpr std::string_view kVirtualBusHint = "use a virtual bus, e.g. --bus virtual:/tmp/legbench.sock";

// SCM_TIMESTAMPING payload (struct scm_timestamping of linux/errqueue.h): [0] software stamp,
// [1] deprecated, [2] raw hardware stamp.
struct ScmTimestamping {
  timespec stamps[3];
};
constexpr std::size_t kSoftwareStamp = 0;

Timestamp to_timestamp(const timespec& stamp) {
  return std::chrono::seconds(stamp.tv_sec) + std::chrono::nanoseconds(stamp.tv_nsec);
}

Timestamp realtime_now() {
  timespec now{};
  ::clock_gettime(CLOCK_REALTIME, &now);
  return to_timestamp(now);
}

bool kernel_lacks_can(int error_number) {
  return error_number == EAFNOSUPPORT || error_number == EPROTONOSUPPORT ||
         error_number == ESOCKTNOSUPPORT;
}

void set_option(int socket, int level, int option, const void* value, socklen_t size,
                const std::string& name, const char* option_name) {
  if (::setsockopt(socket, level, option, value, size) != 0) {
    throw BusError(name + ": " + system_error_text(std::string("setsockopt(") + option_name + ")", errno));
  }
}

ifreq interface_request(const std::string& interface) {
  ifreq request{};
  std::memcpy(request.ifr_name, interface.data(), interface.size());
  return request;
}

}  // namespace

SocketCanBus::SocketCanBus(const std::string& interface_name)
    : interface_(interface_name), name_(std::string(kScheme) + interface_name) {
  if (interface_.empty()) {
    throw BusError(name_ + ": no interface name given; use e.g. socketcan:can0");
  }
  if (interface_.size() >= IFNAMSIZ) {
    throw BusError(name_ + ": an interface name has at most " + std::to_string(IFNAMSIZ - 1) +
                   " characters");
  }

  socket_.reset(::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW));
  if (!socket_) {
    const int error_number = errno;
    if (kernel_lacks_can(error_number)) {
      throw BusError(name_ + ": this kernel has no CAN support (" +
                     system_error_text("socket(PF_CAN)", error_number) + "); " + std::string(kVirtualBusHint));
    }
    throw BusError(name_ + ": cannot open a CAN socket (" + system_error_text("socket(PF_CAN)", error_number) +
                   ")");
  }
  const int fd = socket_.get();

  ifreq request = interface_request(interface_);
  if (::ioctl(fd, SIOCGIFINDEX, &request) != 0) {
    const int error_number = errno;
    throw BusError(name_ + ": there is no network interface '" + interface_ + "' (" +
                   system_error_text("SIOCGIFINDEX", error_number) +
                   "); list the CAN interfaces with `ip -details link show`, or " +
                   std::string(kVirtualBusHint));
  }
  const int interface_index = request.ifr_ifindex;

  request = interface_request(interface_);
  if (::ioctl(fd, SIOCGIFHWADDR, &request) == 0 && request.ifr_hwaddr.sa_family != ARPHRD_CAN) {
    throw BusError(name_ + ": '" + interface_ + "' is not a CAN interface (link type " +
                   std::to_string(request.ifr_hwaddr.sa_family) + ", CAN is " + std::to_string(ARPHRD_CAN) +
                   "); name a CAN interface such as can0 or vcan0");
  }

  request = interface_request(interface_);
  if (::ioctl(fd, SIOCGIFFLAGS, &request) == 0 && (request.ifr_flags & IFF_UP) == 0) {
    throw BusError(name_ + ": interface '" + interface_ + "' is down; bring it up, e.g. `ip link set " + interface_ +
                   " up type can bitrate 1000000` (vcan: `ip link set " + interface_ + " up`)");
  }

  request = interface_request(interface_);
  if (::ioctl(fd, SIOCGIFMTU, &request) == 0 && request.ifr_mtu >= static_cast<int>(CANFD_MTU)) {
    // CANFD_MTU: an FD interface; CANXL_MTU interfaces carry FD frames too.
    const int enable = 1;
    fd_frames_ = ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &enable, sizeof enable) == 0;
  }

  const can_err_mask_t all_errors = kAllErrorClassBits;
  set_option(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &all_errors, sizeof all_errors, name_, "CAN_RAW_ERR_FILTER");

  const int timestamping = SOF_TIMESTAMPING_RX_SOFTWARE | SOF_TIMESTAMPING_SOFTWARE;
  if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPING, &timestamping, sizeof timestamping) == 0) {
    timestamp_source_ = "SO_TIMESTAMPING";
  } else {
    const int enable = 1;
    set_option(fd, SOL_SOCKET, SO_TIMESTAMPNS, &enable, sizeof enable, name_, "SO_TIMESTAMPNS");
    timestamp_source_ = "SO_TIMESTAMPNS";
  }
  const int enable_overflow_count = 1;
  // Optional: a kernel without it still works, only without the drop count.
  ::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &enable_overflow_count, sizeof enable_overflow_count);

  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = interface_index;
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    const int error_number = errno;
    if (error_number == ENODEV) {
      throw BusError(name_ + ": '" + interface_ + "' is not a CAN interface (" +
                     system_error_text("bind", error_number) + "); name a CAN interface such as can0 or vcan0");
    }
    throw BusError(name_ + ": " + system_error_text("bind to " + interface_, error_number));
  }
}

SendResult SocketCanBus::send(const CanFrame& frame) {
  if (frame.is_error() || (frame.is_fd() && !fd_frames_)) return {SendStatus::not_supported, 0};
  alignas(canfd_frame) std::array<std::byte, kFdWireSize> packet;
  const std::size_t size = frame.encode(packet);
  for (;;) {
    const ssize_t written = ::send(socket_.get(), packet.data(), size, MSG_DONTWAIT);
    if (written == static_cast<ssize_t>(size)) return {SendStatus::sent, 0};
    if (written >= 0) return {SendStatus::failed, EIO};  // a CAN_RAW write is all or nothing
    switch (errno) {
      case EINTR: continue;
      // ENOBUFS: the interface's transmit queue is full (SocketCAN's usual answer, not EAGAIN).
      case EAGAIN:
      case ENOBUFS: return {SendStatus::would_block, errno};
      case ENETDOWN:
      case ENODEV:
      case ENXIO: return {SendStatus::link_down, errno};
      case EINVAL: return {frame.is_fd() ? SendStatus::not_supported : SendStatus::failed, errno};
      default: return {SendStatus::failed, errno};
    }
  }
}

bool SocketCanBus::read_one(CanFrame& frame, bool& got_frame) {
  got_frame = false;
  iovec io{.iov_base = &receive_buffer_, .iov_len = sizeof receive_buffer_};
  msghdr message{};
  message.msg_iov = &io;
  message.msg_iovlen = 1;
  message.msg_control = control_buffer_.data();
  message.msg_controllen = control_buffer_.size();
  const ssize_t size = ::recvmsg(socket_.get(), &message, MSG_DONTWAIT);
  if (size < 0) return false;

  std::optional<CanFrame> decoded;
  if (size == static_cast<ssize_t>(CAN_MTU)) {
    can_frame classic;
    std::memcpy(&classic, &receive_buffer_, sizeof classic);
    decoded = CanFrame::try_from_can_frame(classic);
  } else if (size == static_cast<ssize_t>(CANFD_MTU)) {
    decoded = CanFrame::try_from_canfd_frame(receive_buffer_);
  }
  if (!decoded) return true;  // CAN XL or a malformed frame: not for us, read on

  std::optional<Timestamp> stamp;
  for (cmsghdr* header = CMSG_FIRSTHDR(&message); header != nullptr; header = CMSG_NXTHDR(&message, header)) {
    if (header->cmsg_level != SOL_SOCKET) continue;
    if (header->cmsg_type == SCM_TIMESTAMPING) {
      ScmTimestamping stamps;
      std::memcpy(&stamps, CMSG_DATA(header), sizeof stamps);
      stamp = to_timestamp(stamps.stamps[kSoftwareStamp]);
    } else if (header->cmsg_type == SCM_TIMESTAMPNS) {
      timespec value;
      std::memcpy(&value, CMSG_DATA(header), sizeof value);
      stamp = to_timestamp(value);
    } else if (header->cmsg_type == SO_RXQ_OVFL) {
      std::memcpy(&receive_overflows_, CMSG_DATA(header), sizeof receive_overflows_);
    }
  }
  decoded->set_timestamp(stamp.value_or(realtime_now()));
  error_state_ = next_error_state(error_state_, *decoded);
  frame = *decoded;
  got_frame = true;
  return true;
}

ReceiveResult SocketCanBus::receive(CanFrame& frame, std::chrono::nanoseconds timeout) {
  std::optional<std::chrono::steady_clock::time_point> deadline;
  for (;;) {
    bool got_frame = false;
    if (read_one(frame, got_frame)) {
      if (got_frame) return {ReceiveStatus::received, 0};
      continue;
    }
    const int error_number = errno;
    if (error_number == EINTR) continue;
    if (error_number == ENETDOWN || error_number == ENODEV || error_number == ENXIO) {
      return {ReceiveStatus::link_down, error_number};
    }
    if (error_number != EAGAIN && error_number != EWOULDBLOCK) return {ReceiveStatus::failed, error_number};
    if (const auto waited = wait_to_receive(socket_.get(), timeout, deadline)) return *waited;
  }
}

void SocketCanBus::set_filters(std::span<const CanFilter> filters) {
  if (filters.size() > CAN_RAW_FILTER_MAX) {
    throw BusError(name_ + ": " + std::to_string(filters.size()) + " filters given, the kernel takes at most " +
                   std::to_string(CAN_RAW_FILTER_MAX));
  }
  std::vector<can_filter> kernel_filters;
  kernel_filters.reserve(filters.size());
  for (const CanFilter& filter : filters) kernel_filters.push_back({filter.can_id, filter.can_mask});
  const auto size = static_cast<socklen_t>(kernel_filters.size() * sizeof(can_filter));
  set_option(socket_.get(), SOL_CAN_RAW, CAN_RAW_FILTER, kernel_filters.empty() ? nullptr : kernel_filters.data(),
             size, name_, "CAN_RAW_FILTER");
}

}  // namespace legbench::can
