#pragma once
// A CiA 402 servo drive slave that legbench did not write: the second implementation the bench is
// tested against, written from CiA 301 (object dictionary, SDO server expedited and segmented, NMT,
// heartbeat producer, SYNC-triggered TPDOs, RPDOs with the RPDO event timer as deadline) and CiA 402
// (controlword / statusword state machine, csp). It shares no code with legbench's CANopen stack or
// its emulator (drivers/canopen, drivers/emulator): only the CAN frame type. The motor model has no
// leg: the position follows the target (reached one SYNC after it came), no torque, no velocity.
//
// Object sets (SlaveObjects): what a drive maker may ship.
//   mandatory  CiA 301 and CiA 402's mandatory objects (1000h, 1001h, 1017h, 1018h:01, the PDO
//              records without their optional sub-indices; 6040h, 6041h, 6060h, 6061h, 6064h, 607Ah,
//              6502h) — and nothing else
//   bench      mandatory + the standard objects the bench's cia402 profile requires (1400h:05, 6072h,
//              6077h, 606Ch, 60B2h, 6071h), none of its optional ones
//   full       bench + the optional standard ones (1016h, 1018h:02-04, 60C2h, 6065h, 6080h, 605Ah)
// Quirks (SlaveOptions) make it behave as some real slaves do: late SDO answers, segmented uploads of
// values an expedited one would carry, a boot-up sent twice.

#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <legbench/drivers/can/can_frame.h>

namespace legbench::test {

enum class SlaveObjects : std::uint8_t { mandatory, bench, full };

struct SlaveOptions {
  std::uint8_t node = 1;
  SlaveObjects objects = SlaveObjects::full;
  std::vector<std::uint32_t> omit{};  // (index << 8) | sub of objects left out
  std::uint32_t vendor_id = 0x00000ABC;
  std::uint32_t product_code = 0x00001234;
  std::int32_t initial_position = 0;  // 6064h at power-on (increments)
  std::chrono::milliseconds sdo_delay{0};
  bool segmented_uploads = false;
  bool boot_up_twice = false;  // every boot-up is followed by a second one 5 ms later
  // Lockstep: the bench's time moves with its SYNCs, so the slave's does too once they come (its
  // heartbeat and RPDO deadline counted in SYNC periods); 0 = wall time throughout.
  std::chrono::milliseconds lockstep_period{0};
};

class IndependentCia402Slave {
 public:
  using Clock = std::chrono::steady_clock;
  explicit IndependentCia402Slave(SlaveOptions options);

  // Power-on: the boot-up. Frames to send are appended to `out`.
  void power_on(Clock::time_point now, std::vector<can::CanFrame>& out);
  void on_frame(const can::CanFrame& frame, Clock::time_point now, std::vector<can::CanFrame>& out);
  // Timers: heartbeat, delayed SDO answers, the RPDO deadline.
  void on_time(Clock::time_point now, std::vector<can::CanFrame>& out);

 private:
  enum class Access : std::uint8_t { ro, rw };
  struct Entry {
    std::uint8_t size = 4;  // bytes
    Access access = Access::rw;
    std::uint32_t value = 0;
    bool mappable = false;
  };
  enum class Nmt : std::uint8_t { pre_operational, operational, stopped };
  enum class State : std::uint8_t {
    switch_on_disabled, ready_to_switch_on, switched_on, operation_enabled, quick_stop_active, fault
  };
  struct Segmented {
    bool upload = false;
    std::uint32_t key = 0;
    std::vector<std::uint8_t> data{};
    std::size_t offset = 0;
    bool toggle = false;
  };
  struct Delayed {
    Clock::time_point due;
    can::CanFrame frame;
  };

  void build_dictionary();
  void add(std::uint16_t index, std::uint8_t sub, std::uint8_t size, Access access, std::uint32_t value,
           bool mappable = false);
  void reset_communication();
  void boot_up(Clock::time_point now, std::vector<can::CanFrame>& out);
  double time_s(Clock::time_point now) const;

  void handle_nmt(const can::CanFrame& frame, Clock::time_point now, std::vector<can::CanFrame>& out);
  void handle_sync(Clock::time_point now, std::vector<can::CanFrame>& out);
  void handle_rpdo(unsigned number, const can::CanFrame& frame, Clock::time_point now);
  void handle_sdo(const can::CanFrame& frame, Clock::time_point now);
  void answer(std::array<std::uint8_t, 8> bytes, Clock::time_point now);
  void abort(std::uint32_t key, std::uint32_t code, Clock::time_point now);
  // A download's bytes into the dictionary: 0 or the abort code.
  std::uint32_t write(std::uint32_t key, const std::vector<std::uint8_t>& bytes);
  std::uint32_t check_mapping_entry(std::uint32_t entry) const;
  void apply_controlword(std::uint16_t controlword);
  std::uint16_t statusword() const;
  void fault(std::uint16_t emcy_code, std::vector<can::CanFrame>& out);

  std::uint32_t value(std::uint32_t key) const;
  void set(std::uint32_t key, std::uint32_t value);
  bool has(std::uint32_t key) const { return dictionary_.count(key) != 0; }

  SlaveOptions options_;
  std::map<std::uint32_t, Entry> dictionary_;
  Nmt nmt_ = Nmt::pre_operational;
  State state_ = State::switch_on_disabled;
  std::uint16_t last_controlword_ = 0;
  std::optional<Segmented> transfer_{};
  std::deque<Delayed> delayed_{};
  Clock::time_point started_{};
  std::optional<Clock::time_point> first_sync_{};
  std::uint64_t syncs_ = 0;
  double next_heartbeat_s_ = 0.0;
  std::optional<double> last_rpdo_s_{};
  std::array<unsigned, 4> tpdo_sync_count_{};
  std::int32_t latched_target_ = 0;
  std::optional<Clock::time_point> second_boot_up_{};
};

// "6072:00" -> (0x6072 << 8) | 0x00; nullopt when it does not parse.
std::optional<std::uint32_t> parse_object_key(const std::string& text);

}  // namespace legbench::test
