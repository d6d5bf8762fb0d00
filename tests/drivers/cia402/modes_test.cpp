// Modes of operation, their set-point objects, 6502h, and the 60C2h interpolation period.

#include <legbench/drivers/cia402/modes.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <ostream>
#include <vector>

namespace legbench::cia402 {

void PrintTo(const InterpolationPeriod& period, std::ostream* out) {
  *out << "{value " << +period.value << ", index " << +period.index << "}";
}
void PrintTo(const ObjectEntry& entry, std::ostream* out) { *out << entry.address; }

namespace {

using namespace std::chrono_literals;

std::vector<ObjectEntry> set_points(Mode mode) {
  const auto objects = set_point_objects(mode);
  return {objects.begin(), objects.end()};
}

TEST(Modes, ValuesOf6060h) {
  EXPECT_EQ(static_cast<int>(Mode::profile_position), 1);
  EXPECT_EQ(static_cast<int>(Mode::profile_velocity), 3);
  EXPECT_EQ(static_cast<int>(Mode::homing), 6);
  EXPECT_EQ(static_cast<int>(Mode::cyclic_sync_position), 8);
  EXPECT_EQ(static_cast<int>(Mode::cyclic_sync_velocity), 9);
  EXPECT_EQ(static_cast<int>(Mode::cyclic_sync_torque), 10);
  EXPECT_EQ(mode_from_raw(8), Mode::cyclic_sync_position);
  EXPECT_EQ(mode_from_raw(5), std::nullopt);   // reserved
  EXPECT_EQ(mode_from_raw(-1), std::nullopt);  // manufacturer-specific
  EXPECT_TRUE(is_cyclic_synchronous(Mode::cyclic_sync_torque));
  EXPECT_FALSE(is_cyclic_synchronous(Mode::profile_position));
}

TEST(Modes, SetPointObjectsPerMode) {
  // csp: target position, with velocity and torque feed-forward.
  EXPECT_EQ(set_points(Mode::cyclic_sync_position),
            (std::vector<ObjectEntry>{object::kTargetPosition, object::kVelocityOffset,
                                      object::kTorqueOffset}));
  EXPECT_EQ(set_points(Mode::cyclic_sync_velocity),
            (std::vector<ObjectEntry>{object::kTargetVelocity, object::kVelocityOffset,
                                      object::kTorqueOffset}));
  EXPECT_EQ(set_points(Mode::cyclic_sync_torque),
            (std::vector<ObjectEntry>{object::kTargetTorque, object::kTorqueOffset}));
  EXPECT_EQ(set_points(Mode::profile_position), (std::vector<ObjectEntry>{object::kTargetPosition}));
  EXPECT_EQ(set_points(Mode::profile_velocity), (std::vector<ObjectEntry>{object::kTargetVelocity}));
  EXPECT_TRUE(set_points(Mode::homing).empty());
  EXPECT_TRUE(set_points(Mode::no_mode).empty());

  EXPECT_EQ(object::kTargetPosition.address, (canopen::ObjectAddress{0x607A, 0}));
  EXPECT_EQ(object::kTargetPosition.type, DataType::integer32);
  EXPECT_EQ(object::kVelocityOffset.address, (canopen::ObjectAddress{0x60B1, 0}));
  EXPECT_EQ(object::kTorqueOffset.address, (canopen::ObjectAddress{0x60B2, 0}));
  EXPECT_EQ(object::kTorqueOffset.type, DataType::integer16);
}

TEST(Modes, SupportedDriveModesBits) {
  // A drive with pp, pv, hm, csp, csv and cst (the EPOS4's set): bits 0, 2, 5, 7, 8, 9.
  std::uint32_t supported = 0;
  for (const Mode mode : {Mode::profile_position, Mode::profile_velocity, Mode::homing,
                          Mode::cyclic_sync_position, Mode::cyclic_sync_velocity, Mode::cyclic_sync_torque}) {
    supported |= supported_drive_modes_bit(mode);
  }
  EXPECT_EQ(supported, 0x000003A5u);
  EXPECT_TRUE(supports(supported, Mode::cyclic_sync_position));
  EXPECT_FALSE(supports(supported, Mode::profile_torque));
  EXPECT_FALSE(supports(supported, Mode::interpolated_position));
  EXPECT_FALSE(supports(0xFFFFFFFFu, Mode::no_mode));
}

TEST(InterpolationPeriod, MillisecondsWithIndexMinus3) {
  EXPECT_EQ(encode_interpolation_period(1ms), (InterpolationPeriod{1, -3}));
  EXPECT_EQ(encode_interpolation_period(2ms), (InterpolationPeriod{2, -3}));  // SYNC 2 ms, 500 Hz
  EXPECT_EQ(encode_interpolation_period(10ms), (InterpolationPeriod{10, -3}));  // not {1, -2}
  EXPECT_EQ(encode_interpolation_period(250ms), (InterpolationPeriod{250, -3}));
  EXPECT_EQ(encode_interpolation_period(2000us), (InterpolationPeriod{2, -3}));
}

TEST(InterpolationPeriod, OtherPeriodsWithTheCoarsestExactIndex) {
  EXPECT_EQ(encode_interpolation_period(500us), (InterpolationPeriod{5, -4}));
  EXPECT_EQ(encode_interpolation_period(2500us), (InterpolationPeriod{25, -4}));
  EXPECT_EQ(encode_interpolation_period(125us), (InterpolationPeriod{125, -6}));
  EXPECT_EQ(encode_interpolation_period(1s), (InterpolationPeriod{1, 0}));
  EXPECT_EQ(encode_interpolation_period(1ns), (InterpolationPeriod{1, -9}));
}

TEST(InterpolationPeriod, UnrepresentablePeriods) {
  EXPECT_EQ(encode_interpolation_period(0ms), std::nullopt);
  EXPECT_EQ(encode_interpolation_period(-2ms), std::nullopt);
  EXPECT_EQ(encode_interpolation_period(256ms), std::nullopt);    // 256 > 255, 25.6 not whole
  EXPECT_EQ(encode_interpolation_period(1001us), std::nullopt);   // 1001 > 255 at every exact index
}

TEST(InterpolationPeriod, DecodesBack) {
  for (const std::chrono::nanoseconds period : {std::chrono::nanoseconds{1ms}, std::chrono::nanoseconds{2ms},
                                                std::chrono::nanoseconds{500us}, std::chrono::nanoseconds{1s},
                                                std::chrono::nanoseconds{125us}}) {
    const auto coded = encode_interpolation_period(period);
    ASSERT_TRUE(coded.has_value()) << period.count();
    EXPECT_EQ(decode_interpolation_period(*coded), period);
  }
  EXPECT_EQ(decode_interpolation_period({2, -3}), std::chrono::nanoseconds{2ms});
  EXPECT_EQ(decode_interpolation_period({1, -10}), std::nullopt);
  EXPECT_EQ(decode_interpolation_period({1, 3}), std::nullopt);
  static_assert(encode_interpolation_period(2ms) == InterpolationPeriod{2, -3});
}

}  // namespace
}  // namespace legbench::cia402
