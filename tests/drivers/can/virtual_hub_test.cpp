// The virtual hub with real sockets and real clients (VirtualBus): fan-out without loss or echo in
// one global order, arbitration, back-pressure, slow receivers, fault injection, bus-off, and the
// bus-load figures against the bit-count formula.

#include <legbench/drivers/can/virtual_hub.h>

#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <atomic>
#include <map>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <legbench/drivers/can/bus_error.h>
#include <legbench/drivers/can/hub_control.h>
#include <legbench/drivers/can/unix_seqpacket.h>
#include <legbench/drivers/can/virtual_bus.h>
#include "hub_test_support.h"

namespace legbench::can {
namespace {

using namespace std::chrono_literals;
using testing::eventually;
using testing::next_data_frame;
using testing::next_frame;
using testing::send_patiently;

VirtualHubOptions options(const std::string& tag, bool pacing) {
  VirtualHubOptions options;
  options.socket_path = testing::unique_socket_path(tag);
  options.pacing = pacing;
  return options;
}

CanFrame standard(std::uint32_t id, std::initializer_list<std::uint8_t> data = {}) {
  return CanFrame::data(id, IdFormat::standard, data);
}

// (sender, index) from a frame of the fan-out test: id 0x100 + sender, data = index (4 bytes LE).
struct Origin {
  int sender;
  std::uint32_t index;
  friend bool operator==(const Origin&, const Origin&) = default;
};

CanFrame numbered_frame(int sender, std::uint32_t index) {
  return standard(0x100 + static_cast<std::uint32_t>(sender),
                  {static_cast<std::uint8_t>(index), static_cast<std::uint8_t>(index >> 8),
                   static_cast<std::uint8_t>(index >> 16), static_cast<std::uint8_t>(index >> 24)});
}

Origin origin_of(const CanFrame& frame) {
  const auto p = frame.payload();
  return {static_cast<int>(frame.id()) - 0x100,
          static_cast<std::uint32_t>(p[0] | p[1] << 8 | p[2] << 16 | p[3] << 24)};
}

TEST(VirtualHub, ThreeClientsSendTenThousandFramesEachAndAllSeeOneOrder) {
  constexpr int kSenders = 3;
  constexpr std::uint32_t kFramesEach = 10'000;
  VirtualHub hub(options("fanout", false));
  hub.start();
  std::vector<std::unique_ptr<VirtualBus>> buses;
  for (int i = 0; i <= kSenders; ++i) buses.push_back(std::make_unique<VirtualBus>(hub.socket_path()));
  ASSERT_TRUE(eventually([&] { return hub.stats().clients == kSenders + 1; }));

  // Client kSenders only listens: what it sees is the global order.
  std::vector<std::vector<Origin>> received(kSenders + 1);
  std::vector<std::thread> threads;
  for (int client = 0; client <= kSenders; ++client) {
    threads.emplace_back([&, client] {
      VirtualBus& bus = *buses[static_cast<std::size_t>(client)];
      const bool sender = client < kSenders;
      const std::size_t expected = sender ? (kSenders - 1) * kFramesEach : kSenders * kFramesEach;
      std::uint32_t next_index = sender ? 0 : kFramesEach;
      auto& mine = received[static_cast<std::size_t>(client)];
      mine.reserve(expected);
      const auto give_up = std::chrono::steady_clock::now() + 60s;
      while ((mine.size() < expected || next_index < kFramesEach) && std::chrono::steady_clock::now() < give_up) {
        while (next_index < kFramesEach) {
          const SendResult result = bus.send(numbered_frame(client, next_index));
          if (result.status == SendStatus::would_block) break;
          ASSERT_TRUE(result.ok()) << to_string(result.status);
          ++next_index;
        }
        CanFrame frame;
        while (bus.receive(frame, 0ns).ok()) mine.push_back(origin_of(frame));
        pollfd ready{bus.poll_fd(), static_cast<short>(POLLIN | (next_index < kFramesEach ? POLLOUT : 0)), 0};
        ::poll(&ready, 1, 100);
      }
    });
  }
  for (auto& thread : threads) thread.join();

  const std::vector<Origin>& global = received[kSenders];
  ASSERT_EQ(global.size(), kSenders * kFramesEach);
  for (int client = 0; client < kSenders; ++client) {
    const auto& mine = received[static_cast<std::size_t>(client)];
    ASSERT_EQ(mine.size(), (kSenders - 1) * kFramesEach) << "client " << client;
    // Exactly the global order without its own frames: no loss, no echo, no reordering.
    std::vector<Origin> expected;
    std::ranges::copy_if(global, std::back_inserter(expected), [&](const Origin& o) { return o.sender != client; });
    EXPECT_TRUE(mine == expected) << "client " << client << " saw another order";
  }
  // And every sender's frames are all there, in its own order.
  for (int sender = 0; sender < kSenders; ++sender) {
    std::uint32_t next = 0;
    for (const Origin& o : global) {
      if (o.sender == sender) {
        EXPECT_EQ(o.index, next++);
      }
    }
    EXPECT_EQ(next, kFramesEach);
  }
  const HubStats stats = hub.stop();
  EXPECT_EQ(stats.frames, kSenders * kFramesEach);
  EXPECT_EQ(stats.dropped_slow_receiver, 0U);
  EXPECT_EQ(stats.rejected, 0U);
}

class ArbitrationTest : public ::testing::TestWithParam<bool> {};

TEST_P(ArbitrationTest, WaitingFramesGoLowestIdentifierFirst) {
  VirtualHub hub(options("arbitration", GetParam()));
  hub.start();
  std::vector<std::unique_ptr<VirtualBus>> senders;
  for (int i = 0; i < 5; ++i) senders.push_back(std::make_unique<VirtualBus>(hub.socket_path()));
  VirtualBus listener(hub.socket_path());
  ASSERT_EQ(hub.command("pause"), "ok");
  const std::vector<CanFrame> sent = {
      standard(0x300, {1}),
      CanFrame::remote(0x100, IdFormat::standard),
      CanFrame::data(0x100U << 18, IdFormat::extended, {3}),  // base id 0x100, extended
      standard(0x100, {4}),
      standard(0x0FF, {5}),
  };
  for (std::size_t i = 0; i < sent.size(); ++i) ASSERT_TRUE(senders[i]->send(sent[i]).ok());
  ASSERT_TRUE(eventually([&] { return hub.stats().pending == sent.size(); }));
  ASSERT_EQ(hub.command("resume"), "ok");
  // 0x0FF; then at 0x100 the data frame (RTR dominant), the remote frame (IDE dominant), the
  // extended frame; last 0x300.
  for (std::size_t expected : {4U, 3U, 1U, 2U, 0U}) {
    const auto frame = next_data_frame(listener);
    ASSERT_TRUE(frame.has_value());
    EXPECT_TRUE(same_frame(*frame, sent[expected])) << *frame << " instead of " << sent[expected];
  }
}

INSTANTIATE_TEST_SUITE_P(PacedAndNot, ArbitrationTest, ::testing::Bool(),
                         [](const auto& info) { return info.param ? "paced" : "unpaced"; });

TEST(VirtualHub, PacedBusPushesBackOnASenderThatOutrunsIt) {
  VirtualHubOptions slow = options("backpressure", true);
  slow.bit_rates.nominal_bps = 10'000;  // 13.5 ms per 8-byte frame
  VirtualHub hub(slow);
  hub.start();
  VirtualBus sender(hub.socket_path());
  VirtualBus listener(hub.socket_path());
  bool pushed_back = false;
  for (int i = 0; i < 20'000 && !pushed_back; ++i) {
    const SendResult result = sender.send(standard(0x10, {1, 2, 3, 4, 5, 6, 7, 8}));
    pushed_back = result.status == SendStatus::would_block;
    if (!pushed_back) {
      ASSERT_TRUE(result.ok());
    }
  }
  EXPECT_TRUE(pushed_back);
  // The bus still moves; the listener gets frames.
  EXPECT_TRUE(next_data_frame(listener).has_value());
  EXPECT_GT(hub.stats().pending, 0U);
}

TEST(VirtualHub, SlowReceiverLosesOldFramesWithoutHoldingUpTheOthers) {
  VirtualHubOptions small = options("slow", false);
  small.backlog_frames = 64;
  VirtualHub hub(small);
  hub.start();
  VirtualBus sender(hub.socket_path());
  VirtualBus fast(hub.socket_path());
  VirtualBus slow(hub.socket_path());  // reads nothing until the end
  constexpr std::uint32_t kFrames = 20'000;

  std::atomic<std::uint32_t> fast_count{0};
  std::thread fast_reader([&] {
    while (fast_count < kFrames) {
      const auto frame = next_data_frame(fast);
      ASSERT_TRUE(frame.has_value()) << "fast receiver stalled at " << fast_count;
      ASSERT_EQ(origin_of(*frame).index, fast_count.load());
      ++fast_count;
    }
  });
  // The sender stays within a few hundred frames of the fast receiver, so that only the slow one
  // can fall behind by more than the backlog, whatever the scheduler does.
  constexpr std::uint32_t kLead = 500;
  for (std::uint32_t i = 0; i < kFrames; ++i) {
    if (i >= kLead) {
      ASSERT_TRUE(eventually([&] { return fast_count + kLead >= i; }));
    }
    ASSERT_TRUE(send_patiently(sender, numbered_frame(0, i)).ok());
  }
  fast_reader.join();

  // The slow receiver reads now: the newest frames, an overflow report where frames were lost.
  std::uint32_t data_frames = 0;
  std::uint32_t overflow_reports = 0;
  std::uint32_t last_index = 0;
  while (last_index != kFrames - 1) {
    const auto frame = next_frame(slow);
    ASSERT_TRUE(frame.has_value());
    if (frame->is_error()) {
      EXPECT_TRUE(frame->error_classes().contains(ErrorClass::controller));
      EXPECT_EQ(frame->error_details().controller_status, CAN_ERR_CRTL_RX_OVERFLOW);
      ++overflow_reports;
      continue;
    }
    const std::uint32_t index = origin_of(*frame).index;
    if (data_frames > 0) {
      EXPECT_GT(index, last_index);
    }
    last_index = index;
    ++data_frames;
  }
  const HubStats stats = hub.stop();
  EXPECT_GT(stats.dropped_slow_receiver, 0U);
  EXPECT_GE(overflow_reports, 1U);
  EXPECT_EQ(data_frames + stats.dropped_slow_receiver, kFrames);
  EXPECT_EQ(stats.frames, kFrames);
}

TEST(VirtualHub, DropRulesMatchByMaskAndCount) {
  VirtualHub hub(options("drop", false));
  hub.start();
  VirtualBus sender(hub.socket_path());
  VirtualBus listener(hub.socket_path());
  ASSERT_EQ(hub.command("drop id=0x180 mask=0x7F0"), "ok");
  ASSERT_EQ(hub.command("drop id=0x7E5 count=2"), "ok");
  const std::vector<CanFrame> sent = {standard(0x181), standard(0x18F), standard(0x190), standard(0x17F),
                                      standard(0x7E5, {1}), standard(0x7E5, {2}), standard(0x7E5, {3}),
                                      standard(0x280), standard(0x7FF)};
  for (const CanFrame& frame : sent) ASSERT_TRUE(sender.send(frame).ok());
  std::vector<CanFrame> got;
  while (got.empty() || got.back().id() != 0x7FF) {
    const auto frame = next_data_frame(listener);
    ASSERT_TRUE(frame.has_value());
    got.push_back(*frame);
  }
  const std::vector<CanFrame> expected = {standard(0x190), standard(0x17F), standard(0x7E5, {3}), standard(0x280),
                                          standard(0x7FF)};
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_TRUE(same_frame(got[i], expected[i])) << got[i];
  EXPECT_EQ(hub.stats().dropped_by_rule, 4U);

  // After clear, nothing is dropped.
  ASSERT_EQ(hub.command("clear"), "ok");
  ASSERT_TRUE(sender.send(standard(0x181)).ok());
  const auto frame = next_data_frame(listener);
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(frame->id(), 0x181U);
}

TEST(VirtualHub, CorruptRulesFlipTheChosenBits) {
  VirtualHub hub(options("corrupt", false));
  hub.start();
  VirtualBus sender(hub.socket_path());
  VirtualBus listener(hub.socket_path());
  ASSERT_EQ(hub.command("corrupt id=0x200 byte=1 xor=0x0F count=1"), "ok");
  ASSERT_EQ(hub.command("corrupt id=0x300"), "ok");
  for (const CanFrame& frame : {standard(0x200, {0x00, 0x11, 0x22}), standard(0x200, {0x00, 0x11, 0x22}),
                                standard(0x300, {0x0F, 0xF0}), standard(0x301, {0x0F})}) {
    ASSERT_TRUE(sender.send(frame).ok());
  }
  const std::vector<CanFrame> expected = {standard(0x200, {0x00, 0x1E, 0x22}), standard(0x200, {0x00, 0x11, 0x22}),
                                          standard(0x300, {0xF0, 0x0F}), standard(0x301, {0x0F})};
  for (const CanFrame& want : expected) {
    const auto frame = next_data_frame(listener);
    ASSERT_TRUE(frame.has_value());
    EXPECT_TRUE(same_frame(*frame, want)) << *frame << " instead of " << want;
  }
  EXPECT_EQ(hub.stats().corrupted, 2U);
}

TEST(VirtualHub, InjectedErrorFramesReachEveryClientAndSetTheirState) {
  VirtualHub hub(options("errorframe", false));
  hub.start();
  VirtualBus a(hub.socket_path());
  VirtualBus b(hub.socket_path());
  ASSERT_TRUE(eventually([&] { return hub.stats().clients == 2; }));
  ASSERT_EQ(hub.command("error-frame class=crtl,cnt crtl=0x20 tx-errors=130"), "ok");
  for (VirtualBus* bus : {&a, &b}) {
    const auto frame = next_frame(*bus);
    ASSERT_TRUE(frame.has_value());
    ASSERT_TRUE(frame->is_error());
    EXPECT_EQ(frame->error_classes(), ErrorClass::controller | ErrorClass::error_counters);
    EXPECT_EQ(frame->error_details().controller_status, CAN_ERR_CRTL_TX_PASSIVE);
    EXPECT_EQ(frame->error_details().tx_error_count, 130);
    EXPECT_GT(frame->timestamp().count(), 0);
    EXPECT_EQ(bus->error_state(), ErrorState::error_passive);
  }
  EXPECT_EQ(hub.stats().error_frames, 1U);
  EXPECT_NE(hub.command("error-frame class=nonsense").find("error: error-frame: unknown error class"),
            std::string::npos);
}

TEST(VirtualHub, BusOffDiscardsTrafficUntilRestart) {
  VirtualHub hub(options("busoff", false));
  hub.start();
  VirtualBus sender(hub.socket_path());
  VirtualBus listener(hub.socket_path());
  ASSERT_TRUE(eventually([&] { return hub.stats().clients == 2; }));
  ASSERT_EQ(hub.command("bus-off"), "ok");
  auto frame = next_frame(listener);
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(frame->error_classes(), ErrorClasses(ErrorClass::bus_off));
  EXPECT_EQ(listener.error_state(), ErrorState::bus_off);

  ASSERT_TRUE(sender.send(standard(0x111)).ok());
  ASSERT_TRUE(eventually([&] { return hub.stats().dropped_bus_off == 1; }));
  EXPECT_TRUE(hub.stats().bus_off);
  ASSERT_EQ(hub.command("restart"), "ok");
  ASSERT_TRUE(sender.send(standard(0x222)).ok());

  frame = next_frame(listener);
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(frame->error_classes(), ErrorClasses(ErrorClass::restarted));
  EXPECT_EQ(listener.error_state(), ErrorState::error_active);
  frame = next_frame(listener);
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(frame->id(), 0x222U);  // 0x111 was sent while the bus was off: gone
  // The sender saw the same reports.
  EXPECT_EQ(next_frame(sender)->error_classes(), ErrorClasses(ErrorClass::bus_off));
  EXPECT_EQ(next_frame(sender)->error_classes(), ErrorClasses(ErrorClass::restarted));
  EXPECT_EQ(hub.command("restart"), "ok (the bus was not off)");
}

TEST(VirtualHub, TimedBusOffEndsWithARestart) {
  VirtualHub hub(options("busoff-timed", true));
  hub.start();
  VirtualBus listener(hub.socket_path());
  ASSERT_TRUE(eventually([&] { return hub.stats().clients == 1; }));
  ASSERT_EQ(hub.command("bus-off ms=50"), "ok");
  const auto off = next_frame(listener);
  ASSERT_TRUE(off.has_value());
  EXPECT_TRUE(off->error_classes().contains(ErrorClass::bus_off));
  const auto restarted = next_frame(listener);
  ASSERT_TRUE(restarted.has_value());
  EXPECT_TRUE(restarted->error_classes().contains(ErrorClass::restarted));
  EXPECT_FALSE(hub.stats().bus_off);
}

TEST(VirtualHub, BusLoadIsTheWorstCaseBitCountOfWhatWasSent) {
  VirtualHub hub(options("load", false));
  hub.start();
  VirtualBus sender(hub.socket_path());
  VirtualBus listener(hub.socket_path());
  std::vector<CanFrame> frames;
  for (int i = 0; i < 10; ++i) frames.push_back(standard(0x100, {1, 2, 3, 4, 5, 6, 7, 8}));   // 135 bits
  for (int i = 0; i < 5; ++i) frames.push_back(CanFrame::data(0x1234567, IdFormat::extended, {}));  // 80
  for (int i = 0; i < 3; ++i) frames.push_back(CanFrame::remote(0x200, IdFormat::standard, 8));  // 55
  const std::vector<std::uint8_t> payload(64, 0x55);
  for (int i = 0; i < 2; ++i) {  // 33 nominal + 679 data bits
    frames.push_back(CanFrame::fd(0x300, IdFormat::standard, payload, {.bit_rate_switch = true}));
  }
  for (const CanFrame& frame : frames) ASSERT_TRUE(sender.send(frame).ok());
  for (std::size_t i = 0; i < frames.size(); ++i) ASSERT_TRUE(next_data_frame(listener).has_value());

  const HubStats stats = hub.stats();
  EXPECT_EQ(stats.frames, 20U);
  EXPECT_EQ(stats.bits, 10U * 135 + 5 * 80 + 3 * 55 + 2 * (33 + 679));
  // 1 Mbit/s: 1 us per bit; the FD data phases at 2 Mbit/s: 0.5 us per bit.
  EXPECT_EQ(stats.busy, std::chrono::nanoseconds((10 * 135 + 5 * 80 + 3 * 55 + 2 * 33) * 1000 + 2 * 339'500));
  EXPECT_GT(stats.elapsed.count(), 0);
  const std::string text = hub.command("stats reset");
  EXPECT_EQ(parse_hub_stats(text).bits, stats.bits);
  EXPECT_EQ(hub.stats().bits, 0U);
}

TEST(VirtualHub, ReportsItsFiguresAtExit) {
  std::optional<HubStats> reported;
  VirtualHubOptions with_report = options("exit", false);
  with_report.on_stop = [&](const HubStats& stats) { reported = stats; };
  {
    VirtualHub hub(with_report);
    hub.start();
    VirtualBus sender(hub.socket_path());
    VirtualBus listener(hub.socket_path());
    ASSERT_TRUE(sender.send(standard(0x1, {1})).ok());
    ASSERT_TRUE(next_data_frame(listener).has_value());
  }  // the destructor stops the hub
  ASSERT_TRUE(reported.has_value());
  EXPECT_EQ(reported->frames, 1U);
  EXPECT_EQ(reported->bits, 65U);
}

TEST(VirtualHub, ClientsThatLeaveAreDroppedAndTheirQueuedFramesStillGoOut) {
  VirtualHub hub(options("leave", false));
  hub.start();
  VirtualBus listener(hub.socket_path());
  {
    VirtualBus passing(hub.socket_path());
    for (std::uint32_t i = 0; i < 10; ++i) ASSERT_TRUE(passing.send(numbered_frame(1, i)).ok());
  }  // disconnects right after sending
  for (std::uint32_t i = 0; i < 10; ++i) {
    const auto frame = next_data_frame(listener);
    ASSERT_TRUE(frame.has_value());
    EXPECT_EQ(origin_of(*frame).index, i);
  }
  ASSERT_TRUE(eventually([&] { return hub.stats().clients == 1; }));
}

TEST(VirtualHub, InvalidPacketsAreCountedAndIgnored) {
  VirtualHub hub(options("rejected", false));
  hub.start();
  VirtualBus sender(hub.socket_path());
  VirtualBus listener(hub.socket_path());
  // A raw client writing garbage and an error frame (error frames only come from the hub).
  int error_number = 0;
  FileDescriptor raw = connect_seqpacket(unix_socket_address(hub.socket_path(), "test"), error_number);
  ASSERT_TRUE(raw.valid()) << error_number;
  const char garbage[5] = {1, 2, 3, 4, 5};
  ASSERT_EQ(::send(raw.get(), garbage, sizeof garbage, 0), 5);
  std::array<std::byte, kFdWireSize> packet{};
  const std::size_t size = CanFrame::error(ErrorClass::bus_off).encode(packet);
  ASSERT_EQ(::send(raw.get(), packet.data(), size, 0), static_cast<ssize_t>(size));
  ASSERT_TRUE(eventually([&] { return hub.stats().rejected == 2; }));
  ASSERT_TRUE(sender.send(standard(0x5)).ok());
  const auto frame = next_frame(listener);
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(frame->id(), 0x5U);
}

TEST(VirtualHub, SecondHubOnTheSamePathIsRefusedAndStaleSocketsAreReplaced) {
  const VirtualHubOptions first = options("twice", false);
  {
    VirtualHub hub(first);
    hub.start();
    try {
      VirtualHub again(first);
      ADD_FAILURE() << "a second hub was allowed on " << first.socket_path;
    } catch (const BusError& error) {
      EXPECT_NE(std::string(error.what()).find("another virtual CAN hub already serves"), std::string::npos)
          << error.what();
    }
  }
  // A socket file nobody listens on (a hub that was killed) is taken over.
  {
    FileDescriptor stale = listen_seqpacket(first.socket_path, "test");
  }  // closed without unlinking
  VirtualHub hub(first);
  hub.start();
  VirtualBus a(hub.socket_path());
  VirtualBus b(hub.socket_path());
  ASSERT_TRUE(a.send(standard(0x77)).ok());
  EXPECT_EQ(next_data_frame(b)->id(), 0x77U);
}

TEST(VirtualHub, MalformedControlCommandsGetAnErrorReply) {
  VirtualHub hub(options("control", false));
  hub.start();
  EXPECT_EQ(hub.command("frobnicate").rfind("error: unknown command 'frobnicate'", 0), 0U);
  EXPECT_NE(hub.command("help").find("bus-off [ms=N]"), std::string::npos);
  HubControl control(hub.control_path());
  EXPECT_EQ(control.command("pause"), "ok");
  EXPECT_TRUE(parse_hub_stats(control.command("stats")).paused);
}

}  // namespace
}  // namespace legbench::can
