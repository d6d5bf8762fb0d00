// The object table: indices, sub-indices and data types as CiA 402-2 and the EPOS4 list them.

#include <legbench/drivers/cia402/objects.h>

#include <gtest/gtest.h>

#include <array>
#include <cstdint>

namespace legbench::cia402 {
namespace {

constexpr std::array kAllObjects{
    object::kErrorCode,
    object::kControlword,
    object::kStatusword,
    object::kQuickStopOptionCode,
    object::kShutdownOptionCode,
    object::kDisableOperationOptionCode,
    object::kHaltOptionCode,
    object::kFaultReactionOptionCode,
    object::kModesOfOperation,
    object::kModesOfOperationDisplay,
    object::kPositionActualValue,
    object::kVelocityActualValue,
    object::kTorqueActualValue,
    object::kCurrentActualValue,
    object::kFollowingErrorActualValue,
    object::kTargetPosition,
    object::kTargetVelocity,
    object::kTargetTorque,
    object::kVelocityOffset,
    object::kTorqueOffset,
    object::kInterpolationTimePeriodValue,
    object::kInterpolationTimeIndex,
    object::kFollowingErrorWindow,
    object::kFollowingErrorTimeOut,
    object::kMaxTorque,
    object::kMotorRatedCurrent,
    object::kMotorRatedTorque,
    object::kMaxMotorSpeed,
    object::kQuickStopDeceleration,
    object::kProfileVelocity,
    object::kProfileAcceleration,
    object::kProfileDeceleration,
    object::kHomeOffset,
    object::kHomingMethod,
    object::kHomingSpeedSwitchSearch,
    object::kHomingSpeedZeroSearch,
    object::kHomingAcceleration,
    object::kSupportedDriveModes,
    epos4::kMotorNominalCurrent,
    epos4::kMotorOutputCurrentLimit,
    epos4::kHomePosition,
    epos4::kHomeOffsetMoveDistance,
    epos4::kCurrentActualAverageValue,
    epos4::kCurrentActualValue,
};

TEST(Objects, EveryAddressOnce) {
  for (std::size_t i = 0; i < kAllObjects.size(); ++i) {
    for (std::size_t j = i + 1; j < kAllObjects.size(); ++j) {
      EXPECT_NE(kAllObjects[i].address, kAllObjects[j].address) << kAllObjects[i].address;
    }
  }
}

TEST(Objects, ProfileObjectsLiveInTheFirstLogicalDevice) {
  for (const ObjectEntry& entry : kAllObjects) {
    const bool profile = entry.address.index >= 0x6000 && entry.address.index <= 0x67FF;
    const bool manufacturer = entry.address.index >= 0x2000 && entry.address.index <= 0x5FFF;
    EXPECT_TRUE(profile || manufacturer) << entry.address;
  }
}

TEST(Objects, DataTypesOfTheCyclicObjects) {
  // What the PDO mapping will carry: 16-bit control and status, 8-bit modes, 32-bit positions and
  // velocities, 16-bit per-mille torques.
  EXPECT_EQ(object::kControlword.type, DataType::unsigned16);
  EXPECT_EQ(object::kStatusword.type, DataType::unsigned16);
  EXPECT_EQ(object::kModesOfOperation.type, DataType::integer8);
  EXPECT_EQ(object::kModesOfOperationDisplay.type, DataType::integer8);
  EXPECT_EQ(object::kPositionActualValue.type, DataType::integer32);
  EXPECT_EQ(object::kVelocityActualValue.type, DataType::integer32);
  EXPECT_EQ(object::kTorqueActualValue.type, DataType::integer16);
  EXPECT_EQ(object::kTargetPosition.type, DataType::integer32);
  EXPECT_EQ(object::kTargetVelocity.type, DataType::integer32);
  EXPECT_EQ(object::kTargetTorque.type, DataType::integer16);
  EXPECT_EQ(object::kVelocityOffset.type, DataType::integer32);
  EXPECT_EQ(object::kTorqueOffset.type, DataType::integer16);
  EXPECT_EQ(epos4::kCurrentActualValue.type, DataType::integer32);
  EXPECT_EQ(object::kQuickStopOptionCode.type, DataType::integer16);
  EXPECT_EQ((object::kInterpolationTimePeriodValue.address), (canopen::ObjectAddress{0x60C2, 1}));
  EXPECT_EQ((object::kInterpolationTimeIndex.address), (canopen::ObjectAddress{0x60C2, 2}));
  EXPECT_EQ(object::kInterpolationTimeIndex.type, DataType::integer8);
  EXPECT_EQ((epos4::kCurrentActualValue.address), (canopen::ObjectAddress{0x30D1, 2}));
}

TEST(Objects, SizesOfTheDataTypes) {
  EXPECT_EQ(size_in_bytes(DataType::integer8), 1u);
  EXPECT_EQ(size_in_bytes(DataType::unsigned16), 2u);
  EXPECT_EQ(size_in_bytes(DataType::integer32), 4u);
  EXPECT_TRUE(is_signed(DataType::integer16));
  EXPECT_FALSE(is_signed(DataType::unsigned32));
  static_assert(kDataTypeOf<std::int32_t> == DataType::integer32);
  static_assert(kDataTypeOf<std::uint16_t> == DataType::unsigned16);
  static_assert(kDataTypeOf<std::int8_t> == DataType::integer8);
}

}  // namespace
}  // namespace legbench::cia402
