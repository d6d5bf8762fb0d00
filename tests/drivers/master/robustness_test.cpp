// Randomized malformed and unexpected frames into the master (fixed seeds, many iterations), from a
// second client on the hub while the master cycles: no crash, no hang, and the bad frames counted and
// reported. Also the master against a flood (service() returns after its frame budget).

#include <gtest/gtest.h>

#include <random>

#include "master_test_support.h"

namespace legbench::master {
namespace {

using namespace std::chrono_literals;
using test::MasterBench;

can::CanFrame random_frame(std::mt19937& rng) {
  // Identifiers the master listens to (EMCY, TPDO1/2, SDO response, heartbeat of nodes 1..4) most of
  // the time, anything else sometimes.
  static constexpr std::uint32_t kBases[] = {0x080, 0x180, 0x280, 0x580, 0x700};
  std::uniform_int_distribution<int> pick(0, 99);
  std::uniform_int_distribution<int> node(0, 4);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<std::uint32_t> any_id(0, 0x7FF);
  const std::uint32_t id = pick(rng) < 85 ? kBases[pick(rng) % 5] + static_cast<std::uint32_t>(node(rng)) : any_id(rng);
  std::array<std::uint8_t, 8> data{};
  for (auto& b : data) b = static_cast<std::uint8_t>(byte(rng));
  const auto length = static_cast<std::size_t>(pick(rng) % 9);
  const int kind = pick(rng);
  if (kind < 5) return can::CanFrame::remote(id, can::IdFormat::standard, length);
  if (kind < 10) return can::CanFrame::data(id, can::IdFormat::extended, std::span(data.data(), length));
  if (kind < 15) return can::CanFrame::fd(id, can::IdFormat::standard, std::span(data.data(), length));
  return can::CanFrame::data(id, can::IdFormat::standard, std::span(data.data(), length));
}

class Robustness : public ::testing::TestWithParam<unsigned> {};

TEST_P(Robustness, RandomFramesNeverCrashOrHangTheMaster) {
  MasterConfig config = test::test_config({1, 2, 3});
  config.lockstep_guard = 20ms;
  MasterBench bench(config, {}, false);
  can::VirtualBus injector(bench.hub().socket_path());
  bench.wait_for_clients(2);
  // Two drives run on top, as in the daemon, reading whatever the random TPDOs say.
  Cia402Drive drive1(bench.master(), canopen::NodeId{1}, {.units = test::test_units()});
  Cia402Drive drive2(bench.master(), canopen::NodeId{2}, {.units = test::test_units()});
  drive1.enable();
  // SDO transfers in flight, so that random SDO responses meet a running client.
  for (std::uint8_t id : {1, 2, 3}) bench.master().sdo_read(*canopen::NodeId::from(id), {0x1000, 0});
  std::mt19937 rng(GetParam());
  constexpr int kFrames = 4000;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < kFrames; ++i) {
    const auto frame = random_frame(rng);
    while (injector.send(frame).status == can::SendStatus::would_block) bench.master().service();
    if (i % 8 == 0) {
      drive1.update();
      drive2.update();
      drive1.set_position(0.1, 1.0);
      bench.master().lockstep_cycle();
      bench.log();
    }
    if (i % 500 == 0) (void)bench.hub().command("error-frame class=crtl crtl=0x04");
  }
  ASSERT_TRUE(bench.serve_until([&] {
    return bench.master().stats().frames_received + bench.master().stats().error_frames >= kFrames;
  }, 10000ms));
  const auto elapsed = std::chrono::steady_clock::now() - start;
  const MasterStats& stats = bench.master().stats();
  EXPECT_GT(stats.malformed_frames, 0u);
  EXPECT_GT(stats.ignored_frames, 0u);
  EXPECT_GT(bench.log().of(EventKind::malformed_frame).size(), 0u);
  EXPECT_GT(bench.log().of(EventKind::emcy).size(), 0u) << "well-formed random EMCYs are reported too";
  EXPECT_LT(elapsed, 60s) << "no hang";
  EXPECT_LE(bench.master().events().size(), bench.master().events().capacity());
  // The master still works: a real SDO exchange through it would now succeed; at least it still sends.
  const auto sent = stats.frames_sent;
  bench.master().lockstep_cycle();
  EXPECT_GT(bench.master().stats().frames_sent, sent);
}

INSTANTIATE_TEST_SUITE_P(Seeds, Robustness, ::testing::Values(1u, 2u, 3u, 20261214u));

TEST(Robustness, AFloodDoesNotKeepServiceFromReturning) {
  MasterConfig config = test::test_config({1});
  config.max_frames_per_service = 64;
  MasterBench bench(config, {}, false);
  can::VirtualBus injector(bench.hub().socket_path());
  bench.wait_for_clients(2);
  const auto emcy = canopen::encode_emcy({.node = canopen::NodeId{1}, .error_code = 0x1000});
  for (int i = 0; i < 500; ++i) {
    while (injector.send(emcy).status == can::SendStatus::would_block) {
    }
  }
  ASSERT_TRUE(bench.serve_until([&] { return bench.master().stats().frames_received >= 500; }));
  EXPECT_GE(bench.master().events().dropped() + bench.master().events().pushed(), 500u);
}

}  // namespace
}  // namespace legbench::master
