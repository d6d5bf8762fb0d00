// Proof that moving frames allocates nothing: the client's send() and receive(), and the hub
// thread forwarding them, once the connections are made. Counts every operator new in the process
// (all threads) while frames flow.

#include <gtest/gtest.h>

#include "tests/support/allocation_counter.h"
#include <legbench/drivers/can/virtual_bus.h>
#include <legbench/drivers/can/virtual_hub.h>
#include "hub_test_support.h"

namespace legbench::can {
namespace {

using namespace std::chrono_literals;

void expect_no_allocation_while_frames_flow(bool pacing) {
  VirtualHubOptions options;
  options.socket_path = testing::unique_socket_path(pacing ? "noalloc-paced" : "noalloc");
  options.pacing = pacing;
  options.bit_rates.nominal_bps = 50'000'000;  // paced, but quick
  VirtualHub hub(options);
  hub.start();
  VirtualBus sender(hub.socket_path());
  VirtualBus receiver(hub.socket_path());
  ASSERT_TRUE(testing::eventually([&] { return hub.stats().clients == 2; }));
  const CanFrame classic = CanFrame::data(0x181, IdFormat::standard, {1, 2, 3, 4, 5, 6, 7, 8});
  const std::vector<std::uint8_t> payload(64, 0x5A);
  const CanFrame fd = CanFrame::fd(0x281, IdFormat::standard, payload, {.bit_rate_switch = true});

  constexpr int kFrames = 2000;
  int received = 0;
  int sent = 0;
  CanFrame frame;
  long allocations = 0;
  {
    const test::AllocationWindow counter;
    while (received < kFrames) {
      if (sent < kFrames && sender.send(sent % 2 ? fd : classic).ok()) ++sent;
      if (receiver.receive(frame, sent < kFrames ? 0ns : 1s).ok()) ++received;
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0) << "operator new calls while " << kFrames << " frames moved";
  EXPECT_EQ(hub.stop().frames, static_cast<std::uint64_t>(kFrames));
}

TEST(NoAllocation, ClientAndHubMoveFramesWithoutAllocating) { expect_no_allocation_while_frames_flow(false); }
TEST(NoAllocation, PacedHubMovesFramesWithoutAllocating) { expect_no_allocation_while_frames_flow(true); }

}  // namespace
}  // namespace legbench::can
