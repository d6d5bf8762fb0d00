// Robustness: the emulator takes whatever the bus brings. Randomized frames (fixed seeds): any
// identifier, kind, length and data, biased toward the identifiers the drives listen to (NMT, SYNC,
// RPDOs, SDO requests, heartbeats), and randomized SDO request sequences on real objects (initiate,
// segments, aborts, in any order). 120k frames in all; no crash, no hang, every answer a well-formed
// frame, and afterwards each drive still serves SDO and obeys NMT.

#include <gtest/gtest.h>

#include <array>
#include <random>

#include <legbench/drivers/canopen/sdo.h>
#include "tests/drivers/emulator/emulator_harness.h"

namespace legbench::emulator {
namespace {

using canopen::CanFrame;
namespace od = canopen::od;

CanFrame random_frame(std::mt19937& rng) {
  static constexpr std::array<std::uint32_t, 12> kIds{0x000, 0x080, 0x201, 0x202, 0x203, 0x301,
                                                      0x601, 0x602, 0x603, 0x77F, 0x701, 0x081};
  std::uniform_int_distribution<int> pick(0, 99);
  std::uniform_int_distribution<int> byte(0, 255);
  const int p = pick(rng);
  std::uint32_t id = 0;
  if (p < 75) {
    id = kIds[static_cast<std::size_t>(pick(rng)) % kIds.size()];
  } else {
    id = static_cast<std::uint32_t>(std::uniform_int_distribution<int>(0, 0x7FF)(rng));
  }
  // SYNCs are 1 in ~30 (each steps the physics: the expensive part).
  if (id == 0x080 && pick(rng) < 60) id = 0x601;
  const std::size_t length = static_cast<std::size_t>(std::uniform_int_distribution<int>(0, 8)(rng));
  std::array<std::uint8_t, 8> data{};
  for (auto& b : data) b = static_cast<std::uint8_t>(byte(rng));
  if (id == 0x000 && pick(rng) < 80) {  // mostly NMT commands that do something, to a node or all
    static constexpr std::array<std::uint8_t, 5> kCommands{0x01, 0x02, 0x80, 0x81, 0x82};
    data[0] = kCommands[static_cast<std::size_t>(pick(rng)) % kCommands.size()];
    data[1] = static_cast<std::uint8_t>(pick(rng) % 4);
    return CanFrame::data(id, can::IdFormat::standard, std::span<const std::uint8_t>(data.data(), 2));
  }
  if (p < 3) return CanFrame::remote(id, can::IdFormat::standard, length);
  if (p < 5) return CanFrame::data(id | 0x10000, can::IdFormat::extended, std::span<const std::uint8_t>(data.data(), length));
  if (p < 6) return CanFrame::fd(id, can::IdFormat::standard, std::span<const std::uint8_t>(data.data(), length));
  return CanFrame::data(id, can::IdFormat::standard, std::span<const std::uint8_t>(data.data(), length));
}

// An SDO request on a real object (or a near miss), with a random command specifier and toggle.
CanFrame random_sdo(std::mt19937& rng) {
  static constexpr std::array<canopen::ObjectAddress, 12> kObjects{{{0x1008, 0},
                                                                    {0x1018, 1},
                                                                    {0x1400, 1},
                                                                    {0x1600, 0},
                                                                    {0x1600, 1},
                                                                    {0x1A00, 0},
                                                                    {0x1800, 2},
                                                                    {0x6040, 0},
                                                                    {0x6060, 0},
                                                                    {0x60C2, 1},
                                                                    {0x1016, 1},
                                                                    {0x2000, 0}}};
  std::uniform_int_distribution<int> byte(0, 255);
  const canopen::ObjectAddress object = kObjects[static_cast<std::size_t>(byte(rng)) % kObjects.size()];
  std::array<std::uint8_t, 8> data{};
  static constexpr std::array<std::uint8_t, 8> kCommands{0x40, 0x23, 0x2B, 0x2F, 0x21, 0x60, 0x70, 0x80};
  data[0] = static_cast<std::uint8_t>(kCommands[static_cast<std::size_t>(byte(rng)) % kCommands.size()] |
                                      (byte(rng) & 0x1F));
  data[1] = static_cast<std::uint8_t>(object.index & 0xFF);
  data[2] = static_cast<std::uint8_t>(object.index >> 8);
  data[3] = object.sub;
  for (std::size_t k = 4; k < 8; ++k) data[k] = static_cast<std::uint8_t>(byte(rng) % 3 == 0 ? 0 : byte(rng));
  const std::uint32_t node = 1 + static_cast<std::uint32_t>(byte(rng) % 3);
  return CanFrame::data(0x600 + node, can::IdFormat::standard, data);
}

void expect_well_formed(const FrameList& out) {
  for (const CanFrame& f : out.frames()) {
    ASSERT_EQ(f.kind(), can::FrameKind::data);
    ASSERT_FALSE(f.is_extended());
    ASSERT_LE(f.length(), 8u);
  }
}

TEST(Robustness, RandomFramesAndSdoSequences) {
  test::ThreeDrives t;
  std::size_t frames = 0;
  std::size_t answers = 0;
  for (const unsigned seed : {1u, 2u, 3u}) {
    std::mt19937 rng(seed);
    for (int k = 0; k < 40000; ++k) {
      const CanFrame frame = (k % 2 == 0) ? random_frame(rng) : random_sdo(rng);
      FrameList out;
      t.emulator.on_frame(frame, std::chrono::nanoseconds::zero(), out);
      t.emulator.on_time(std::chrono::nanoseconds::zero(), out);
      expect_well_formed(out);
      answers += out.size();
      ++frames;
    }
  }
  EXPECT_EQ(frames, 120000u);
  EXPECT_GT(answers, 1000u);  // the drives answered a good part of it (SDO aborts, responses, boot-ups)
  // Still alive: reset every node and talk to it.
  t.wire.nmt_all(canopen::NmtCommand::reset_node);
  for (unsigned n = 1; n <= 3; ++n) {
    const auto node = *canopen::NodeId::from(n);
    EXPECT_EQ(t.wire.read<std::uint32_t>(node, {od::kDeviceType, 0}), 0x00020192u);
  }
  t.bring_up();
}

}  // namespace
}  // namespace legbench::emulator
