// EmulatedDrive (emulated_drive.h): its object dictionary (what a factory-fresh EPOS4-like drive
// holds), the hooks that check SDO writes, and the CiA 301 rules for PDO parameters and mappings.

#include <legbench/drivers/emulator/emulated_drive.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <legbench/drivers/canopen/emcy.h>
#include <legbench/drivers/canopen/sync.h>
#include <legbench/drivers/cia402/homing.h>
#include <legbench/drivers/cia402/objects.h>

namespace legbench::emulator {

using canopen::AbortCode;
using canopen::fail;
using canopen::NmtState;
using canopen::PdoDirection;
using canopen::Result;
using std::chrono::nanoseconds;
namespace object = cia402::object;
namespace epos4 = cia402::epos4;
namespace od = canopen::od;

namespace {

constexpr std::uint8_t kRpdoCommunicationHighestSub = canopen::kPdoEventTimerSub;  // 1400h:00 = 5
constexpr std::uint8_t kTpdoCommunicationHighestSub = canopen::kPdoSyncStartSub;   // 1800h:00 = 6
constexpr std::uint8_t kInterpolationHighestSub = 2;
constexpr std::uint8_t kCurrentActualHighestSub = 2;
constexpr std::uint8_t kMotorDataHighestSub = 2;  // 3001h: :01 nominal current, :02 output current limit (mA)
// The thermal model's default ambient (motor_model.h, MotorThermalData): 3201h before the first period.
constexpr double kEmulatedAmbient_C = 25.0;

constexpr std::uint8_t kIdentityHighestSub = od::kIdentitySerialNumber;
constexpr std::uint8_t kConsumerHeartbeatEntries = 1;
constexpr std::int64_t kQuickStopOptionMax = 8;

constexpr std::array<cia402::Mode, 4> kSupportedModes{cia402::Mode::homing, cia402::Mode::cyclic_sync_position,
                                                      cia402::Mode::cyclic_sync_velocity,
                                                      cia402::Mode::cyclic_sync_torque};

std::uint32_t supported_modes_bits() {
  std::uint32_t bits = 0;
  for (cia402::Mode mode : kSupportedModes) bits |= cia402::supported_drive_modes_bit(mode);
  return bits;
}

std::uint32_t mapping_value(const cia402::ObjectEntry& entry) {
  return canopen::PdoMappingEntry{entry.address, static_cast<std::uint8_t>(cia402::size_in_bytes(entry.type) * 8)}
      .to_u32();
}

std::uint16_t comm_index(PdoDirection direction, unsigned n) {
  return static_cast<std::uint16_t>(
      (direction == PdoDirection::receive ? od::kRpdoCommunicationBase : od::kTpdoCommunicationBase) + n);
}
std::uint16_t map_index(PdoDirection direction, unsigned n) {
  return static_cast<std::uint16_t>((direction == PdoDirection::receive ? od::kRpdoMappingBase : od::kTpdoMappingBase) +
                                    n);
}

constexpr std::array<std::uint32_t, kPdoCount> kRpdoCobBases{canopen::kCobIdRpdo1Base, canopen::kCobIdRpdo2Base,
                                                              canopen::kCobIdRpdo3Base, canopen::kCobIdRpdo4Base};
constexpr std::array<std::uint32_t, kPdoCount> kTpdoCobBases{canopen::kCobIdTpdo1Base, canopen::kCobIdTpdo2Base,
                                                              canopen::kCobIdTpdo3Base, canopen::kCobIdTpdo4Base};

}  // namespace

// ------------------------------------------------------------------------------ object dictionary

void EmulatedDrive::build_object_dictionary() {
  ObjectStore& s = store_;
  const std::uint8_t node = config_.node.value();
  using enum Access;
  // --- Communication profile (CiA 301) ---
  s.add(drive_object::kDeviceType, ObjectType::unsigned32, constant, kDeviceTypeServoDrive);
  s.add(drive_object::kErrorRegister, ObjectType::unsigned8, ro, 0, Mappable::tpdo);
  s.add(drive_object::kCobIdSync, ObjectType::unsigned32, rw, canopen::kCobIdSync);
  s.add_string(drive_object::kDeviceName, constant, std::string(kDeviceName));
  s.add(drive_object::kCobIdEmcy, ObjectType::unsigned32, rw, canopen::kCobIdEmcyBase + node);
  s.add({od::kConsumerHeartbeatTime, od::kHighestSubIndex}, ObjectType::unsigned8, ro, kConsumerHeartbeatEntries);
  s.add(drive_object::kConsumerHeartbeat1, ObjectType::unsigned32, rw, 0);
  s.add(drive_object::kProducerHeartbeat, ObjectType::unsigned16, rw, 0);
  s.add({od::kIdentity, od::kHighestSubIndex}, ObjectType::unsigned8, constant, kIdentityHighestSub);
  s.add({od::kIdentity, od::kIdentityVendorId}, ObjectType::unsigned32, constant, kMaxonVendorId);
  s.add({od::kIdentity, od::kIdentityProductCode}, ObjectType::unsigned32, constant, kEmulatedProductCode);
  s.add({od::kIdentity, od::kIdentityRevisionNumber}, ObjectType::unsigned32, constant, kEmulatedRevision);
  s.add({od::kIdentity, od::kIdentitySerialNumber}, ObjectType::unsigned32, constant, node);

  // --- PDO records: the factory PDOs (see the header) ---
  const std::array<std::array<const cia402::ObjectEntry*, 2>, kPdoCount> rpdo_maps{{
      {&object::kControlword, nullptr},
      {&object::kControlword, &object::kModesOfOperation},
      {&object::kControlword, &object::kTargetPosition},
      {&object::kControlword, &object::kTargetVelocity},
  }};
  const std::array<std::array<const cia402::ObjectEntry*, 2>, kPdoCount> tpdo_maps{{
      {&object::kStatusword, nullptr},
      {&object::kStatusword, &object::kModesOfOperationDisplay},
      {&object::kStatusword, &object::kPositionActualValue},
      {&object::kStatusword, &object::kVelocityActualValue},
  }};
  for (unsigned n = 0; n < kPdoCount; ++n) {
    for (const PdoDirection direction : {PdoDirection::receive, PdoDirection::transmit}) {
      const bool rx = direction == PdoDirection::receive;
      const std::uint16_t comm = comm_index(direction, n);
      const std::uint16_t map = map_index(direction, n);
      s.add({comm, od::kHighestSubIndex}, ObjectType::unsigned8, ro,
            rx ? kRpdoCommunicationHighestSub : kTpdoCommunicationHighestSub);
      const std::uint32_t cob = (rx ? kRpdoCobBases[n] : kTpdoCobBases[n]) + node;
      s.add({comm, canopen::kPdoCobIdSub}, ObjectType::unsigned32, rw, rx ? cob : (cob | canopen::kPdoCobIdNoRtrBit));
      s.add({comm, canopen::kPdoTransmissionTypeSub}, ObjectType::unsigned8, rw, canopen::kPdoEventProfile);
      s.add({comm, canopen::kPdoInhibitTimeSub}, ObjectType::unsigned16, rw, 0);
      s.add({comm, canopen::kPdoEventTimerSub}, ObjectType::unsigned16, rw, 0);
      if (!rx) s.add({comm, canopen::kPdoSyncStartSub}, ObjectType::unsigned8, rw, 0);
      const auto& entries = rx ? rpdo_maps[n] : tpdo_maps[n];
      const std::uint8_t count = entries[1] != nullptr ? 2 : 1;
      s.add({map, canopen::kPdoMappingCountSub}, ObjectType::unsigned8, rw, count);
      for (std::uint8_t k = 0; k < canopen::kPdoMaxEntries; ++k) {
        const std::uint32_t value = k < count ? mapping_value(*entries[k]) : 0;
        s.add({map, static_cast<std::uint8_t>(k + 1)}, ObjectType::unsigned32, rw, value);
      }
    }
  }

  // --- Drive profile (CiA 402) and EPOS4 objects ---
  const cia402::DriveUnits& u = config_.units;
  s.add(object::kErrorCode, ro, 0, Mappable::tpdo);
  s.add(object::kControlword, rw, 0, Mappable::rpdo);
  s.add(object::kStatusword, ro, 0, Mappable::tpdo);
  s.add(object::kQuickStopOptionCode, rw, static_cast<std::int64_t>(cia402::kEpos4DefaultQuickStopOption),
        Mappable::no, Range{0, kQuickStopOptionMax});
  s.add(object::kModesOfOperation, rw, 0, Mappable::rpdo);
  s.add(object::kModesOfOperationDisplay, ro, 0, Mappable::tpdo);
  s.add(object::kSupportedDriveModes, constant, supported_modes_bits());
  s.add(object::kPositionActualValue, ro, 0, Mappable::tpdo);
  s.add(object::kVelocityActualValue, ro, 0, Mappable::tpdo);
  s.add(object::kTorqueActualValue, ro, 0, Mappable::tpdo);
  s.add(object::kCurrentActualValue, ro, 0, Mappable::tpdo);
  s.add(object::kTargetPosition, rw, 0, Mappable::both);
  s.add(object::kTargetVelocity, rw, 0, Mappable::both);
  s.add(object::kTargetTorque, rw, 0, Mappable::both);
  s.add(object::kVelocityOffset, rw, 0, Mappable::both);
  s.add(object::kTorqueOffset, rw, 0, Mappable::both);
  s.add({object::kInterpolationTimePeriodValue.address.index, od::kHighestSubIndex}, ObjectType::unsigned8, ro,
        kInterpolationHighestSub);
  const auto period = cia402::encode_interpolation_period(config_.interpolation_period)
                          .value_or(cia402::InterpolationPeriod{2, cia402::kMillisecondIndex});
  s.add(object::kInterpolationTimePeriodValue, rw, period.value);
  s.add(object::kInterpolationTimeIndex, rw, period.index);
  s.add(object::kFollowingErrorWindow, rw, config_.following_error.window_increments);
  s.add(object::kFollowingErrorTimeOut, rw, config_.following_error.timeout_ms);
  s.add(object::kMaxTorque, rw, kMaxTorqueUnlimited, Mappable::rpdo);
  s.add({cia402::epos4::kMotorNominalCurrent.address.index, od::kHighestSubIndex}, ObjectType::unsigned8, ro,
        kMotorDataHighestSub);
  s.add(cia402::epos4::kMotorNominalCurrent, rw, config_.rated_current_mA);
  s.add(cia402::epos4::kMotorOutputCurrentLimit, rw, config_.output_current_limit_mA);
  s.add(object::kMaxMotorSpeed, rw, config_.max_motor_speed);
  s.add(object::kMotorRatedTorque, ro, static_cast<std::int64_t>(u.rated_torque_Nm * 1000.0 + 0.5));  // mNm
  s.add(object::kHomingMethod, rw, cia402::kHomingOnCurrentPosition);
  s.add(epos4::kHomePosition, rw, 0);
  s.add({epos4::kCurrentActualAverageValue.address.index, od::kHighestSubIndex}, ObjectType::unsigned8, ro,
        kCurrentActualHighestSub);
  s.add(epos4::kCurrentActualAverageValue, ro, 0, Mappable::tpdo);
  s.add(epos4::kCurrentActualValue, ro, 0, Mappable::tpdo);
  s.add(object::kFollowingErrorActualValue, ro, 0, Mappable::tpdo);
  // 3201h: the winding follows the axis' thermal model (sync_end); the power stage is not modelled and
  // reads the thermal model's ambient, where an EPOS4 at a prosthesis' currents stays near.
  s.add({epos4::kTemperatureIndex, od::kHighestSubIndex}, ObjectType::unsigned8, ro, epos4::kTemperatureHighestSub);
  s.add(epos4::kPowerStageTemperature, ro, temperature_to_drive(kEmulatedAmbient_C), Mappable::tpdo);
  s.add(epos4::kMotorTemperature, ro, temperature_to_drive(kEmulatedAmbient_C), Mappable::tpdo);
  s.freeze_defaults();
}

void EmulatedDrive::install_hooks() {
  ObjectStore& s = store_;
  s.set_hook(object::kControlword.address.index, [this](ObjectAddress, std::int64_t value) {
    return on_controlword(static_cast<std::uint16_t>(value));
  });
  s.set_hook(object::kModesOfOperation.address.index, [this](ObjectAddress, std::int64_t value) -> Result<void, AbortCode> {
    const auto mode = cia402::mode_from_raw(static_cast<std::int8_t>(value));
    if (!mode || !cia402::supports(supported_modes_bits(), *mode)) return fail(AbortCode::value_range_exceeded);
    // The EPOS4 switches at once; the display follows (the master waits for it).
    if (static_cast<std::int64_t>(store_.get(slots_.mode_display)) != value) {
      homing_done_ = false;
      homing_error_ = false;
    }
    store_.set(slots_.mode_display, value);
    update_statusword();
    return {};
  });
  s.set_hook(od::kProducerHeartbeatTime, [this](ObjectAddress, std::int64_t value) -> Result<void, AbortCode> {
    producer_.set_period(std::chrono::milliseconds(value));
    return {};
  });
  s.set_hook(od::kConsumerHeartbeatTime, [this](ObjectAddress, std::int64_t value) -> Result<void, AbortCode> {
    const auto entry = static_cast<std::uint32_t>(value);
    const unsigned producer = (entry >> od::kConsumerHeartbeatNodeShift) & od::kConsumerHeartbeatNodeMask;
    const auto time = std::chrono::milliseconds(entry & od::kConsumerHeartbeatTimeMask);
    const auto node = canopen::NodeId::from(producer);
    if (entry != 0 && !node) return fail(AbortCode::value_range_exceeded);
    if (node && time.count() > 0) {
      // Watched from now, not from the first heartbeat heard: a drive configured to watch a master it
      // never hears faults (8130h) too, so no phase of a run goes unwatched.
      consumer_.emplace(*node, time);
      consumer_->watch_from(now_);
    } else {
      consumer_.reset();
    }
    return {};
  });
  s.set_hook(object::kInterpolationTimePeriodValue.address.index,
             [this](ObjectAddress address, std::int64_t value) -> Result<void, AbortCode> {
               cia402::InterpolationPeriod coded{
                   static_cast<std::uint8_t>(store_.get(object::kInterpolationTimePeriodValue.address)),
                   static_cast<std::int8_t>(store_.get(object::kInterpolationTimeIndex.address))};
               if (address == object::kInterpolationTimePeriodValue.address) coded.value = static_cast<std::uint8_t>(value);
               if (address == object::kInterpolationTimeIndex.address) coded.index = static_cast<std::int8_t>(value);
               if (address.sub == od::kHighestSubIndex) return fail(AbortCode::write_of_read_only);
               // Value then index may pass through odd periods; only a period that codes nothing is refused.
               if (!cia402::decode_interpolation_period(coded)) return fail(AbortCode::value_range_exceeded);
               return {};
             });
  for (unsigned n = 0; n < kPdoCount; ++n) {
    for (const PdoDirection direction : {PdoDirection::receive, PdoDirection::transmit}) {
      s.set_hook(comm_index(direction, n), [this, direction](ObjectAddress address, std::int64_t value) {
        return on_pdo_communication(direction, address, value);
      });
      s.set_hook(map_index(direction, n), [this, direction](ObjectAddress address, std::int64_t value) {
        return on_pdo_mapping(direction, address, value);
      });
    }
  }
}

bool EmulatedDrive::pdo_valid(PdoDirection direction, unsigned n) const {
  const auto cob = static_cast<std::uint32_t>(store_.get(ObjectAddress{comm_index(direction, n), canopen::kPdoCobIdSub}));
  return (cob & canopen::kPdoCobIdInvalidBit) == 0;
}

Result<void, AbortCode> EmulatedDrive::on_pdo_communication(PdoDirection direction, ObjectAddress address,
                                                            std::int64_t value) {
  const unsigned n = address.index - comm_index(direction, 0);
  const bool valid = pdo_valid(direction, n);
  switch (address.sub) {
    case canopen::kPdoCobIdSub: {
      const auto next = static_cast<std::uint32_t>(value);
      if ((next & canopen::kPdoCobIdExtendedBit) != 0) return fail(AbortCode::value_range_exceeded);
      const auto old = static_cast<std::uint32_t>(store_.get(address));
      const bool next_valid = (next & canopen::kPdoCobIdInvalidBit) == 0;
      if (valid && next_valid && (next & canopen::kPdoCobIdCanIdMask) != (old & canopen::kPdoCobIdCanIdMask)) {
        return fail(AbortCode::value_range_exceeded);  // CiA 301: the CAN-ID of a valid PDO is fixed
      }
      if (next_valid && (next & canopen::kPdoCobIdCanIdMask) > can::kStandardIdMask) {
        return fail(AbortCode::value_range_exceeded);
      }
      break;
    }
    case canopen::kPdoTransmissionTypeSub: {
      if (valid) return fail(AbortCode::data_not_stored_device_state);
      const auto type = static_cast<std::uint8_t>(value);
      if (canopen::is_reserved_transmission_type(type)) return fail(AbortCode::value_range_exceeded);
      if (direction == PdoDirection::receive &&
          (type == canopen::kPdoRtrOnlySynchronous || type == canopen::kPdoRtrOnlyEvent)) {
        return fail(AbortCode::value_range_exceeded);
      }
      break;
    }
    case canopen::kPdoInhibitTimeSub:
      if (valid) return fail(AbortCode::data_not_stored_device_state);
      break;
    default:
      break;  // event timer (any time, CiA 301), SYNC start value
  }
  pdos_dirty_ = true;
  return {};
}

Result<void, AbortCode> EmulatedDrive::on_pdo_mapping(PdoDirection direction, ObjectAddress address, std::int64_t value) {
  const unsigned n = address.index - map_index(direction, 0);
  if (pdo_valid(direction, n)) return fail(AbortCode::data_not_stored_device_state);
  const ObjectAddress count_address{address.index, canopen::kPdoMappingCountSub};
  if (address.sub != canopen::kPdoMappingCountSub) {
    if (store_.get(count_address) != 0) return fail(AbortCode::unsupported_access);
    const auto entry = canopen::PdoMappingEntry::from_u32(static_cast<std::uint32_t>(value));
    if (value != 0) {
      const auto type = store_.mapping_type(entry.object, direction, entry.bit_length);
      if (!type) return fail(type.error());
    }
    pdos_dirty_ = true;
    return {};
  }
  const auto count = static_cast<std::size_t>(value);
  if (count > canopen::kPdoMaxEntries) return fail(AbortCode::mapping_exceeds_pdo_length);
  std::array<canopen::PdoMappingEntry, canopen::kPdoMaxEntries> entries{};
  for (std::size_t k = 0; k < count; ++k) {
    entries[k] = canopen::PdoMappingEntry::from_u32(
        static_cast<std::uint32_t>(store_.get(ObjectAddress{address.index, static_cast<std::uint8_t>(k + 1)})));
  }
  const auto checked = canopen::validate_mapping(std::span(entries.data(), count));
  if (!checked) {
    const canopen::PdoErrorKind kind = checked.error().kind;
    return fail(kind == canopen::PdoErrorKind::too_many_bits || kind == canopen::PdoErrorKind::too_many_entries
                    ? AbortCode::mapping_exceeds_pdo_length
                    : AbortCode::object_cannot_be_mapped);
  }
  for (std::size_t k = 0; k < count; ++k) {
    const auto type = store_.mapping_type(entries[k].object, direction, entries[k].bit_length);
    if (!type) return fail(AbortCode::object_cannot_be_mapped);
  }
  pdos_dirty_ = true;
  return {};
}

void EmulatedDrive::rebuild_pdos() {
  pdos_dirty_ = false;
  for (unsigned n = 0; n < kPdoCount; ++n) {
    for (const PdoDirection direction : {PdoDirection::receive, PdoDirection::transmit}) {
      const std::uint16_t comm = comm_index(direction, n);
      const std::uint16_t map = map_index(direction, n);
      const auto cob = static_cast<std::uint32_t>(store_.get(ObjectAddress{comm, canopen::kPdoCobIdSub}));
      const auto type = static_cast<std::uint8_t>(store_.get(ObjectAddress{comm, canopen::kPdoTransmissionTypeSub}));
      const auto count = static_cast<std::size_t>(store_.get(ObjectAddress{map, canopen::kPdoMappingCountSub}));
      std::array<canopen::PdoEntry, canopen::kPdoMaxEntries> entries{};
      bool ok = count <= canopen::kPdoMaxEntries;
      for (std::size_t k = 0; ok && k < count; ++k) {
        const auto raw = canopen::PdoMappingEntry::from_u32(
            static_cast<std::uint32_t>(store_.get(ObjectAddress{map, static_cast<std::uint8_t>(k + 1)})));
        const auto value_type = store_.mapping_type(raw.object, direction, raw.bit_length);
        ok = value_type.has_value();
        if (ok) entries[k] = canopen::PdoEntry{raw.object, *value_type};
      }
      canopen::PdoMapping mapping;
      if (ok) {
        auto built = canopen::PdoMapping::from_entries(std::span(entries.data(), count));
        ok = built.has_value();
        if (ok) mapping = *built;
      }
      const bool valid = ok && (cob & canopen::kPdoCobIdInvalidBit) == 0 && count > 0;
      if (direction == PdoDirection::receive) {
        RpdoRuntime& r = rpdos_[n];
        r.valid = valid;
        r.can_id = cob & can::kStandardIdMask;
        r.transmission_type = type;
        r.mapping = mapping;
        r.pending = false;
      } else {
        TpdoRuntime& t = tpdos_[n];
        t.valid = valid;
        t.can_id = cob & can::kStandardIdMask;
        t.transmission_type = type;
        t.mapping = mapping;
        for (std::size_t k = 0; k < mapping.size(); ++k) t.slots[k] = store_.slot(mapping.entries()[k].object);
        t.sync_counter = 0;
        t.sent_once = false;
      }
    }
  }
}

}  // namespace legbench::emulator
