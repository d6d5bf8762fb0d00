// Opening buses by URL, and the messages a user sees when that fails: no CAN in the kernel (this
// host), unknown interfaces, unknown schemes, no hub. Also the virtual bus's own behaviour behind
// the Bus interface: no echo, filters, timeouts, a hub that goes away.

#include <legbench/drivers/can/bus_url.h>

#include <sys/socket.h>
#include <unistd.h>

#include <linux/can.h>

#include <gtest/gtest.h>

#include <legbench/drivers/can/bus_error.h>
#include <legbench/drivers/can/virtual_hub.h>
#include "hub_test_support.h"

namespace legbench::can {
namespace {

using namespace std::chrono_literals;
using testing::next_frame;

std::string open_error(std::string_view url) {
  try {
    open_bus(url);
  } catch (const BusError& error) {
    return error.what();
  }
  return "(no BusError)";
}

bool host_has_af_can() {
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) return false;
  ::close(fd);
  return true;
}

TEST(BusUrl, SocketCanOnAKernelWithoutCanSaysSoAndSuggestsTheVirtualBus) {
  const std::string message = open_error("socketcan:can0");
  if (host_has_af_can()) {
    // This host has SocketCAN; the interface check speaks instead.
    const std::string unknown = open_error("socketcan:lbnosuch0");
    EXPECT_EQ(unknown.rfind("socketcan:lbnosuch0: there is no network interface 'lbnosuch0'", 0), 0U) << unknown;
    EXPECT_NE(unknown.find("virtual:"), std::string::npos) << unknown;
    return;
  }
  EXPECT_EQ(message,
            "socketcan:can0: this kernel has no CAN support (socket(PF_CAN) failed: Address family not supported "
            "by protocol); use a virtual bus, e.g. --bus virtual:/tmp/legbench.sock");
}

TEST(BusUrl, UnknownOrMissingSchemesListTheKnownOnes) {
  EXPECT_EQ(open_error("can0"),
            "bus 'can0' has no scheme; use socketcan:<interface> (e.g. socketcan:can0) or virtual:<socket path> "
            "(e.g. virtual:/tmp/legbench.sock)");
  EXPECT_EQ(open_error("tcp:10.0.0.1:5000").rfind("bus 'tcp:10.0.0.1:5000': unknown scheme 'tcp'; use socketcan:", 0),
            0U);
}

TEST(BusUrl, VirtualWithoutAHubSaysToStartOne) {
  const std::string path = testing::unique_socket_path("nohub");
  const std::string message = open_error("virtual:" + path);
  EXPECT_EQ(message, "virtual:" + path + ": no virtual CAN hub is running at " + path +
                         " (connect failed: No such file or directory); start the hub first");
  const std::string long_path = "/tmp/" + std::string(120, 'x');
  EXPECT_NE(open_error("virtual:" + long_path).find("at most 107"), std::string::npos);
  EXPECT_NE(open_error("virtual:").find("the socket path is empty"), std::string::npos);
}

class VirtualBusTest : public ::testing::Test {
 protected:
  VirtualBusTest() : hub_(make_options()) { hub_.start(); }
  static VirtualHubOptions make_options() {
    VirtualHubOptions options;
    options.socket_path = testing::unique_socket_path("bus");
    options.pacing = false;
    return options;
  }
  std::unique_ptr<Bus> open() { return open_bus("virtual:" + hub_.socket_path()); }
  VirtualHub hub_;
};

TEST_F(VirtualBusTest, OpensFromItsUrlAndCarriesClassicAndFdFrames) {
  auto a = open();
  auto b = open();
  EXPECT_EQ(a->name(), "virtual:" + hub_.socket_path());
  EXPECT_TRUE(a->supports_fd());
  const CanFrame classic = CanFrame::data(0x123, IdFormat::standard, {0xDE, 0xAD});
  const std::vector<std::uint8_t> payload(48, 0x3C);
  const CanFrame fd = CanFrame::fd(0x1ABCDEF, IdFormat::extended, payload, {.bit_rate_switch = true});
  ASSERT_TRUE(a->send(classic).ok());
  ASSERT_TRUE(a->send(fd).ok());
  auto got = next_frame(*b);
  ASSERT_TRUE(got.has_value());
  EXPECT_TRUE(same_frame(*got, classic));
  EXPECT_GT(got->timestamp().count(), 0);
  const Timestamp first = got->timestamp();
  got = next_frame(*b);
  ASSERT_TRUE(got.has_value());
  EXPECT_TRUE(same_frame(*got, fd));
  EXPECT_GE(got->timestamp(), first);
  // No echo to the sender.
  CanFrame none;
  EXPECT_EQ(a->receive(none, 20ms).status, ReceiveStatus::timed_out);
}

TEST_F(VirtualBusTest, FiltersFollowTheKernelRuleAndErrorFramesPassAnyway) {
  auto a = open();
  auto b = open();
  const std::vector<CanFilter> filters = {CanFilter::standard(0x100, 0x700), CanFilter::extended(0x7FF)};
  b->set_filters(filters);
  for (const CanFrame& frame :
       {CanFrame::data(0x223, IdFormat::standard, {}), CanFrame::data(0x123, IdFormat::extended, {}),
        CanFrame::data(0x1FF, IdFormat::standard, {}), CanFrame::remote(0x7FF, IdFormat::standard),
        CanFrame::data(0x7FF, IdFormat::extended, {})}) {
    ASSERT_TRUE(a->send(frame).ok());
  }
  auto got = next_frame(*b);
  ASSERT_TRUE(got.has_value());
  EXPECT_TRUE(same_frame(*got, CanFrame::data(0x1FF, IdFormat::standard, {})));
  got = next_frame(*b);
  ASSERT_TRUE(got.has_value());
  EXPECT_TRUE(same_frame(*got, CanFrame::data(0x7FF, IdFormat::extended, {})));
  ASSERT_EQ(hub_.command("error-frame class=busoff"), "ok");
  got = next_frame(*b);
  ASSERT_TRUE(got.has_value());
  EXPECT_TRUE(got->is_error());
  // An empty list lets no data frame through.
  b->set_filters({});
  ASSERT_TRUE(a->send(CanFrame::data(0x1FF, IdFormat::standard, {})).ok());
  ASSERT_EQ(hub_.command("error-frame class=restarted"), "ok");
  got = next_frame(*b);
  ASSERT_TRUE(got.has_value());
  EXPECT_TRUE(got->error_classes().contains(ErrorClass::restarted));
}

TEST_F(VirtualBusTest, ErrorFramesCannotBeSentAndAGoneHubIsLinkDown) {
  auto a = open();
  EXPECT_EQ(a->send(CanFrame::error(ErrorClass::bus_off)).status, SendStatus::not_supported);
  CanFrame frame;
  EXPECT_EQ(a->receive(frame, 0ns).status, ReceiveStatus::timed_out);
  hub_.stop();
  EXPECT_EQ(a->receive(frame, 5s).status, ReceiveStatus::link_down);
  EXPECT_EQ(a->send(CanFrame::data(1, IdFormat::standard, {})).status, SendStatus::link_down);
}

}  // namespace
}  // namespace legbench::can
