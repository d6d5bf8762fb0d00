#include <legbench/bench/run/drive_profile.h>

#include <algorithm>
#include <array>

#include <legbench/drivers/cia402/objects.h>

namespace legbench::bench {

namespace {

using config::DriveProfileKind;
namespace object = cia402::object;
namespace epos4 = cia402::epos4;
constexpr ObjectNeed R = ObjectNeed::required;
constexpr ObjectNeed O = ObjectNeed::optional;
constexpr ObjectNeed U = ObjectNeed::unused;

// The reasons are in docs/drive-profiles.md; in short: required is what the bench needs to move the leg
// safely (identity, liveness, the cyclic exchange and its watchdog, the CiA 402 state machine, the mode,
// the gearhead's torque limit) or to measure what it is for (the torque actual value of the model
// check); optional is what the bench can do without, saying so.
constexpr std::array kObjects{
    ProfileObject{{0x1000, 0x00}, "device type", R, R, kAllModes, DriveFeature::none, ""},
    ProfileObject{{0x1018, 0x01}, "vendor-id", R, R, kAllModes, DriveFeature::none, ""},
    ProfileObject{{0x1018, 0x02}, "product code", O, O, kAllModes, DriveFeature::product_code_check,
                  "the product code is not checked"},
    ProfileObject{{0x1017, 0x00}, "producer heartbeat time", R, R, kAllModes, DriveFeature::none, ""},
    ProfileObject{{0x1016, 0x01}, "consumer heartbeat time (the master's heartbeat)", O, O, kAllModes,
                  DriveFeature::heartbeat_consumer,
                  "the drive does not watch the master's heartbeat; the RPDO1 watchdog (1400h:05, 50 ms) stops it "
                  "when the set-points stop"},
    ProfileObject{object::kControlword.address, "controlword", R, R, kAllModes, DriveFeature::none, ""},
    ProfileObject{object::kStatusword.address, "statusword", R, R, kAllModes, DriveFeature::none, ""},
    ProfileObject{object::kModesOfOperation.address, "modes of operation", R, R, kAllModes, DriveFeature::none, ""},
    ProfileObject{object::kModesOfOperationDisplay.address, "modes of operation display", R, R, kAllModes,
                  DriveFeature::none, ""},
    ProfileObject{object::kPositionActualValue.address, "position actual value", R, R, kAllModes, DriveFeature::none, ""},
    ProfileObject{object::kTorqueActualValue.address, "torque actual value", R, R, kAllModes, DriveFeature::none, ""},
    ProfileObject{object::kVelocityActualValue.address, "velocity actual value", R, R, kAllModes, DriveFeature::none, ""},
    ProfileObject{object::kTargetPosition.address, "target position", R, R, kCsp, DriveFeature::none, ""},
    ProfileObject{object::kTargetVelocity.address, "target velocity", R, R, kCsv, DriveFeature::none, ""},
    ProfileObject{object::kTargetTorque.address, "target torque", R, R, kCst, DriveFeature::none, ""},
    ProfileObject{object::kTorqueOffset.address, "torque offset (the model's feed-forward)", R, R, kAllModes,
                  DriveFeature::none, ""},
    ProfileObject{object::kMaxTorque.address, "max torque (the gearhead's limit)", R, R, kAllModes, DriveFeature::none, ""},
    ProfileObject{object::kInterpolationTimePeriodValue.address, "interpolation time period value", O, O, kAllModes,
                  DriveFeature::interpolation_period,
                  "the drive interpolates on its own period setting; the supervisor's following-error stop judges it"},
    ProfileObject{object::kInterpolationTimeIndex.address, "interpolation time index", O, O, kAllModes,
                  DriveFeature::interpolation_period,
                  "the drive interpolates on its own period setting; the supervisor's following-error stop judges it"},
    ProfileObject{object::kFollowingErrorWindow.address, "following error window", O, O, kAllModes,
                  DriveFeature::following_error_window,
                  "the drive has no following-error window of ours; the supervisor's following-error stop is the guard"},
    ProfileObject{object::kMaxMotorSpeed.address, "max motor speed", O, O, kAllModes, DriveFeature::max_speed,
                  "the drive keeps its own speed limit; soft limits and the following-error stop bound the motion"},
    ProfileObject{object::kQuickStopOptionCode.address, "quick stop option code", O, O, kAllModes,
                  DriveFeature::quick_stop_option,
                  "the safe stop's quick stop is the drive's default reaction; Disable voltage follows one cycle later"},
    ProfileObject{epos4::kMotorOutputCurrentLimit.address, "output current limit (maxon)", O, U, kAllModes,
                  DriveFeature::current_limit, "the drive keeps its own current limit (from its commissioning)"},
    ProfileObject{epos4::kCurrentActualValue.address, "current actual value (maxon, TPDO2)", R, U, kAllModes,
                  DriveFeature::none, ""},
    ProfileObject{epos4::kMotorTemperature.address, "motor temperature (maxon)", O, U, kAllModes,
                  DriveFeature::temperature, "temperature checks not measured"},
};

std::uint8_t mode_bit(cia402::Mode mode) {
  switch (mode) {
    case cia402::Mode::cyclic_sync_velocity: return kCsv;
    case cia402::Mode::cyclic_sync_torque: return kCst;
    default: return kCsp;
  }
}

}  // namespace

std::span<const ProfileObject> profile_objects() { return kObjects; }

ObjectNeed need_of(const ProfileObject& object, DriveProfileKind profile) {
  return profile == DriveProfileKind::epos4 ? object.epos4 : object.cia402;
}

std::vector<ProbeItem> probe_items(const config::NodeSettings& node, cia402::Mode mode, canopen::NodeId id,
                                   const master::CyclicPdoSet& pdos) {
  std::vector<ProbeItem> items;
  for (const ProfileObject& entry : kObjects) {
    ObjectNeed need = need_of(entry, node.profile);
    if (need == ObjectNeed::unused || (entry.modes & mode_bit(mode)) == 0) continue;
    // A product code the bench file expects is checked, so it must be there.
    if (entry.feature == DriveFeature::product_code_check && node.product_code) need = ObjectNeed::required;
    items.push_back({entry.object, entry.name, need == ObjectNeed::required, entry.feature, entry.when_missing});
  }
  for (const canopen::SdoWrite& write : master::configuration_writes(id, pdos)) {
    const bool seen = std::any_of(items.begin(), items.end(), [&](const ProbeItem& i) { return i.object == write.object; });
    if (seen) continue;
    const bool receive = write.object.index < 0x1800;
    const bool mapping = (write.object.index & 0x0200) != 0;
    const unsigned number = (write.object.index & 0x01FF) + 1;
    items.push_back({write.object,
                     std::string(receive ? "RPDO" : "TPDO") + std::to_string(number) +
                         (mapping ? " mapping" : " communication") +
                         (write.object.index == 0x1400 && write.object.sub == 5 ? " (event timer: the RPDO1 watchdog)"
                                                                                      : ""),
                     true, DriveFeature::none, ""});
  }
  return items;
}

master::CyclicPdoSet profile_pdos(DriveProfileKind profile, cia402::Mode mode) {
  master::CyclicPdoSet pdos = master::cyclic_pdos_for(mode);
  if (profile == DriveProfileKind::cia402) {
    // No standard object gives the motor current in A (6078h is per mille of a rated current the
    // drive may not know): TPDO2 carries the velocity only, and the current is not measured.
    pdos.tpdo2 = canopen::PdoMapping{cia402::pdo_entry(object::kVelocityActualValue)};
  }
  return pdos;
}

bool measures_current(DriveProfileKind profile) { return profile == DriveProfileKind::epos4; }

}  // namespace legbench::bench
