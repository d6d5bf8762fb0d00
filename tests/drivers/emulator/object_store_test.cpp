// The emulated drive's object dictionary over SDO, by frames through a real SdoClient: identity and
// device objects, and every CiA 301 abort code the store answers with (ObjectStore, object_store.h).

#include <legbench/drivers/emulator/object_store.h>

#include <gtest/gtest.h>

#include <string>

#include <legbench/drivers/canopen/object_dictionary.h>
#include <legbench/drivers/cia402/objects.h>
#include "tests/drivers/emulator/emulator_harness.h"

namespace legbench::emulator {
namespace {

using test::SingleDrive;
namespace od = canopen::od;
namespace object = cia402::object;
constexpr canopen::NodeId kNode = 5;

TEST(ObjectStoreSdo, IdentityAndDeviceObjects) {
  SingleDrive d(kNode);
  EXPECT_EQ(d.wire.read<std::uint32_t>(kNode, {od::kDeviceType, 0}), 0x00020192u);
  EXPECT_EQ(d.wire.read<std::uint8_t>(kNode, {od::kErrorRegister, 0}), 0u);
  EXPECT_EQ(d.wire.read<std::uint32_t>(kNode, {od::kCobIdSync, 0}), 0x80u);
  EXPECT_EQ(d.wire.read<std::uint32_t>(kNode, {od::kCobIdEmcy, 0}), 0x85u);
  EXPECT_EQ(d.wire.read<std::uint8_t>(kNode, {od::kConsumerHeartbeatTime, 0}), 1u);
  EXPECT_EQ(d.wire.read<std::uint16_t>(kNode, {od::kProducerHeartbeatTime, 0}), 0u);
  EXPECT_EQ(d.wire.read<std::uint32_t>(kNode, {od::kIdentity, od::kIdentityVendorId}), 0x000000FBu);
  EXPECT_EQ(d.wire.read<std::uint32_t>(kNode, {od::kIdentity, od::kIdentitySerialNumber}), 5u);
  // 1008h is longer than 4 bytes: a segmented upload.
  const test::SdoOutcome name = d.wire.upload(kNode, {od::kManufacturerDeviceName, 0});
  ASSERT_TRUE(name.ok);
  EXPECT_EQ(std::string(name.data.begin(), name.data.end()), kDeviceName);
  EXPECT_EQ(d.wire.read<std::uint32_t>(kNode, object::kSupportedDriveModes.address),
            cia402::supported_drive_modes_bit(cia402::Mode::homing) |
                cia402::supported_drive_modes_bit(cia402::Mode::cyclic_sync_position) |
                cia402::supported_drive_modes_bit(cia402::Mode::cyclic_sync_velocity) |
                cia402::supported_drive_modes_bit(cia402::Mode::cyclic_sync_torque));
  EXPECT_EQ(d.wire.read<std::uint8_t>(kNode, object::kInterpolationTimePeriodValue.address), 2u);
  EXPECT_EQ(d.wire.read<std::int8_t>(kNode, object::kInterpolationTimeIndex.address), -3);
  EXPECT_EQ(d.wire.read<std::uint32_t>(kNode, object::kMotorRatedTorque.address), 120u);  // mNm, drives.yaml
}

TEST(ObjectStoreSdo, AbortCodes) {
  SingleDrive d(kNode);
  auto& w = d.wire;
  EXPECT_EQ(w.upload(kNode, {0x2FFF, 0}).abort, AbortCode::object_does_not_exist);
  EXPECT_EQ(w.upload(kNode, {od::kIdentity, 9}).abort, AbortCode::sub_index_does_not_exist);
  EXPECT_EQ(w.upload(kNode, {0x1400, 4}).abort, AbortCode::sub_index_does_not_exist);  // reserved sub 4
  EXPECT_EQ(w.write<std::uint32_t>(kNode, {od::kIdentity, od::kIdentityVendorId}, 1).abort,
            AbortCode::write_of_read_only);                                                           // const
  EXPECT_EQ(w.write<std::uint16_t>(kNode, object::kStatusword.address, 1).abort, AbortCode::write_of_read_only);
  EXPECT_EQ(w.write<std::int32_t>(kNode, object::kPositionActualValue.address, 1).abort, AbortCode::write_of_read_only);
  // Lengths: a 32-bit value for the 16-bit controlword, an 8-bit one for it.
  EXPECT_EQ(w.write<std::uint32_t>(kNode, object::kControlword.address, 0x00010006).abort, AbortCode::length_too_high);
  EXPECT_EQ(w.write<std::uint8_t>(kNode, object::kControlword.address, 6).abort, AbortCode::length_too_low);
  // Range: 605Ah takes 0..8.
  EXPECT_EQ(w.write<std::int16_t>(kNode, object::kQuickStopOptionCode.address, 9).abort, AbortCode::value_too_high);
  EXPECT_EQ(w.write<std::int16_t>(kNode, object::kQuickStopOptionCode.address, -1).abort, AbortCode::value_too_low);
  EXPECT_TRUE(w.write<std::int16_t>(kNode, object::kQuickStopOptionCode.address, 6).ok);
  EXPECT_EQ(w.read<std::int16_t>(kNode, object::kQuickStopOptionCode.address), 6);
  // A mode the drive does not have (pp): the hook refuses it.
  EXPECT_EQ(w.write<std::int8_t>(kNode, object::kModesOfOperation.address, 1).abort, AbortCode::value_range_exceeded);
  EXPECT_TRUE(w.write<std::int8_t>(kNode, object::kModesOfOperation.address, 8).ok);
  EXPECT_EQ(w.read<std::int8_t>(kNode, object::kModesOfOperationDisplay.address), 8);
  // A segmented download to a read-only object is refused at its start (check_write).
  const std::vector<std::uint8_t> long_text(12, 'x');
  EXPECT_EQ(w.download(kNode, {od::kManufacturerDeviceName, 0}, long_text).abort, AbortCode::write_of_read_only);
}

TEST(ObjectStore, WriteOnlyAndHooksAndDefaults) {
  ObjectStore store;
  store.add({0x2000, 0}, ObjectType::unsigned16, Access::wo, 7);
  store.add({0x2001, 0}, ObjectType::integer8, Access::rw, -3, Mappable::rpdo, Range{-5, 5});
  store.freeze_defaults();
  EXPECT_EQ(store.read({0x2000, 0}).error(), AbortCode::read_of_write_only);
  int calls = 0;
  store.set_hook(0x2001, [&calls](ObjectAddress, std::int64_t value) -> canopen::Result<void, AbortCode> {
    ++calls;
    if (value == 4) return canopen::fail(AbortCode::value_range_exceeded);
    return {};
  });
  EXPECT_EQ(store.write_value({0x2001, 0}, 4).error(), AbortCode::value_range_exceeded);
  EXPECT_EQ(store.get({0x2001, 0}), -3);
  EXPECT_TRUE(store.write_value({0x2001, 0}, 2).has_value());
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(store.write_value({0x2001, 0}, 6).error(), AbortCode::value_too_high);  // range before the hook
  EXPECT_EQ(calls, 2);
  // An unindicated expedited download brings 4 bytes: zero padding is taken, anything else is too long.
  const std::array<std::uint8_t, 4> padded{0xFF, 0, 0, 0};
  EXPECT_TRUE(store.write({0x2001, 0}, padded).has_value());  // 0xFF: -1 as an INTEGER8
  EXPECT_EQ(store.get({0x2001, 0}), -1);
  const std::array<std::uint8_t, 4> too_long{1, 1, 0, 0};
  EXPECT_EQ(store.write({0x2001, 0}, too_long).error(), AbortCode::length_too_high);
  store.restore_defaults(0x2000, 0x2FFF);
  EXPECT_EQ(store.get({0x2001, 0}), -3);
  EXPECT_EQ(store.mapping_type({0x2001, 0}, canopen::PdoDirection::receive, 8).value(), canopen::PdoValueType::i8);
  EXPECT_EQ(store.mapping_type({0x2001, 0}, canopen::PdoDirection::transmit, 8).error(),
            AbortCode::object_cannot_be_mapped);
  EXPECT_EQ(store.mapping_type({0x2001, 0}, canopen::PdoDirection::receive, 16).error(),
            AbortCode::object_cannot_be_mapped);
}

}  // namespace
}  // namespace legbench::emulator
