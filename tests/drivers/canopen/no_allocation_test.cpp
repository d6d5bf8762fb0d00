// The cyclic path allocates nothing: packing RPDO1 and unpacking TPDO1/TPDO2 (the 500 Hz work of
// the master, and of the emulator the other way round; here with the test's mappings of the same
// shape, canopen_test_support.h), SYNC, heartbeat production and consumption, and the decoders a
// receive loop runs on every frame. Counts every operator new of the process while they run.

#include <gtest/gtest.h>

#include <legbench/drivers/canopen/emcy.h>
#include <legbench/drivers/canopen/heartbeat.h>
#include <legbench/drivers/canopen/nmt.h>
#include <legbench/drivers/canopen/sync.h>
#include "tests/drivers/canopen/canopen_test_support.h"
#include "tests/support/allocation_counter.h"

namespace legbench::canopen {
namespace {

using namespace std::chrono_literals;
using test::AllocationWindow;

TEST(NoAllocation, TheCounterCounts) {
  const AllocationWindow counter;
  void* memory = ::operator new(16);  // a call of the function itself: never elided
  ::operator delete(memory);
  EXPECT_EQ(counter.count(), 1);
}

TEST(NoAllocation, OneThousandCyclesOfPdosSyncAndHeartbeats) {
  SyncProducer sync(2ms, 240);
  HeartbeatProducer producer(NodeId{3}, 100ms, NmtState::operational);
  HeartbeatConsumer consumer(NodeId{3}, 150ms);
  std::int64_t checksum = 0;
  long allocations = 0;
  {
    const AllocationWindow counter;
    for (int cycle = 0; cycle < 1000; ++cycle) {
      const std::chrono::nanoseconds now = cycle * 2ms;
      if (const auto frame = sync.due(now)) checksum += decode_sync(*frame).value().counter.value_or(0);

      // master: RPDO1 out
      const std::array<std::int64_t, 3> command{cycle * 100, -cycle % 1000, 0x000F};
      const auto rpdo1 = testing::kCommandPdo.pack(command);
      const CanFrame rpdo1_frame = CanFrame::data(0x203, IdFormat::standard, rpdo1.value().span());
      // emulator: RPDO1 in, TPDO1 and TPDO2 out
      const auto received = testing::kCommandPdo.unpack(rpdo1_frame);
      const std::array<std::int64_t, 3> state{received.value()[0], 300, 0x1637};
      const std::array<std::int64_t, 2> motion{cycle * 50, -1200};
      const CanFrame tpdo1 = CanFrame::data(0x183, IdFormat::standard, testing::kStatePdo.pack(state).value().span());
      const CanFrame tpdo2 = CanFrame::data(0x283, IdFormat::standard, testing::kMotionPdo.pack(motion).value().span());
      // master: TPDOs in, every frame through the decoders of its receive loop
      for (const CanFrame& frame : {rpdo1_frame, tpdo1, tpdo2}) {
        (void)classify(frame);
        (void)decode_emcy(frame);
        (void)decode_heartbeat(frame);
      }
      checksum += testing::kStatePdo.unpack(tpdo1).value()[0];
      checksum += testing::kMotionPdo.unpack(tpdo2).value()[1];

      if (const auto heartbeat = producer.due(now)) (void)consumer.feed(*heartbeat, now);
      (void)consumer.check(now);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0) << "operator new calls in 1000 cycles";
  EXPECT_NE(checksum, 0);
}

}  // namespace
}  // namespace legbench::canopen
