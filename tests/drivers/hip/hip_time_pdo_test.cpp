// The hip robot's scenario clock PDO: a golden frame, round trips within one unit, and frames that are
// not it.
#include <legbench/drivers/hip/hip_time_pdo.h>

#include <gtest/gtest.h>

namespace {

using namespace legbench;

TEST(HipTimePdo, GoldenFrame) {
  const can::CanFrame frame = hip::encode_scenario_clock(4, hip::ScenarioClock{1.5, 1.0, -2.0});
  EXPECT_EQ(frame.id(), 0x204u);
  ASSERT_EQ(frame.payload().size(), 8u);
  // 150000 = 0x000249F0, 10000 = 0x2710, -2000 = 0xF830; little-endian.
  const std::uint8_t expected[] = {0xF0, 0x49, 0x02, 0x00, 0x10, 0x27, 0x30, 0xF8};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(frame.payload()[i], expected[i]) << i;
}

TEST(HipTimePdo, RoundTripsWithinOneUnit) {
  for (double tau = 0.0; tau < 20000.0; tau = tau * 1.7 + 0.0123) {
    const hip::ScenarioClock in{tau, 0.4321, 1.234};
    const auto out = hip::decode_scenario_clock(7, hip::encode_scenario_clock(7, in));
    ASSERT_TRUE(out.has_value());
    EXPECT_NEAR(out->tau_s, in.tau_s, hip::kTimeUnit_s / 2 + 1e-12);
    EXPECT_NEAR(out->rate, in.rate, hip::kRateUnit / 2);
    EXPECT_NEAR(out->rate_per_s, in.rate_per_s, hip::kRateChangeUnit_per_s / 2);
  }
}

TEST(HipTimePdo, OtherFramesAreNotIt) {
  const can::CanFrame frame = hip::encode_scenario_clock(4, hip::ScenarioClock{1.0, 1.0, 0.0});
  EXPECT_FALSE(hip::decode_scenario_clock(5, frame).has_value());
  EXPECT_FALSE(hip::decode_scenario_clock(4, can::CanFrame::data(0x204, can::IdFormat::standard, {1, 2, 3})).has_value());
  EXPECT_FALSE(hip::decode_scenario_clock(4, can::CanFrame::remote(0x204, can::IdFormat::standard, 8)).has_value());
  // Out of range values clamp instead of wrapping into nonsense.
  const auto clamped = hip::decode_scenario_clock(4, hip::encode_scenario_clock(4, hip::ScenarioClock{-1.0, 9.0, -99.0}));
  ASSERT_TRUE(clamped.has_value());
  EXPECT_EQ(clamped->tau_s, 0.0);
  EXPECT_NEAR(clamped->rate, 3.2767, 1e-12);
  EXPECT_NEAR(clamped->rate_per_s, -32.768, 1e-12);
}

}  // namespace
