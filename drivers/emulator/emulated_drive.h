#pragma once
// EmulatedDrive: ONE EPOS4-like CANopen node, the CiA 301 slave and the CiA 402 drive on top of one
// DriveAxis of the physics. Pure: frames in, frames out (FrameSink), `now` passed in, no I/O. After it is
// built and configured nothing allocates on the cyclic path (SYNC, RPDO, TPDO, heartbeat); SDO does (the
// SdoObjectAccess interface returns vectors), which is acyclic.
//
// CiA 301 slave
//   - NMT: boot-up message at start() and after reset node / reset communication (reset communication
//     restores 1000h-1FFFh to their defaults, reset node every object and the CiA 402 state); pre-operational
//     / operational / stopped. SDO in pre-operational and operational, PDOs only in operational.
//   - Heartbeat producer per 1017h. Default 0 (off), CiA 301's default and the EPOS4's factory setting: the
//     master switches it on. Heartbeat consumer per 1016h:01 (one entry, node << 16 | ms): monitoring starts
//     with the first heartbeat of that node; a timeout is EMCY 8130h and a CiA 402 fault.
//   - SYNC (COB-ID 1005h): sync_begin() latches the synchronous RPDOs received since the last SYNC (the
//     latest of each), then sends the TPDOs due (type N: every Nth SYNC, counted from entering operational;
//     type 0: when a mapped value changed), packed by whatever mapping the OD holds; sync_end() takes the
//     physics' actual values. Event-driven TPDOs (254/255) are sent at sync_end() when a value changed
//     (their event timer is not modelled); event-driven RPDOs take effect on arrival.
//   - RPDO1 deadline: its event timer 1400h:05 (ms, 0 = off), armed by the first RPDO1 in operational
//     (CiA 301: the monitoring starts with the first reception): no RPDO1 within it -> EMCY 8250h + fault.
//   - PDO parameters by the CiA 301 procedure. While a PDO is valid (COB-ID bit 31 clear) only bit 31 of its
//     COB-ID may change: another CAN-ID 06090030h; transmission type, inhibit time or mapping 08000022h
//     ("present device state"). A mapping entry is written only with the count (sub 0) at 0 (else 06010000h),
//     and only for an object that exists, PDO-mappable in that direction with its own length (06040041h).
//     Writing the count checks entries 1..n: validate_mapping (more than 64 bits 06040042h, not byte aligned
//     06040041h) and each object again. Reserved transmission types (241-251; 252/253 for an RPDO) 06090030h;
//     29-bit COB-IDs 06090030h (not supported).
//   - Factory PDOs, EPOS4-like (all valid, event-driven, type 255) so that a master must reconfigure:
//     RPDO1 6040h | RPDO2 6040h 6060h | RPDO3 6040h 607Ah | RPDO4 6040h 60FFh;
//     TPDO1 6041h | TPDO2 6041h 6061h | TPDO3 6041h 6064h | TPDO4 6041h 606Ch.
//
// CiA 402 drive
//   - The PDS FSA of cia402/state_machine.h, stepped once per controlword write (RPDO or SDO), once per SYNC
//     and once per on_time() (the automatic transitions 1, 12, 14, and compound commands take more than one
//     evaluation, as they take more than one drive cycle).
//   - Statusword 6041h: the state, voltage enabled and remote always (24 V present, bus control), target
//     reached (csp: |607Ah - 6064h| <= kTargetReachedWindow; csv: |60FFh - 606Ch| <= kVelocityReachedWindow;
//     cst: always; quick stop: standstill; homing: done), bit 12 drive follows the command (csp/csv/cst in
//     Operation enabled) or homing attained, bit 13 following error (csp) or homing error.
//   - Modes: 6060h -> 6061h at once when 6502h lists the mode (else 06090030h): csp 8, csv 9, cst 10, homing 6.
//     Homing, method 37 (or 35) only: a rising edge of controlword bit 4 in Operation enabled sets 6064h :=
//     30B0h where the motor stands (the drive keeps the shift between its user positions and the encoder;
//     607Ah is taken through the same shift). Another method: homing error (statusword bit 13).
//   - Fault reaction (605Eh = 0, the only one modelled): the power stage goes off at once, then Fault.
//     Quick stop (605Ah, 0..8): options 1-8 brake in csv to standstill on the current limit (the ramps are not
//     modelled apart), then per the option leave to Switch on disabled (1-4) or stay (5-8); 0 disables at once.
//   - Faults, EPOS4-style: EMCY (code, error register 1001h, manufacturer bytes = the statusword LE then 3
//     zero bytes: the emulator's choice, the EPOS4 puts vendor details there), 603Fh = code, statusword fault
//     bit, 1001h = generic + the class bits of every active fault. Codes and classes: following error 8611h
//     (device profile), heartbeat 8130h and RPDO timeout 8250h (communication), over-current 2310h (current),
//     over-temperature 4210h (temperature), bus-off 81FDh (communication). A fault reset (rising edge of bit 7
//     in Fault) clears the faults whose cause is gone (the axis' latched flags are cleared and read back: a
//     winding still too hot stays; a master heartbeat still missing stays) and, when none is left, leaves Fault
//     (transition 15) with EMCY 0000h, 603Fh = 0, 1001h = 0.
//
// Fault injection (drive_emulator.h calls these): silent (sends nothing, hears nothing: a node off the bus),
// bus-off for a time (the same, then EMCY 81FDh and Fault), deaf to the master's heartbeat, deaf to RPDOs.
//
// Temperatures 3201h (cia402/objects.h, epos4): :02 the winding of the axis' thermal model (motor_model.h),
// taken at every sync_end, in 0.1 degC; :01 the power stage, not modelled, at the model's 25 degC ambient.
//
// Limits written by SDO (or RPDO) take effect at the next SYNC, as the set-points do: 6065h/6066h the
// following-error window and time-out, 6072h the max. torque (the current in every mode; no limit until
// written), 3001h:02 the output current limit.
// Not modelled: the profile modes; node guarding; SDO block transfer (refused by SdoServer).

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/drivers/canopen/heartbeat.h>
#include <legbench/drivers/canopen/nmt.h>
#include <legbench/drivers/canopen/pdo.h>
#include <legbench/drivers/canopen/sdo_server.h>
#include <legbench/drivers/cia402/drive_units.h>
#include <legbench/drivers/cia402/modes.h>
#include <legbench/drivers/cia402/state_machine.h>
#include <legbench/drivers/emulator/drive_axis.h>
#include <legbench/drivers/emulator/frame_sink.h>
#include <legbench/drivers/emulator/object_store.h>

namespace legbench::emulator {

// Objects of the drive that objects.h (the master's list) does not name.
namespace drive_object {
inline constexpr ObjectAddress kConsumerHeartbeat1{canopen::od::kConsumerHeartbeatTime, 1};
inline constexpr ObjectAddress kProducerHeartbeat{canopen::od::kProducerHeartbeatTime, 0};
inline constexpr ObjectAddress kErrorRegister{canopen::od::kErrorRegister, 0};
inline constexpr ObjectAddress kCobIdSync{canopen::od::kCobIdSync, 0};
inline constexpr ObjectAddress kCobIdEmcy{canopen::od::kCobIdEmcy, 0};
inline constexpr ObjectAddress kDeviceName{canopen::od::kManufacturerDeviceName, 0};
inline constexpr ObjectAddress kDeviceType{canopen::od::kDeviceType, 0};
}  // namespace drive_object

inline constexpr std::uint32_t kDeviceTypeServoDrive = 0x00020192;  // CiA 402, servo drive (1000h)
inline constexpr std::uint32_t kMaxonVendorId = 0x000000FB;
inline constexpr std::uint32_t kEmulatedProductCode = 0x60500000;  // chosen: not a maxon product code
inline constexpr std::uint32_t kEmulatedRevision = 0x00010000;
inline constexpr std::string_view kDeviceName = "EPOS4 emulated (legbench)";
inline constexpr std::int32_t kTargetReachedWindow = 100;   // increments (csp)
inline constexpr std::int32_t kVelocityReachedWindow = 10;  // velocity units (csv; standstill)
inline constexpr unsigned kPdoCount = 4;                    // RPDO1-4, TPDO1-4
// 6072h until written: the emulator's choice, no limit (the EPOS4's default is not known here; the
// daemon writes it only for cst, bench/run/drive_setup.cpp).
inline constexpr std::uint16_t kMaxTorqueUnlimited = 0xFFFF;

// The causes of a fault, as the drive tracks them.
enum class DriveFault : std::uint8_t {
  following_error,
  over_current,
  over_temperature,
  heartbeat,
  rpdo_timeout,
  bus_off,
  position_sensor,
};
inline constexpr std::size_t kDriveFaultCount = 7;
std::string_view to_string(DriveFault fault);
std::uint16_t emcy_code(DriveFault fault);
std::uint8_t error_register_bit(DriveFault fault);

// What a drive reports to its owner (for logs): NMT and CiA 402 state changes, faults, fault resets.
struct DriveEvent {
  enum class Kind : std::uint8_t { nmt_state, cia402_state, fault, fault_reset, boot_up };
  Kind kind = Kind::nmt_state;
  canopen::NmtState nmt = canopen::NmtState::boot_up;
  cia402::State state = cia402::State::not_ready_to_switch_on;
  std::uint16_t code = 0;  // fault: the EMCY code
  std::chrono::nanoseconds at{};
};

struct EmulatedDriveConfig {
  canopen::NodeId node = 1;
  cia402::DriveUnits units;                   // 6076h rated torque
  std::uint32_t rated_current_mA = 0;         // 6078h reference (the motor's nominal current); 3001h:01
  std::uint32_t output_current_limit_mA = 0;  // 3001h:02 default (the EPOS4's factory value: 2 x nominal)
  std::uint32_t max_motor_speed = 0;          // 6080h, velocity units
  FollowingErrorLimits following_error;       // 6065h, 6066h defaults
  std::chrono::nanoseconds interpolation_period{std::chrono::milliseconds{2}};  // 60C2h default
};

class EmulatedDrive {
 public:
  // `axis` (may be null: a drive without physics, for protocol tests) is referenced, not owned.
  EmulatedDrive(const EmulatedDriveConfig& config, DriveAxis* axis);
  EmulatedDrive(const EmulatedDrive&) = delete;  // the OD's hooks point at this object
  EmulatedDrive& operator=(const EmulatedDrive&) = delete;

  void attach(DriveAxis* axis) { axis_ = axis; }

  // Power on: initialisation, boot-up message, pre-operational.
  void start(std::chrono::nanoseconds now, FrameSink& out);
  // Is this frame the SYNC this drive listens to (1005h)? The owner then runs sync_begin / physics / sync_end.
  bool is_sync(const can::CanFrame& frame) const;
  // Any other frame from the bus: NMT, SDO requests, RPDOs, heartbeats of the consumed node.
  void on_frame(const can::CanFrame& frame, std::chrono::nanoseconds now, FrameSink& out);
  // At a SYNC: latch RPDOs, send the TPDOs due (current actual values), and the command for the physics.
  AxisCommand sync_begin(std::chrono::nanoseconds now, FrameSink& out);
  // After the physics' period: the actual values, physics faults, automatic transitions.
  void sync_end(const AxisFeedback& feedback, std::chrono::nanoseconds now, FrameSink& out);
  // Heartbeats, consumer and RPDO timeouts, SDO timeout, the end of a bus-off.
  void on_time(std::chrono::nanoseconds now, FrameSink& out);
  std::optional<std::chrono::nanoseconds> next_deadline() const;

  // Fault injection.
  void set_silent(bool silent) { silent_ = silent; }
  void enter_bus_off(std::chrono::nanoseconds now, std::chrono::nanoseconds duration);
  void set_deaf_to_heartbeat(bool deaf) { deaf_to_heartbeat_ = deaf; }
  void set_deaf_to_rpdos(bool deaf) { deaf_to_rpdos_ = deaf; }
  bool silent() const { return silent_; }
  bool bus_off() const { return bus_off_until_.has_value(); }

  // Inspection.
  canopen::NodeId node() const { return config_.node; }
  canopen::NmtState nmt_state() const { return nmt_; }
  cia402::State state() const { return fsm_.state; }
  cia402::Statusword statusword() const;
  std::uint16_t error_code() const;
  std::uint8_t error_register() const;
  bool fault_active(DriveFault fault) const { return (faults_ & bit(fault)) != 0; }
  cia402::Mode mode_display() const;
  std::int32_t home_shift() const { return home_shift_; }
  // The interpolation period 60C2h codes (nullopt when it codes none).
  std::optional<std::chrono::nanoseconds> interpolation_period() const;
  ObjectStore& objects() { return store_; }
  const ObjectStore& objects() const { return store_; }
  const canopen::SdoServer& sdo_server() const { return sdo_; }

  // Events since the last clear (at most kEventCapacity; further ones are counted in events_lost()).
  static constexpr std::size_t kEventCapacity = 32;
  std::span<const DriveEvent> events() const { return {events_.data(), event_count_}; }
  void clear_events() { event_count_ = 0; }
  std::uint64_t events_lost() const { return events_lost_; }

 private:
  struct RpdoRuntime {
    bool valid = false;
    std::uint32_t can_id = 0;
    std::uint8_t transmission_type = canopen::kPdoEventProfile;
    canopen::PdoMapping mapping;
    bool pending = false;
    std::array<std::uint8_t, canopen::kPdoMaxBytes> data{};
  };
  struct TpdoRuntime {
    bool valid = false;
    std::uint32_t can_id = 0;
    std::uint8_t transmission_type = canopen::kPdoEventProfile;
    canopen::PdoMapping mapping;
    std::array<ObjectStore::Slot, canopen::kPdoMaxEntries> slots{};
    unsigned sync_counter = 0;
    bool sent_once = false;
    canopen::PdoPayload last;
  };
  struct Slots {
    ObjectStore::Slot controlword, statusword, mode, mode_display, position_actual, velocity_actual, torque_actual,
        current_actual_permille, following_error, current_average, current_instant, error_code, error_register,
        quick_stop_option, target_position, target_velocity, target_torque, velocity_offset, torque_offset,
        home_position, homing_method, producer_heartbeat, cob_id_sync, cob_id_emcy, motor_temperature,
        output_current_limit, following_error_window, following_error_timeout, max_torque;
  };

  static constexpr std::uint8_t bit(DriveFault fault) { return static_cast<std::uint8_t>(1u << static_cast<unsigned>(fault)); }
  static std::int64_t temperature_to_drive(double celsius);  // degC -> 3201h (0.1 degC)

  void build_object_dictionary();
  void install_hooks();
  void reset_communication();
  void reset_application();
  void boot(std::chrono::nanoseconds now);
  void set_nmt(canopen::NmtState state);
  void rebuild_pdos();
  void apply_rpdo(RpdoRuntime& rpdo, std::span<const std::uint8_t> data);
  void send_tpdo(TpdoRuntime& tpdo);
  void send(const can::CanFrame& frame);
  bool on_bus() const { return !silent_ && !bus_off_until_; }

  // CiA 402
  canopen::Result<void, AbortCode> on_controlword(std::uint16_t controlword);
  void evaluate_fsa();
  cia402::DriveEvents drive_events() const;
  void raise(DriveFault fault);
  void update_statusword();
  void push_event(DriveEvent event);

  // PDO parameter rules (hooks)
  canopen::Result<void, AbortCode> on_pdo_communication(canopen::PdoDirection direction, ObjectAddress address,
                                                         std::int64_t value);
  canopen::Result<void, AbortCode> on_pdo_mapping(canopen::PdoDirection direction, ObjectAddress address,
                                                   std::int64_t value);
  bool pdo_valid(canopen::PdoDirection direction, unsigned index_offset) const;

  EmulatedDriveConfig config_;
  DriveAxis* axis_ = nullptr;
  ObjectStore store_;
  canopen::SdoServer sdo_;
  Slots slots_{};

  canopen::NmtState nmt_ = canopen::NmtState::boot_up;
  cia402::DriveStateMachine fsm_;
  canopen::HeartbeatProducer producer_;
  std::optional<canopen::HeartbeatConsumer> consumer_;
  std::array<RpdoRuntime, kPdoCount> rpdos_{};
  std::array<TpdoRuntime, kPdoCount> tpdos_{};
  bool pdos_dirty_ = true;
  std::optional<std::chrono::nanoseconds> rpdo1_deadline_;

  std::uint8_t faults_ = 0;  // DriveFault bits
  AxisFaults reported_axis_faults_{};
  std::int32_t home_shift_ = 0;  // user position (6064h) - encoder count
  std::int32_t raw_position_ = 0;
  bool homing_done_ = false;
  bool homing_error_ = false;

  bool silent_ = false;
  bool deaf_to_heartbeat_ = false;
  bool deaf_to_rpdos_ = false;
  std::optional<std::chrono::nanoseconds> bus_off_until_;

  // The call in progress (hooks run inside SdoServer / PDO writes and need them).
  FrameSink* out_ = nullptr;
  std::chrono::nanoseconds now_{};

  std::array<DriveEvent, kEventCapacity> events_{};
  std::size_t event_count_ = 0;
  std::uint64_t events_lost_ = 0;
};

}  // namespace legbench::emulator
