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

std::string_view to_string(DriveFault fault) {
  switch (fault) {
    case DriveFault::following_error: return "following error";
    case DriveFault::over_current: return "over-current";
    case DriveFault::over_temperature: return "over-temperature";
    case DriveFault::heartbeat: return "heartbeat error";
    case DriveFault::rpdo_timeout: return "RPDO timeout";
    case DriveFault::bus_off: return "CAN bus-off";
    case DriveFault::position_sensor: return "position sensor error";
  }
  return "fault";
}

std::uint16_t emcy_code(DriveFault fault) {
  switch (fault) {
    case DriveFault::following_error: return canopen::emcy_code::kFollowingError;
    case DriveFault::over_current: return canopen::emcy_code::kContinuousOverCurrent;
    case DriveFault::over_temperature: return canopen::emcy_code::kExcessTemperatureDevice;
    case DriveFault::heartbeat: return canopen::emcy_code::kLifeGuardOrHeartbeat;
    case DriveFault::rpdo_timeout: return canopen::emcy_code::kRpdoTimeout;
    case DriveFault::bus_off: return canopen::emcy_code::kCanBusOff;
    case DriveFault::position_sensor: return canopen::emcy_code::kPositionSensor;
  }
  return canopen::emcy_code::kGenericError;
}

std::uint8_t error_register_bit(DriveFault fault) {
  switch (fault) {
    case DriveFault::following_error: return canopen::kErrorRegisterDeviceProfile;
    case DriveFault::over_current: return canopen::kErrorRegisterCurrent;
    case DriveFault::over_temperature: return canopen::kErrorRegisterTemperature;
    case DriveFault::heartbeat:
    case DriveFault::rpdo_timeout:
    case DriveFault::bus_off: return canopen::kErrorRegisterCommunication;
    case DriveFault::position_sensor: return canopen::kErrorRegisterDeviceProfile;
  }
  return 0;
}

namespace {

constexpr std::uint16_t kCommunicationFirst = 0x1000;  // a communication reset restores 1000h-1FFFh
constexpr std::uint16_t kCommunicationLast = 0x1FFF;
constexpr std::uint8_t kRpdoCommunicationHighestSub = canopen::kPdoEventTimerSub;  // 1400h:00 = 5
constexpr std::uint8_t kTpdoCommunicationHighestSub = canopen::kPdoSyncStartSub;   // 1800h:00 = 6
constexpr std::uint8_t kInterpolationHighestSub = 2;
constexpr std::uint8_t kCurrentActualHighestSub = 2;
constexpr std::uint8_t kMotorDataHighestSub = 2;  // 3001h: :01 nominal current, :02 output current limit (mA)
// The thermal model's default ambient (motor_model.h, MotorThermalData): 3201h before the first period.
constexpr double kEmulatedAmbient_C = 25.0;

// degC -> 3201h's INTEGER16 in 0.1 degC, rounded, saturated.
std::int64_t temperature_to_drive(double celsius) {
  const double tenths = std::round(celsius / epos4::kTemperatureUnit_C);
  return static_cast<std::int64_t>(std::clamp(tenths, -32768.0, 32767.0));
}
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

EmulatedDrive::EmulatedDrive(const EmulatedDriveConfig& config, DriveAxis* axis)
    : config_(config),
      axis_(axis),
      sdo_(config.node, store_),
      producer_(config.node, nanoseconds::zero(), NmtState::pre_operational) {
  build_object_dictionary();
  install_hooks();
  const ObjectStore& s = store_;
  slots_ = Slots{s.slot(object::kControlword.address),
                 s.slot(object::kStatusword.address),
                 s.slot(object::kModesOfOperation.address),
                 s.slot(object::kModesOfOperationDisplay.address),
                 s.slot(object::kPositionActualValue.address),
                 s.slot(object::kVelocityActualValue.address),
                 s.slot(object::kTorqueActualValue.address),
                 s.slot(object::kCurrentActualValue.address),
                 s.slot(object::kFollowingErrorActualValue.address),
                 s.slot(epos4::kCurrentActualAverageValue.address),
                 s.slot(epos4::kCurrentActualValue.address),
                 s.slot(object::kErrorCode.address),
                 s.slot(drive_object::kErrorRegister),
                 s.slot(object::kQuickStopOptionCode.address),
                 s.slot(object::kTargetPosition.address),
                 s.slot(object::kTargetVelocity.address),
                 s.slot(object::kTargetTorque.address),
                 s.slot(object::kVelocityOffset.address),
                 s.slot(object::kTorqueOffset.address),
                 s.slot(epos4::kHomePosition.address),
                 s.slot(object::kHomingMethod.address),
                 s.slot(drive_object::kProducerHeartbeat),
                 s.slot(drive_object::kCobIdSync),
                 s.slot(drive_object::kCobIdEmcy),
                 s.slot(epos4::kMotorTemperature.address),
                 s.slot(epos4::kMotorOutputCurrentLimit.address),
                 s.slot(object::kFollowingErrorWindow.address),
                 s.slot(object::kFollowingErrorTimeOut.address),
                 s.slot(object::kMaxTorque.address)};
}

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

// ------------------------------------------------------------------------------------------- NMT

void EmulatedDrive::push_event(DriveEvent event) {
  event.at = now_;
  if (event_count_ < kEventCapacity) {
    events_[event_count_++] = event;
  } else {
    ++events_lost_;
  }
}

void EmulatedDrive::send(const can::CanFrame& frame) {
  if (on_bus() && out_ != nullptr) out_->send(frame);
}

void EmulatedDrive::set_nmt(NmtState state) {
  if (state == nmt_) return;
  nmt_ = state;
  producer_.set_state(state);
  if (state == NmtState::operational) {
    for (TpdoRuntime& t : tpdos_) {
      t.sync_counter = 0;
      t.sent_once = false;
    }
  }
  rpdo1_deadline_.reset();
  for (RpdoRuntime& r : rpdos_) r.pending = false;
  push_event({.kind = DriveEvent::Kind::nmt_state, .nmt = state});
}

void EmulatedDrive::reset_communication() {
  store_.restore_defaults(kCommunicationFirst, kCommunicationLast);
  producer_.set_period(nanoseconds::zero());
  consumer_.reset();
  pdos_dirty_ = true;
  rpdo1_deadline_.reset();
}

void EmulatedDrive::reset_application() {
  store_.restore_defaults(0x0000, 0xFFFF);
  reset_communication();
  fsm_ = cia402::DriveStateMachine{};
  faults_ = 0;
  reported_axis_faults_ = {};
  home_shift_ = 0;
  homing_done_ = false;
  homing_error_ = false;
  if (axis_ != nullptr) axis_->clear_faults();
}

void EmulatedDrive::boot(nanoseconds now) {
  now_ = now;
  nmt_ = NmtState::boot_up;
  send(canopen::encode_boot_up(config_.node));
  push_event({.kind = DriveEvent::Kind::boot_up, .nmt = NmtState::boot_up});
  set_nmt(canopen::after_boot_up());
  evaluate_fsa();  // transition 1: initialisation is instant
}

void EmulatedDrive::start(nanoseconds now, FrameSink& out) {
  out_ = &out;
  now_ = now;
  reset_application();
  boot(now);
  out_ = nullptr;
}

bool EmulatedDrive::is_sync(const can::CanFrame& frame) const {
  const auto cob = static_cast<std::uint32_t>(store_.get(slots_.cob_id_sync));
  return on_bus() && canopen::decode_sync(frame, cob & can::kStandardIdMask).has_value();
}

void EmulatedDrive::on_frame(const can::CanFrame& frame, nanoseconds now, FrameSink& out) {
  if (!on_bus()) return;  // off the bus: hears nothing
  if (!canopen::is_classic_standard_data(frame) && !frame.is_remote()) return;
  out_ = &out;
  now_ = now;
  const std::uint32_t id = frame.id();
  if (id == canopen::kCobIdNmt) {
    if (const auto request = canopen::decode_nmt(frame); request && request->addresses(config_.node)) {
      switch (request->command) {
        case canopen::NmtCommand::reset_node:
          reset_application();
          boot(now);
          break;
        case canopen::NmtCommand::reset_communication:
          reset_communication();
          boot(now);
          break;
        default:
          if (nmt_ != NmtState::boot_up) set_nmt(canopen::apply(request->command, nmt_));
          break;
      }
    }
  } else if (id == sdo_.request_cob_id()) {
    if (nmt_ == NmtState::pre_operational || nmt_ == NmtState::operational) {
      if (auto response = sdo_.on_frame(frame, now)) send(*response);
    }
  } else if (consumer_ && id == canopen::kCobIdNmtErrorControlBase + consumer_->producer().value()) {
    if (!deaf_to_heartbeat_) (void)consumer_->feed(frame, now);  // resumed: the fault waits for a reset
  } else if (nmt_ == NmtState::operational && !deaf_to_rpdos_ && !frame.is_remote()) {
    if (pdos_dirty_) rebuild_pdos();
    for (unsigned n = 0; n < kPdoCount; ++n) {
      RpdoRuntime& r = rpdos_[n];
      if (!r.valid || r.can_id != id) continue;
      if (frame.length() < r.mapping.byte_length()) {
        // CiA 301: PDO not processed due to a length error. Reported, no fault.
        const canopen::EmcyMessage emcy{config_.node, canopen::emcy_code::kPdoLengthError,
                                        static_cast<std::uint8_t>(error_register() | canopen::kErrorRegisterGeneric |
                                                                  canopen::kErrorRegisterCommunication),
                                        {}};
        const auto cob = static_cast<std::uint32_t>(store_.get(slots_.cob_id_emcy));
        if ((cob & canopen::kEmcyCobIdInvalidBit) == 0) send(canopen::encode_emcy(emcy));
        break;
      }
      if (n == 0) {
        const auto timer_ms = store_.get(ObjectAddress{od::kRpdoCommunicationBase, canopen::kPdoEventTimerSub});
        if (timer_ms > 0) rpdo1_deadline_ = now + std::chrono::milliseconds(timer_ms);
      }
      if (canopen::is_synchronous(r.transmission_type)) {
        std::copy_n(frame.payload().begin(), r.mapping.byte_length(), r.data.begin());
        r.pending = true;
      } else {
        apply_rpdo(r, frame.payload());
      }
      break;
    }
  }
  out_ = nullptr;
}

void EmulatedDrive::apply_rpdo(RpdoRuntime& rpdo, std::span<const std::uint8_t> data) {
  const auto values = rpdo.mapping.unpack(data);
  if (!values) return;
  for (std::size_t k = 0; k < values->size(); ++k) {
    // A value the object refuses (an unsupported mode) is dropped, as the EPOS4 ignores it.
    (void)store_.write_value(rpdo.mapping.entries()[k].object, (*values)[k]);
  }
}

void EmulatedDrive::send_tpdo(TpdoRuntime& tpdo) {
  std::array<std::int64_t, canopen::kPdoMaxEntries> values{};
  for (std::size_t k = 0; k < tpdo.mapping.size(); ++k) values[k] = store_.get(tpdo.slots[k]);
  const auto payload = tpdo.mapping.pack(std::span<const std::int64_t>(values.data(), tpdo.mapping.size()));
  if (!payload) return;
  tpdo.last = *payload;
  tpdo.sent_once = true;
  send(can::CanFrame::data(tpdo.can_id, can::IdFormat::standard, payload->span()));
}

// ------------------------------------------------------------------------------------------ SYNC

AxisCommand EmulatedDrive::sync_begin(nanoseconds now, FrameSink& out) {
  out_ = &out;
  now_ = now;
  if (pdos_dirty_) rebuild_pdos();
  if (nmt_ == NmtState::operational && on_bus()) {
    for (RpdoRuntime& r : rpdos_) {
      if (r.valid && r.pending) {
        r.pending = false;
        apply_rpdo(r, std::span<const std::uint8_t>(r.data.data(), r.mapping.byte_length()));
      }
    }
    evaluate_fsa();
    for (TpdoRuntime& t : tpdos_) {
      if (!t.valid) continue;
      const std::uint8_t type = t.transmission_type;
      if (type >= canopen::kPdoSynchronousCyclicMin && type <= canopen::kPdoSynchronousCyclicMax) {
        if (++t.sync_counter >= type) {
          t.sync_counter = 0;
          send_tpdo(t);
        }
      } else if (type == canopen::kPdoSynchronousAcyclic) {
        std::array<std::int64_t, canopen::kPdoMaxEntries> values{};
        for (std::size_t k = 0; k < t.mapping.size(); ++k) values[k] = store_.get(t.slots[k]);
        const auto payload = t.mapping.pack(std::span<const std::int64_t>(values.data(), t.mapping.size()));
        if (payload && (!t.sent_once || !(*payload == t.last))) send_tpdo(t);
      }
    }
  } else {
    evaluate_fsa();
  }
  AxisCommand command;
  command.output_current_limit_A = static_cast<double>(store_.get(slots_.output_current_limit)) * 1e-3;
  command.following_error = FollowingErrorLimits{static_cast<std::uint32_t>(store_.get(slots_.following_error_window)),
                                                 static_cast<std::uint16_t>(store_.get(slots_.following_error_timeout))};
  command.max_torque_permille = static_cast<std::uint16_t>(store_.get(slots_.max_torque));
  const cia402::State state = fsm_.state;
  const auto mode = cia402::mode_from_raw(static_cast<std::int8_t>(store_.get(slots_.mode_display)))
                        .value_or(cia402::Mode::no_mode);
  if (state == cia402::State::operation_enabled) {
    command.enabled = true;
    command.set_points.mode = mode;
    command.set_points.target_position =
        static_cast<std::int32_t>(store_.get(slots_.target_position) - std::int64_t{home_shift_});
    command.set_points.target_velocity = static_cast<std::int32_t>(store_.get(slots_.target_velocity));
    command.set_points.target_torque = static_cast<std::int16_t>(store_.get(slots_.target_torque));
    command.set_points.velocity_offset = static_cast<std::int32_t>(store_.get(slots_.velocity_offset));
    command.set_points.torque_offset = static_cast<std::int16_t>(store_.get(slots_.torque_offset));
  } else if (state == cia402::State::quick_stop_active &&
             store_.get(slots_.quick_stop_option) != static_cast<std::int64_t>(cia402::QuickStopOption::disable_drive_function)) {
    command.enabled = true;  // braking to standstill in csv (see the header)
    command.set_points.mode = cia402::Mode::cyclic_sync_velocity;
  }
  out_ = nullptr;
  return command;
}

void EmulatedDrive::sync_end(const AxisFeedback& feedback, nanoseconds now, FrameSink& out) {
  out_ = &out;
  now_ = now;
  raw_position_ = feedback.position_actual;
  store_.set(slots_.position_actual, std::int64_t{feedback.position_actual} + home_shift_);
  store_.set(slots_.velocity_actual, feedback.velocity_actual);
  store_.set(slots_.torque_actual, feedback.torque_actual);
  const double permille =
      config_.rated_current_mA > 0 ? 1000.0 * feedback.current_actual_mA / static_cast<double>(config_.rated_current_mA) : 0.0;
  store_.set(slots_.current_actual_permille, static_cast<std::int64_t>(permille));
  store_.set(slots_.following_error, feedback.following_error);
  store_.set(slots_.current_average, feedback.current_actual_mA);
  store_.set(slots_.current_instant, feedback.current_instant_mA);
  store_.set(slots_.motor_temperature, temperature_to_drive(feedback.winding_C));
  const AxisFaults& f = feedback.faults;
  if (f.following_error && !reported_axis_faults_.following_error) raise(DriveFault::following_error);
  if (f.over_current && !reported_axis_faults_.over_current) raise(DriveFault::over_current);
  if (f.over_temperature && !reported_axis_faults_.over_temperature) raise(DriveFault::over_temperature);
  if (f.position_sensor && !reported_axis_faults_.position_sensor) raise(DriveFault::position_sensor);
  reported_axis_faults_ = f;
  evaluate_fsa();
  if (nmt_ == NmtState::operational && on_bus()) {
    for (TpdoRuntime& t : tpdos_) {
      if (!t.valid || !canopen::is_event_driven(t.transmission_type)) continue;
      std::array<std::int64_t, canopen::kPdoMaxEntries> values{};
      for (std::size_t k = 0; k < t.mapping.size(); ++k) values[k] = store_.get(t.slots[k]);
      const auto payload = t.mapping.pack(std::span<const std::int64_t>(values.data(), t.mapping.size()));
      if (payload && (!t.sent_once || !(*payload == t.last))) send_tpdo(t);
    }
  }
  out_ = nullptr;
}

// ------------------------------------------------------------------------------------------ time

void EmulatedDrive::enter_bus_off(nanoseconds now, nanoseconds duration) {
  bus_off_until_ = now + duration;
}

void EmulatedDrive::on_time(nanoseconds now, FrameSink& out) {
  out_ = &out;
  now_ = now;
  if (bus_off_until_ && now >= *bus_off_until_) {
    bus_off_until_.reset();  // recovered: reports it (EMCY 81FDh) and faults
    // What it missed meanwhile is the bus-off's doing, not a second fault: the deadlines start afresh.
    rpdo1_deadline_.reset();
    if (consumer_) consumer_.emplace(consumer_->producer(), consumer_->consumer_time());
    raise(DriveFault::bus_off);
  }
  if (on_bus()) {
    if (nmt_ != NmtState::boot_up) {
      if (auto heartbeat = producer_.due(now)) send(*heartbeat);
    }
    if (consumer_) {
      if (const auto event = consumer_->check(now); event && event->kind == canopen::HeartbeatEvent::Kind::timeout) {
        raise(DriveFault::heartbeat);
      }
    }
    if (rpdo1_deadline_ && nmt_ == NmtState::operational && now > *rpdo1_deadline_) {
      rpdo1_deadline_.reset();
      raise(DriveFault::rpdo_timeout);
    }
    if (auto abort = sdo_.check_timeout(now)) send(*abort);
    evaluate_fsa();
  }
  out_ = nullptr;
}

std::optional<nanoseconds> EmulatedDrive::next_deadline() const {
  std::optional<nanoseconds> next;
  const auto consider = [&next](std::optional<nanoseconds> t) {
    if (t && (!next || *t < *next)) next = t;
  };
  consider(bus_off_until_);
  if (on_bus()) {
    if (nmt_ != NmtState::boot_up) consider(producer_.next_due());
    if (consumer_) {
      // The check fires once `now` is past the deadline.
      if (const auto d = consumer_->deadline(); d && !consumer_->timed_out()) consider(*d + nanoseconds(1));
    }
    if (rpdo1_deadline_ && nmt_ == NmtState::operational) consider(*rpdo1_deadline_ + nanoseconds(1));
    consider(sdo_.deadline());
  }
  return next;
}

// ---------------------------------------------------------------------------------------- CiA 402

cia402::DriveEvents EmulatedDrive::drive_events() const {
  cia402::DriveEvents events;
  events.fault = faults_ != 0;
  events.fault_reaction_running = false;  // 605Eh = 0: the power stage is off at once
  const auto option = cia402::quick_stop_option_from_raw(static_cast<std::int16_t>(store_.get(slots_.quick_stop_option)));
  events.quick_stop_option = option.value_or(cia402::kEpos4DefaultQuickStopOption);
  events.quick_stop_ramp_running = std::abs(store_.get(slots_.velocity_actual)) > kVelocityReachedWindow;
  return events;
}

void EmulatedDrive::evaluate_fsa() {
  const cia402::State before = fsm_.state;
  const auto controlword = static_cast<cia402::Controlword>(store_.get(slots_.controlword));
  const cia402::Step step = fsm_.step(controlword, drive_events());
  if (step.changed()) {
    push_event({.kind = DriveEvent::Kind::cia402_state, .nmt = nmt_, .state = step.state});
    if (before == cia402::State::fault && step.state == cia402::State::switch_on_disabled) {
      store_.set(slots_.error_code, canopen::emcy_code::kNoError);
      store_.set(slots_.error_register, 0);
      const canopen::EmcyMessage emcy{config_.node, canopen::emcy_code::kNoError, 0, {}};
      const auto cob = static_cast<std::uint32_t>(store_.get(slots_.cob_id_emcy));
      if ((cob & canopen::kEmcyCobIdInvalidBit) == 0) send(canopen::encode_emcy(emcy));
      push_event({.kind = DriveEvent::Kind::fault_reset, .nmt = nmt_, .state = step.state});
    }
  }
  update_statusword();
}

Result<void, AbortCode> EmulatedDrive::on_controlword(std::uint16_t controlword) {
  const auto previous = static_cast<cia402::Controlword>(store_.get(slots_.controlword));
  // Fault reset: clear what is gone before the state machine looks for a fault still present.
  if (fsm_.state == cia402::State::fault && cia402::is_fault_reset_edge(fsm_.last_controlword, controlword)) {
    std::uint8_t remaining = 0;
    if (axis_ != nullptr) {
      axis_->clear_faults();
      const AxisFaults& f = axis_->feedback().faults;
      if (f.following_error) remaining |= bit(DriveFault::following_error);
      if (f.over_current) remaining |= bit(DriveFault::over_current);
      if (f.over_temperature) remaining |= bit(DriveFault::over_temperature);
      reported_axis_faults_ = f;
    }
    if (consumer_ && consumer_->timed_out()) remaining |= bit(DriveFault::heartbeat);
    faults_ = remaining;
  }
  // Homing on the current position: the rising edge of bit 4 in Operation enabled, mode homing.
  const bool homing_mode = store_.get(slots_.mode_display) == static_cast<std::int64_t>(cia402::Mode::homing);
  const bool start_edge = (previous & cia402::controlword::kHomingOperationStartBit) == 0 &&
                          (controlword & cia402::controlword::kHomingOperationStartBit) != 0;
  if (homing_mode && start_edge && fsm_.state == cia402::State::operation_enabled) {
    const auto method = static_cast<std::int8_t>(store_.get(slots_.homing_method));
    if (method == cia402::kHomingOnCurrentPosition || method == cia402::kHomingOnCurrentPositionLegacy) {
      home_shift_ = static_cast<std::int32_t>(store_.get(slots_.home_position) - std::int64_t{raw_position_});
      store_.set(slots_.position_actual, std::int64_t{raw_position_} + home_shift_);
      homing_done_ = true;
      homing_error_ = false;
    } else {
      homing_done_ = false;
      homing_error_ = true;
    }
  }
  store_.set(slots_.controlword, controlword);  // the state machine reads it from the OD
  evaluate_fsa();
  return {};
}

void EmulatedDrive::raise(DriveFault fault) {
  const bool was_active = fault_active(fault);
  faults_ |= bit(fault);
  if (fault == DriveFault::following_error) reported_axis_faults_.following_error = true;
  if (fault == DriveFault::over_current) reported_axis_faults_.over_current = true;
  if (fault == DriveFault::over_temperature) reported_axis_faults_.over_temperature = true;
  if (fault == DriveFault::position_sensor) reported_axis_faults_.position_sensor = true;
  if (was_active) return;
  std::uint8_t reg = canopen::kErrorRegisterGeneric;
  for (std::size_t k = 0; k < kDriveFaultCount; ++k) {
    const auto f = static_cast<DriveFault>(k);
    if (fault_active(f)) reg |= error_register_bit(f);
  }
  store_.set(slots_.error_code, emcy_code(fault));
  store_.set(slots_.error_register, reg);
  evaluate_fsa();  // transition 13 (the statusword then carries the fault reaction)
  const cia402::Statusword sw = statusword();
  canopen::EmcyMessage emcy{config_.node, emcy_code(fault), reg, {}};
  emcy.manufacturer[0] = static_cast<std::uint8_t>(sw & 0xFFu);
  emcy.manufacturer[1] = static_cast<std::uint8_t>(sw >> 8);
  const auto cob = static_cast<std::uint32_t>(store_.get(slots_.cob_id_emcy));
  if ((cob & canopen::kEmcyCobIdInvalidBit) == 0) {
    send(canopen::encode_emcy(emcy));
  }
  push_event({.kind = DriveEvent::Kind::fault, .nmt = nmt_, .state = fsm_.state, .code = emcy_code(fault)});
}

void EmulatedDrive::update_statusword() {
  namespace sw = cia402::statusword;
  cia402::Statusword other = sw::kVoltageEnabledBit | sw::kRemoteBit;
  const cia402::State state = fsm_.state;
  const auto mode = cia402::mode_from_raw(static_cast<std::int8_t>(store_.get(slots_.mode_display)))
                        .value_or(cia402::Mode::no_mode);
  if (state == cia402::State::operation_enabled) {
    switch (mode) {
      case cia402::Mode::cyclic_sync_position: {
        other |= sw::kDriveFollowsCommandBit;
        const std::int64_t error = store_.get(slots_.target_position) - store_.get(slots_.position_actual);
        if (std::abs(error) <= kTargetReachedWindow) other |= sw::kTargetReachedBit;
        break;
      }
      case cia402::Mode::cyclic_sync_velocity:
        other |= sw::kDriveFollowsCommandBit;
        if (std::abs(store_.get(slots_.target_velocity) - store_.get(slots_.velocity_actual)) <= kVelocityReachedWindow) {
          other |= sw::kTargetReachedBit;
        }
        break;
      case cia402::Mode::cyclic_sync_torque:
        other |= sw::kDriveFollowsCommandBit | sw::kTargetReachedBit;
        break;
      case cia402::Mode::homing:
        if (homing_done_) other |= sw::kHomingAttainedBit | sw::kTargetReachedBit;
        if (homing_error_) other |= sw::kHomingErrorBit;
        break;
      default:
        break;
    }
  }
  if (state == cia402::State::quick_stop_active && std::abs(store_.get(slots_.velocity_actual)) <= kVelocityReachedWindow) {
    other |= sw::kTargetReachedBit;
  }
  if (mode == cia402::Mode::cyclic_sync_position && fault_active(DriveFault::following_error)) {
    other |= sw::kFollowingErrorBit;
  }
  store_.set(slots_.statusword, fsm_.statusword(other));
}

cia402::Statusword EmulatedDrive::statusword() const {
  return static_cast<cia402::Statusword>(store_.get(slots_.statusword));
}
std::uint16_t EmulatedDrive::error_code() const { return static_cast<std::uint16_t>(store_.get(slots_.error_code)); }
std::uint8_t EmulatedDrive::error_register() const {
  return static_cast<std::uint8_t>(store_.get(slots_.error_register));
}
cia402::Mode EmulatedDrive::mode_display() const {
  return cia402::mode_from_raw(static_cast<std::int8_t>(store_.get(slots_.mode_display))).value_or(cia402::Mode::no_mode);
}

std::optional<nanoseconds> EmulatedDrive::interpolation_period() const {
  const cia402::InterpolationPeriod coded{
      static_cast<std::uint8_t>(store_.get(object::kInterpolationTimePeriodValue.address)),
      static_cast<std::int8_t>(store_.get(object::kInterpolationTimeIndex.address))};
  return cia402::decode_interpolation_period(coded);
}

}  // namespace legbench::emulator
