// The SocketCAN backend against a real Linux CAN stack: vcan0, with the CAN_RAW socket options
// the backend sets, kernel timestamps, kernel filters, classic and FD frames, error frames, and
// candump's own view of the same traffic.
//
// Needs vcan0 (up). On a host without CAN, ctest runs this inside vcan-vm (tests/CMakeLists.txt),
// as root in the guest, so the test may also take vcan0 down and change its MTU. Where it is not
// allowed to (a host's own vcan0, not root), those parts are skipped with a message.
//   socketcan_test [--skip-without-vcan] [gtest options]
//   --skip-without-vcan: exit 77 with "SKIPPED: no vcan and no vcan-vm" when vcan0 is missing.

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/allocation_counter.h"
#include <legbench/drivers/can/bus_error.h>
#include <legbench/drivers/can/bus_url.h>
#include <legbench/drivers/can/candump_log.h>
#include <legbench/drivers/can/file_descriptor.h>
#include <legbench/drivers/can/socketcan_bus.h>

namespace legbench::can {
namespace {

using namespace std::chrono_literals;

constexpr const char* kInterface = "vcan0";
constexpr int kClassicMtu = static_cast<int>(CAN_MTU);
constexpr int kFdMtu = static_cast<int>(CANFD_MTU);

bool interface_exists(const char* name) {
  std::ifstream type(std::string("/sys/class/net/") + name + "/type");
  int link_type = 0;
  return static_cast<bool>(type >> link_type) && link_type == 280;  // ARPHRD_CAN
}

// Interface settings through ioctl on any socket (no dependency on the ip tool).
class InterfaceControl {
 public:
  InterfaceControl() : socket_(::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0)) {}

  std::optional<int> mtu(const char* name) const {
    ifreq request = make(name);
    if (::ioctl(socket_.get(), SIOCGIFMTU, &request) != 0) return std::nullopt;
    return request.ifr_mtu;
  }
  bool set_up(const char* name, bool up) const {
    ifreq request = make(name);
    if (::ioctl(socket_.get(), SIOCGIFFLAGS, &request) != 0) return false;
    request.ifr_flags = static_cast<short>(up ? (request.ifr_flags | IFF_UP) : (request.ifr_flags & ~IFF_UP));
    return ::ioctl(socket_.get(), SIOCSIFFLAGS, &request) == 0;
  }
  // vcan takes a new MTU only while down.
  bool set_mtu(const char* name, int mtu) const {
    if (!set_up(name, false)) return false;
    ifreq request = make(name);
    request.ifr_mtu = mtu;
    const bool changed = ::ioctl(socket_.get(), SIOCSIFMTU, &request) == 0;
    return set_up(name, true) && changed;
  }

 private:
  static ifreq make(const char* name) {
    ifreq request{};
    std::strncpy(request.ifr_name, name, IFNAMSIZ - 1);
    return request;
  }
  FileDescriptor socket_;
};

std::optional<CanFrame> next_frame(Bus& bus, std::chrono::nanoseconds limit = 5s) {
  CanFrame frame;
  if (!bus.receive(frame, limit).ok()) return std::nullopt;
  return frame;
}

Timestamp realtime_now() {
  return std::chrono::duration_cast<Timestamp>(std::chrono::system_clock::now().time_since_epoch());
}

class SocketCan : public ::testing::Test {
 protected:
  void SetUp() override {
    // Every test starts from a classic vcan0 that is up; tests that change it put it back.
    const auto mtu = control_.mtu(kInterface);
    ASSERT_TRUE(mtu.has_value()) << kInterface << " is missing";
    if (*mtu != kClassicMtu) control_.set_mtu(kInterface, kClassicMtu);
  }
  InterfaceControl control_;
};

TEST_F(SocketCan, OpensWithTheErrorFilterAndKernelTimestamps) {
  SocketCanBus bus(kInterface);
  EXPECT_EQ(bus.name(), "socketcan:vcan0");
  EXPECT_EQ(bus.timestamp_source(), "SO_TIMESTAMPING");
  can_err_mask_t mask = 0;
  socklen_t size = sizeof mask;
  ASSERT_EQ(::getsockopt(bus.poll_fd(), SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, &size), 0) << std::strerror(errno);
  EXPECT_EQ(mask, CAN_ERR_MASK);
  EXPECT_EQ(bus.error_state(), ErrorState::error_active);
}

TEST_F(SocketCan, ClassicFramesRoundTripWithTimestampsAndNoEcho) {
  auto a = open_bus("socketcan:vcan0");
  auto b = open_bus("socketcan:vcan0");
  CanFrame len8 = CanFrame::data(0x7FF, IdFormat::standard, {1, 2, 3, 4, 5, 6, 7, 8});
  len8.set_len8_dlc(0xF);
  const std::vector<CanFrame> frames = {
      CanFrame::data(0x123, IdFormat::standard, {0xDE, 0xAD, 0xBE, 0xEF}),
      CanFrame::data(0x1ABCDEF0, IdFormat::extended, {0x01}),
      CanFrame::data(0x000, IdFormat::standard, {}),
      CanFrame::remote(0x321, IdFormat::standard, 4),
      len8,
  };
  const Timestamp before = realtime_now();
  Timestamp previous{};
  for (const CanFrame& frame : frames) {
    ASSERT_TRUE(a->send(frame).ok()) << frame;
    const auto got = next_frame(*b);
    ASSERT_TRUE(got.has_value()) << "nothing received for " << frame;
    EXPECT_TRUE(same_frame(*got, frame)) << *got << " instead of " << frame;
    // Kernel CLOCK_REALTIME stamps: after we started, in order. (Not a timing assertion: a unit
    // or clock mistake would be off by decades.)
    EXPECT_GE(got->timestamp(), before - 1s);
    EXPECT_LE(got->timestamp(), realtime_now() + 1s);
    EXPECT_GE(got->timestamp(), previous);
    previous = got->timestamp();
  }
  CanFrame echo;
  EXPECT_EQ(a->receive(echo, 100ms).status, ReceiveStatus::timed_out);
}

TEST_F(SocketCan, ClassicInterfaceRefusesFdFrames) {
  SocketCanBus bus(kInterface);
  ASSERT_EQ(control_.mtu(kInterface), kClassicMtu);
  EXPECT_FALSE(bus.supports_fd());
  EXPECT_EQ(bus.send(CanFrame::fd(0x1, IdFormat::standard, {1})).status, SendStatus::not_supported);
  EXPECT_EQ(bus.send(CanFrame::error(ErrorClass::bus_off)).status, SendStatus::not_supported);
}

TEST_F(SocketCan, FdFramesRoundTripWhenTheMtuAllows) {
  if (!control_.set_mtu(kInterface, kFdMtu)) GTEST_SKIP() << "cannot set the MTU of vcan0 (not root?)";
  {
    SocketCanBus a(kInterface);
    SocketCanBus b(kInterface);
    EXPECT_TRUE(a.supports_fd());
    std::vector<std::uint8_t> payload(64);
    for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<std::uint8_t>(i * 7);
    const std::vector<CanFrame> frames = {
        CanFrame::fd(0x123, IdFormat::standard, payload, {.bit_rate_switch = true}),
        CanFrame::fd(0x1FFFFFFF, IdFormat::extended, std::span(payload.data(), 12),
                     {.bit_rate_switch = true, .error_state_indicator = true}),
        CanFrame::fd(0x7, IdFormat::standard, {}),
        CanFrame::data(0x124, IdFormat::standard, {9, 9}),  // classic frames still work
    };
    for (const CanFrame& frame : frames) {
      ASSERT_TRUE(a.send(frame).ok()) << frame;
      const auto got = next_frame(b);
      ASSERT_TRUE(got.has_value()) << "nothing received for " << frame;
      EXPECT_TRUE(same_frame(*got, frame)) << *got << " instead of " << frame;
      EXPECT_GT(got->timestamp().count(), 0);
    }
  }
  EXPECT_TRUE(control_.set_mtu(kInterface, kClassicMtu));
}

TEST_F(SocketCan, KernelFiltersSelectFrames) {
  SocketCanBus a(kInterface);
  SocketCanBus b(kInterface);
  const std::vector<CanFilter> filters = {CanFilter::standard(0x100, 0x7F0), CanFilter::standard(0x7FF)};
  b.set_filters(filters);
  for (const CanFrame& frame :
       {CanFrame::data(0x123, IdFormat::standard, {}), CanFrame::data(0x105, IdFormat::extended, {}),
        CanFrame::data(0x105, IdFormat::standard, {1}), CanFrame::data(0x7FF, IdFormat::standard, {2})}) {
    ASSERT_TRUE(a.send(frame).ok());
  }
  auto got = next_frame(b);
  ASSERT_TRUE(got.has_value());
  EXPECT_TRUE(same_frame(*got, CanFrame::data(0x105, IdFormat::standard, {1}))) << *got;
  got = next_frame(b);
  ASSERT_TRUE(got.has_value());
  EXPECT_TRUE(same_frame(*got, CanFrame::data(0x7FF, IdFormat::standard, {2}))) << *got;

  b.set_filters({});  // nothing
  ASSERT_TRUE(a.send(CanFrame::data(0x7FF, IdFormat::standard, {3})).ok());
  CanFrame none;
  EXPECT_EQ(b.receive(none, 100ms).status, ReceiveStatus::timed_out);
  const std::vector<CanFilter> too_many(CAN_RAW_FILTER_MAX + 1, CanFilter::accept_all());
  EXPECT_THROW(b.set_filters(too_many), BusError);
}

TEST_F(SocketCan, ErrorFramesFromTheKernelAreDeliveredAndMoveTheState) {
  // vcan has no controller to report errors; a raw socket puts an error frame on it, and the
  // kernel delivers it only to sockets whose CAN_RAW_ERR_FILTER wants that class.
  SocketCanBus bus(kInterface);
  FileDescriptor raw(::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW));
  ASSERT_TRUE(raw.valid());
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = static_cast<int>(::if_nametoindex(kInterface));
  ASSERT_EQ(::bind(raw.get(), reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  for (const CanFrame& report :
       {CanFrame::error(ErrorClass::controller, ErrorDetails{.controller_status = CAN_ERR_CRTL_TX_PASSIVE}),
        CanFrame::error(ErrorClass::bus_off), CanFrame::error(ErrorClass::restarted)}) {
    const can_frame wire = report.to_can_frame();
    ASSERT_EQ(::write(raw.get(), &wire, sizeof wire), static_cast<ssize_t>(sizeof wire)) << std::strerror(errno);
  }
  const std::vector<ErrorState> states = {ErrorState::error_passive, ErrorState::bus_off, ErrorState::error_active};
  for (ErrorState state : states) {
    const auto got = next_frame(bus);
    ASSERT_TRUE(got.has_value());
    EXPECT_TRUE(got->is_error()) << *got;
    EXPECT_EQ(bus.error_state(), state) << *got;
  }
}

TEST_F(SocketCan, UnknownDownAndNonCanInterfacesAreClearErrors) {
  const auto message = [](const std::string& url) -> std::string {
    try {
      open_bus(url);
    } catch (const BusError& error) {
      return error.what();
    }
    return "(no BusError)";
  };
  const std::string unknown = message("socketcan:nosuch0");
  EXPECT_EQ(unknown.rfind("socketcan:nosuch0: there is no network interface 'nosuch0' (SIOCGIFINDEX failed: "
                          "No such device); list the CAN interfaces with `ip -details link show`",
                          0),
            0U)
      << unknown;
  const std::string loopback = message("socketcan:lo");
  EXPECT_EQ(loopback.rfind("socketcan:lo: 'lo' is not a CAN interface", 0), 0U) << loopback;
  EXPECT_NE(message("socketcan:" + std::string(16, 'c')).find("at most 15 characters"), std::string::npos);

  if (!control_.set_up(kInterface, false)) GTEST_SKIP() << "cannot take vcan0 down (not root?)";
  const std::string down = message("socketcan:vcan0");
  EXPECT_TRUE(control_.set_up(kInterface, true));
  EXPECT_EQ(down.rfind("socketcan:vcan0: interface 'vcan0' is down; bring it up", 0), 0U) << down;
}

TEST_F(SocketCan, SendAndReceiveAllocateNothing) {
  SocketCanBus a(kInterface);
  SocketCanBus b(kInterface);
  const CanFrame frame = CanFrame::data(0x181, IdFormat::standard, {1, 2, 3, 4, 5, 6, 7, 8});
  CanFrame received;
  int count = 0;
  long allocations = 0;
  {
    const test::AllocationWindow counter;
    for (int i = 0; i < 200; ++i) {
      if (a.send(frame).ok() && b.receive(received, 5s).ok()) ++count;
    }
    allocations = counter.count();
  }
  EXPECT_EQ(count, 200);
  EXPECT_EQ(allocations, 0);
}

// candump sees the same traffic: our text for each frame is byte for byte candump's, and our
// kernel timestamps are the ones candump prints (the same receive stamp, cut to microseconds).
TEST_F(SocketCan, CandumpLogsTheSameFramesAndTimestampsWeReceive) {
  if (std::system("command -v candump >/dev/null 2>&1") != 0) GTEST_SKIP() << "candump (can-utils) not installed";
  const std::string log = "/tmp/legbench_candump_" + std::to_string(::getpid()) + ".log";
  constexpr int kFrames = 3;
  const std::string command = "timeout 60 candump -L -n " + std::to_string(kFrames) + " vcan0 > " + log + " 2>&1 &";
  ASSERT_EQ(std::system(command.c_str()), 0);

  SocketCanBus a(kInterface);
  SocketCanBus b(kInterface);
  const std::vector<CanFrame> kinds = {CanFrame::data(0x123, IdFormat::standard, {0xDE, 0xAD, 0xBE, 0xEF}),
                                       CanFrame::data(0x1234567, IdFormat::extended, {1, 2, 3}),
                                       CanFrame::remote(0x42, IdFormat::standard, 2)};
  // Until candump has its socket open we cannot know; send (and receive ourselves) until it has
  // logged kFrames frames, each frame unique by a counter.
  std::vector<std::string> ours;
  std::vector<std::string> theirs;
  for (std::uint8_t counter = 0; counter < 200 && theirs.size() < kFrames; ++counter) {
    CanFrame frame = kinds[counter % kinds.size()];
    if (!frame.is_remote()) frame.mutable_payload()[0] = counter;
    else frame = CanFrame::remote(0x40 + counter, IdFormat::standard, 2);
    ASSERT_TRUE(a.send(frame).ok());
    const auto got = next_frame(b);
    ASSERT_TRUE(got.has_value());
    ours.push_back(format_candump_line({"vcan0", *got}));
    std::this_thread::sleep_for(100ms);
    std::ifstream in(log);
    theirs.clear();
    for (std::string line; std::getline(in, line);) {
      if (!line.empty()) theirs.push_back(line);
    }
  }
  std::remove(log.c_str());
  ASSERT_EQ(theirs.size(), static_cast<std::size_t>(kFrames)) << "candump did not log; is it working?";
  for (const std::string& line : theirs) {
    EXPECT_NE(std::find(ours.begin(), ours.end(), line), ours.end()) << "candump logged: " << line;
  }
}

}  // namespace
}  // namespace legbench::can

int main(int argc, char** argv) {
  bool skip_without_vcan = false;
  std::vector<char*> arguments;
  for (int i = 0; i < argc; ++i) {
    if (std::string_view(argv[i]) == "--skip-without-vcan") {
      skip_without_vcan = true;
    } else {
      arguments.push_back(argv[i]);
    }
  }
  if (skip_without_vcan && !legbench::can::interface_exists(legbench::can::kInterface)) {
    std::printf("SKIPPED: no vcan and no vcan-vm\n");
    return 77;
  }
  int count = static_cast<int>(arguments.size());
  arguments.push_back(nullptr);  // argv[argc] is NULL, and gtest moves it along when it takes flags
  ::testing::InitGoogleTest(&count, arguments.data());
  return RUN_ALL_TESTS();
}
