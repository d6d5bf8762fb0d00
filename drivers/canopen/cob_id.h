#pragma once
// Node-ids and COB-IDs of the CiA 301 pre-defined connection set of CiA 301: an 11-bit
// identifier is a 4-bit function code followed by a 7-bit node-id,
//     COB-ID = function code << 7 | node-id,
// except for the broadcast objects NMT (000h), SYNC (080h) and TIME (100h), which carry no node-id.
// classify() tells which service and node a received frame belongs to.

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string_view>

#include <legbench/drivers/can/can_frame.h>

namespace legbench::canopen {

using can::CanFrame;
using can::IdFormat;

// Node-ids 1..127 (CiA 301; 0 is reserved, and addresses "all nodes" in NMT commands).
inline constexpr unsigned kMinNodeId = 1;
inline constexpr unsigned kMaxNodeId = 127;
constexpr bool is_valid_node_id(unsigned value) { return value >= kMinNodeId && value <= kMaxNodeId; }

// A node-id that is valid by construction: from a literal, checked at compile time (NodeId{5}, or a
// plain 5 where a NodeId is expected), or at run time with NodeId::from().
class NodeId {
 public:
  consteval NodeId(int value) : value_(static_cast<std::uint8_t>(value)) {  // NOLINT: implicit
    if (!is_valid_node_id(static_cast<unsigned>(value))) {
      throw std::invalid_argument("a CANopen node-id must be 1..127");  // a compile error here
    }
  }
  static constexpr std::optional<NodeId> from(unsigned value) {
    if (!is_valid_node_id(value)) return std::nullopt;
    return NodeId(Checked{}, static_cast<std::uint8_t>(value));
  }
  constexpr std::uint8_t value() const { return value_; }
  friend constexpr auto operator<=>(NodeId, NodeId) = default;

 private:
  struct Checked {};
  constexpr NodeId(Checked, std::uint8_t value) : value_(value) {}
  std::uint8_t value_;
};

std::ostream& operator<<(std::ostream& out, NodeId node);  // "node 5"

// Function codes: the COB-ID of a service, before the node-id is added (CiA 301 pre-defined connection set).
inline constexpr std::uint32_t kFunctionCodeShift = 7;    // function code: bits 10..7
inline constexpr std::uint32_t kNodeIdMask = kMaxNodeId;  // node-id: bits 6..0
inline constexpr std::uint32_t kCobIdNmt = 0x000;         // NMT module control (7.2.8.3.1)
inline constexpr std::uint32_t kCobIdSync = 0x080;        // SYNC (7.2.5), default of 1005h
inline constexpr std::uint32_t kCobIdEmcyBase = 0x080;    // EMCY 081h..0FFh (7.2.7), 1014h
inline constexpr std::uint32_t kCobIdTime = 0x100;        // TIME (7.2.6), default of 1012h
inline constexpr std::uint32_t kCobIdTpdo1Base = 0x180;   // TPDO1..4: node -> master (7.2.2)
inline constexpr std::uint32_t kCobIdRpdo1Base = 0x200;   // RPDO1..4: master -> node
inline constexpr std::uint32_t kCobIdTpdo2Base = 0x280;
inline constexpr std::uint32_t kCobIdRpdo2Base = 0x300;
inline constexpr std::uint32_t kCobIdTpdo3Base = 0x380;
inline constexpr std::uint32_t kCobIdRpdo3Base = 0x400;
inline constexpr std::uint32_t kCobIdTpdo4Base = 0x480;
inline constexpr std::uint32_t kCobIdRpdo4Base = 0x500;
inline constexpr std::uint32_t kCobIdSdoTxBase = 0x580;            // SDO server -> client (7.2.4)
inline constexpr std::uint32_t kCobIdSdoRxBase = 0x600;            // SDO client -> server
inline constexpr std::uint32_t kCobIdNmtErrorControlBase = 0x700;  // heartbeat, boot-up, guarding

enum class CobFunction : std::uint8_t {
  nmt,
  sync,
  time,
  emcy,
  tpdo1,
  tpdo2,
  tpdo3,
  tpdo4,
  rpdo1,
  rpdo2,
  rpdo3,
  rpdo4,
  sdo_tx,             // server -> client: SDO responses
  sdo_rx,             // client -> server: SDO requests
  nmt_error_control,  // heartbeat, boot-up, node guarding
  unknown,            // not in the pre-defined connection set (LSS, a node-id of 0, FD, 29-bit ...)
};

std::string_view to_string(CobFunction function);
constexpr bool is_broadcast(CobFunction function) {
  return function == CobFunction::nmt || function == CobFunction::sync || function == CobFunction::time;
}

// The COB-ID of a service of a node (for NMT, SYNC and TIME the fixed broadcast identifier).
// std::invalid_argument for CobFunction::unknown.
std::uint32_t cob_id(CobFunction function, NodeId node);
// TPDO / RPDO 1..4 of the pre-defined connection set; std::invalid_argument otherwise.
CobFunction tpdo_function(unsigned pdo_number);
CobFunction rpdo_function(unsigned pdo_number);

struct CobIdInfo {
  CobFunction function = CobFunction::unknown;
  std::uint8_t node = 0;  // 1..127; 0 for broadcast services and for unknown identifiers
  friend constexpr bool operator==(const CobIdInfo&, const CobIdInfo&) = default;
};

// Which service an 11-bit identifier belongs to.
CobIdInfo classify(std::uint32_t standard_id);
// The same for a frame: classic data and remote frames with 11-bit identifiers only; CAN FD, error
// frames and 29-bit identifiers are CobFunction::unknown.
CobIdInfo classify(const CanFrame& frame);

// A classic data frame with an 11-bit identifier: the only kind CiA 301 services send (node guarding
// requests excepted, which are remote frames).
inline bool is_classic_standard_data(const CanFrame& frame) {
  return frame.kind() == can::FrameKind::data && !frame.is_extended();
}

}  // namespace legbench::canopen
