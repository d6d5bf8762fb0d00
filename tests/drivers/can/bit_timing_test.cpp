// Worst-case bit counts against hand-worked values of the formulas in bit_timing.h (and the
// textbook 135/160 bits of 8-byte classic frames), durations at real bit rates, and arbitration
// order by the bus's own rules.

#include <legbench/drivers/can/bit_timing.h>

#include <gtest/gtest.h>

namespace legbench::can {
namespace {

using std::chrono::nanoseconds;

std::vector<std::uint8_t> bytes(std::size_t n) { return std::vector<std::uint8_t>(n, 0xA5); }

TEST(BitTiming, ClassicFramesHaveTheTextbookWorstCase) {
  // 34 + 8s + 13 + floor((33 + 8s) / 4)
  EXPECT_EQ(worst_case_frame_bits(CanFrame::data(0x1, IdFormat::standard, bytes(8))).total(), 135U);
  EXPECT_EQ(worst_case_frame_bits(CanFrame::data(0x1, IdFormat::standard, bytes(0))).total(), 55U);
  EXPECT_EQ(worst_case_frame_bits(CanFrame::data(0x1, IdFormat::standard, bytes(1))).total(), 65U);
  EXPECT_EQ(worst_case_frame_bits(CanFrame::data(0x1, IdFormat::standard, bytes(4))).total(), 95U);
  // 54 + 8s + 13 + floor((53 + 8s) / 4)
  EXPECT_EQ(worst_case_frame_bits(CanFrame::data(0x1, IdFormat::extended, bytes(8))).total(), 160U);
  EXPECT_EQ(worst_case_frame_bits(CanFrame::data(0x1, IdFormat::extended, bytes(0))).total(), 80U);
  EXPECT_EQ(worst_case_frame_bits(CanFrame::data(0x1, IdFormat::standard, bytes(8))).data, 0U);
}

TEST(BitTiming, RemoteFramesCarryNoDataWhateverTheirLength) {
  EXPECT_EQ(worst_case_frame_bits(CanFrame::remote(0x1, IdFormat::standard, 8)).total(), 55U);
  EXPECT_EQ(worst_case_frame_bits(CanFrame::remote(0x1, IdFormat::extended, 8)).total(), 80U);
}

TEST(BitTiming, FdFramesSplitIntoNominalAndDataPhases) {
  // standard, 0 bytes: A = 17, D = 5, stuff floor(21/4) = 5 of which floor(16/4) = 4 nominal;
  // nominal 17 + 4 + 12 = 33; data 5 + 1 + 4 + 17 + 6 + 1 = 34.
  EXPECT_EQ(worst_case_frame_bits(CanFrame::fd(0x1, IdFormat::standard, bytes(0))), (FrameBits{33, 34}));
  // standard, 64 bytes: D = 517, stuff floor(533/4) = 133 (4 nominal), CRC 21, fixed stuff 7;
  // data 517 + 129 + 4 + 21 + 7 + 1 = 679.
  EXPECT_EQ(worst_case_frame_bits(CanFrame::fd(0x1, IdFormat::standard, bytes(64))), (FrameBits{33, 679}));
  // extended, 8 bytes: A = 36, D = 69, stuff floor(104/4) = 26 (floor(35/4) = 8 nominal);
  // nominal 36 + 8 + 12 = 56; data 69 + 18 + 4 + 17 + 6 + 1 = 115.
  EXPECT_EQ(worst_case_frame_bits(CanFrame::fd(0x1, IdFormat::extended, bytes(8))), (FrameBits{56, 115}));
  // 16 bytes still has the 17-bit CRC, 20 bytes the 21-bit one.
  const auto b16 = worst_case_frame_bits(CanFrame::fd(0x1, IdFormat::standard, bytes(16)));
  const auto b20 = worst_case_frame_bits(CanFrame::fd(0x1, IdFormat::standard, bytes(20)));
  EXPECT_EQ(b16.data, 5U + 128 + (149 / 4 - 4) + 4 + 17 + 6 + 1);
  EXPECT_EQ(b20.data, 5U + 160 + (181 / 4 - 4) + 4 + 21 + 7 + 1);
}

TEST(BitTiming, ErrorFramesAreNotTraffic) {
  EXPECT_EQ(worst_case_frame_bits(CanFrame::error(ErrorClass::bus_off)).total(), 0U);
  EXPECT_EQ(frame_duration(CanFrame::error(ErrorClass::bus_off), {}), nanoseconds(0));
}

TEST(BitTiming, DurationIsBitsOverTheRateOfEachPhase) {
  const BitRates rates{.nominal_bps = 1'000'000, .data_bps = 2'000'000};
  EXPECT_EQ(frame_duration(CanFrame::data(0x1, IdFormat::standard, bytes(8)), rates), nanoseconds(135'000));
  EXPECT_EQ(frame_duration(CanFrame::data(0x1, IdFormat::standard, bytes(8)), {.nominal_bps = 500'000}),
            nanoseconds(270'000));
  // BRS: 33 bits at 1 Mbit/s + 679 bits at 2 Mbit/s; without BRS all 712 at the nominal rate.
  EXPECT_EQ(frame_duration(CanFrame::fd(0x1, IdFormat::standard, bytes(64), {.bit_rate_switch = true}), rates),
            nanoseconds(33'000 + 339'500));
  EXPECT_EQ(frame_duration(CanFrame::fd(0x1, IdFormat::standard, bytes(64)), rates), nanoseconds(712'000));
  // Rounded up to whole nanoseconds: 135 bits at 7 Mbit/s are 19285.7 ns.
  EXPECT_EQ(frame_duration(CanFrame::data(0x1, IdFormat::standard, bytes(8)), {.nominal_bps = 7'000'000}),
            nanoseconds(19'286));
}

TEST(BitTiming, LowerIdentifiersWinArbitration) {
  const auto key = [](const CanFrame& frame) { return arbitration_key(frame); };
  const CanFrame standard_100 = CanFrame::data(0x100, IdFormat::standard, {});
  const CanFrame standard_101 = CanFrame::data(0x101, IdFormat::standard, {});
  const CanFrame extended_base_100 = CanFrame::data(0x100U << 18, IdFormat::extended, {});
  const CanFrame extended_base_100_plus = CanFrame::data((0x100U << 18) | 1, IdFormat::extended, {});
  const CanFrame extended_0 = CanFrame::data(0, IdFormat::extended, {});
  EXPECT_LT(key(standard_100), key(standard_101));
  // Same base ID: the standard frame's dominant IDE (and RTR) beat the extended frame's SRR.
  EXPECT_LT(key(standard_100), key(extended_base_100));
  EXPECT_LT(key(extended_base_100), key(standard_101));
  EXPECT_LT(key(extended_base_100), key(extended_base_100_plus));
  EXPECT_LT(key(extended_0), key(CanFrame::data(0x7FF, IdFormat::standard, {})));
  // Data beats remote at the same identifier; FD frames send RRS = 0 there, like data frames.
  EXPECT_LT(key(standard_100), key(CanFrame::remote(0x100, IdFormat::standard)));
  EXPECT_LT(key(CanFrame::remote(0x100, IdFormat::standard)), key(standard_101));
  EXPECT_LT(key(extended_base_100), key(CanFrame::remote(0x100U << 18, IdFormat::extended)));
  EXPECT_EQ(key(standard_100), key(CanFrame::fd(0x100, IdFormat::standard, {})));
}

}  // namespace
}  // namespace legbench::can
