#pragma once
// MasterEvent: the one event type the master reports everything through (boot-up, NMT state,
// heartbeat lost / resumed, EMCY, drive fault, SDO abort, identity mismatch, missing TPDO, bus error
// state, ...), for the daemon's supervisor and the logs. EventQueue: a bounded first-in first-out
// queue of them, allocated once; when the reader falls behind the OLDEST events are dropped and
// counted (the newest say most about the state the bench is in now).
//
// The text is held in place (a fixed buffer, cut to fit) so that reporting an event on the cyclic
// path allocates nothing; it is formatted with snprintf from names that are string_views.

#include <array>
#include <chrono>
#include <cstdarg>
#include <cstdint>
#include <iosfwd>
#include <string_view>
#include <vector>

namespace legbench::master {

enum class EventKind : std::uint8_t {
  boot_up,              // a node sent its boot-up message (it needs configuring again)
  nmt_state,            // a node's heartbeat reports another NMT state; code = the state byte
  heartbeat_lost,       // no heartbeat within the consumer time
  heartbeat_resumed,    // the first heartbeat after a loss
  emcy,                 // code = EMCY error code; text: name and error register
  drive_fault,          // a CiA 402 drive went to Fault; code = the last EMCY code of that node
  drive_state,          // a CiA 402 drive changed state; code = cia402::State
  sdo_abort,            // an SDO transfer ended with an abort; code = the CiA 301 abort code
  identity_mismatch,    // 1000h / 1018h differ from the expected values; code = the value read
  configured,           // a node's configuration (identity, heartbeat, PDOs) is done
  configuration_failed, // ... did not succeed; the text says why
  drive_configured,     // the drive profile writes and the mode check are done
  mode_mismatch,        // 6061h does not show the mode written to 6060h; code = 6061h
  homing_done,          // homing method 37 finished; code = the home position written
  homing_failed,
  missing_tpdo,         // a node's TPDO did not arrive for a SYNC; code = the PDO number
  node_answering,       // a node reported missing answers again
  pdo_error,            // a TPDO that does not unpack (too short); code = the PDO number
  malformed_frame,      // a frame on a node's COB-ID that does not decode; code = the CAN id
  bus_error_state,      // the bus's fault-confinement state changed; code = can::ErrorState
  send_failed,          // the bus refused a frame; code = can::SendStatus
  bus_load,             // the configuration does not fit the bus (explain() text cut to fit)
  // Frames that say someone else is on the bus (canopen_master.h, "Foreign traffic"):
  foreign_master,       // NMT, SYNC or an RPDO to one of our nodes that this master did not send; code = CAN id
                        //   (NMT: | command byte << 16 | node byte << 24)
  foreign_sdo_request,  // an SDO request to one of our nodes that this master did not send; code = CAN id
  unexpected_sdo_response,  // an SDO response with no transfer of ours running; code = CAN id
  unknown_node_emcy,    // an EMCY from a node this master does not run; code = EMCY error code
  duplicate_node,       // two nodes answer with one node-id; code = the CAN id that showed it
  unexpected_nmt_state, // a heartbeat reports a state the master did not command; code = the state byte
  unexpected_boot_up,   // a boot-up the master did not cause (no reset sent to the node)
  tpdo_length,          // a TPDO of another length than its mapping (values not taken); code = the PDO number
                        //   | its length << 8 | the mapped length << 16 (bytes)
  drive_left_enabled,   // a CiA 402 drive left Operation enabled without the master asking; code = cia402::State
};

std::string_view to_string(EventKind kind);

struct MasterEvent {
  static constexpr std::size_t kTextCapacity = 160;

  EventKind kind = EventKind::boot_up;
  std::uint8_t node = 0;  // 1..127; 0 = the bus or the master itself
  std::uint32_t code = 0;
  std::chrono::nanoseconds time{0};  // the master's clock (BusClock)

  std::string_view text() const { return {text_.data(), text_length_}; }
  // printf-style; cut at kTextCapacity - 1 characters.
  void set_text(const char* format, ...) __attribute__((format(printf, 2, 3)));
  void set_text_v(const char* format, va_list args);

 private:
  std::array<char, kTextCapacity> text_{};
  std::size_t text_length_ = 0;
};

// "12.345678 s node 2 emcy 0x8611: following error, error register 0x21"
std::ostream& operator<<(std::ostream& out, const MasterEvent& event);

class EventQueue {
 public:
  explicit EventQueue(std::size_t capacity);

  // Never fails: a full queue drops its oldest event.
  void push(const MasterEvent& event);
  bool pop(MasterEvent& event);
  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return slots_.size(); }
  std::uint64_t dropped() const { return dropped_; }
  std::uint64_t pushed() const { return pushed_; }

 private:
  std::vector<MasterEvent> slots_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  std::uint64_t dropped_ = 0;
  std::uint64_t pushed_ = 0;
};

}  // namespace legbench::master
