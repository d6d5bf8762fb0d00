#pragma once
// Network management, CiA 301 7.2.8:
//   - NMT module control (7.2.8.3.1): the master's commands, COB-ID 000h, 2 bytes
//     [command specifier, node-id], node-id 0 = every node;
//   - the NMT states a node reports and how the commands move it between them (NMT state machine);
//   - NMT error control (7.2.8.3.2) on COB-ID 700h + node-id: heartbeat (1 byte: the state),
//     boot-up (a heartbeat with state 00h, sent once on entering pre-operational), and node guarding
//     (the master's remote frame, the node's 1-byte answer: bit 7 toggle, bits 6..0 state).
// Pure codecs; the timing of heartbeats is in heartbeat.h.

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string_view>

#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/drivers/canopen/decode_error.h>
#include <legbench/drivers/canopen/result.h>

namespace legbench::canopen {

// ---- NMT module control (CiA 301 7.2.8.3.1) --------------------------------------------------

enum class NmtCommand : std::uint8_t {
  start_remote_node = 0x01,      // -> operational
  stop_remote_node = 0x02,       // -> stopped
  enter_pre_operational = 0x80,  // -> pre-operational
  reset_node = 0x81,             // application and communication reset, then boot-up
  reset_communication = 0x82,    // communication reset, then boot-up
};

inline constexpr std::size_t kNmtLength = 2;     // [command specifier, node-id]
inline constexpr std::uint8_t kNmtAllNodes = 0;  // node-id 0 in an NMT command: every node

bool is_known(NmtCommand command);
std::string_view to_string(NmtCommand command);
std::ostream& operator<<(std::ostream& out, NmtCommand command);

struct NmtRequest {
  NmtCommand command = NmtCommand::start_remote_node;
  std::optional<NodeId> node;  // the addressed node; empty = all nodes (node-id 0 on the wire)
  bool addresses(NodeId receiver) const { return !node || *node == receiver; }
  friend bool operator==(const NmtRequest&, const NmtRequest&) = default;
};

CanFrame encode_nmt(NmtCommand command, NodeId node);
CanFrame encode_nmt_all(NmtCommand command);
CanFrame encode(const NmtRequest& request);
Result<NmtRequest, DecodeError> decode_nmt(const CanFrame& frame);

// ---- NMT states --------------------------------------------------------------------------------

// The state byte of heartbeat and node guarding messages (CiA 301 7.2.8.3.2).
enum class NmtState : std::uint8_t {
  boot_up = 0x00,  // only in the boot-up message: the node has just initialised
  stopped = 0x04,
  operational = 0x05,
  pre_operational = 0x7F,
};

bool is_known(NmtState state);
std::string_view to_string(NmtState state);
std::ostream& operator<<(std::ostream& out, NmtState state);

// The NMT state machine as a table of pure transitions (CiA 301 NMT state machine): where a node in
// `current` goes on `command`. Reset node / reset communication pass through initialisation, which
// ends with the boot-up message: the result is NmtState::boot_up, and the node is pre-operational
// as soon as that message has gone out (see after_boot_up()).
NmtState apply(NmtCommand command, NmtState current);
constexpr NmtState after_boot_up() { return NmtState::pre_operational; }

// ---- NMT error control: heartbeat and boot-up (CiA 301 7.2.8.3.2.2, 7.2.8.3.2.3) ---------------

inline constexpr std::size_t kErrorControlLength = 1;

struct Heartbeat {
  NodeId node;
  NmtState state;
  bool is_boot_up() const { return state == NmtState::boot_up; }
  friend bool operator==(const Heartbeat&, const Heartbeat&) = default;
};

CanFrame encode_heartbeat(NodeId node, NmtState state);
CanFrame encode_boot_up(NodeId node);  // the heartbeat of state 00h
// A data frame on 701h..77Fh with one byte holding a known state and bit 7 clear.
Result<Heartbeat, DecodeError> decode_heartbeat(const CanFrame& frame);

// ---- NMT error control: node guarding (CiA 301 7.2.8.3.2.1) ------------------------------------

inline constexpr std::uint8_t kGuardToggleBit = 1u << 7;  // alternates from 0 with every answer
inline constexpr std::uint8_t kGuardStateMask = 0x7F;     // bits 6..0: the NMT state

struct GuardResponse {
  NodeId node;
  NmtState state;
  bool toggle = false;
  friend bool operator==(const GuardResponse&, const GuardResponse&) = default;
};

CanFrame encode_guard_request(NodeId node);  // remote frame on 700h + node-id, DLC 1
Result<NodeId, DecodeError> decode_guard_request(const CanFrame& frame);
CanFrame encode_guard_response(const GuardResponse& response);
Result<GuardResponse, DecodeError> decode_guard_response(const CanFrame& frame);

}  // namespace legbench::canopen
