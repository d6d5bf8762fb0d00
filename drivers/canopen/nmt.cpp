#include <legbench/drivers/canopen/nmt.h>

#include <array>
#include <ostream>

namespace legbench::canopen {

namespace {

constexpr std::uint8_t byte_of(NmtCommand command) { return static_cast<std::uint8_t>(command); }
constexpr std::uint8_t byte_of(NmtState state) { return static_cast<std::uint8_t>(state); }

// The node-id of a frame on 700h + node-id, or the reason it is not an error-control frame.
Result<NodeId, DecodeError> error_control_node(const CanFrame& frame) {
  if (frame.is_fd() || frame.is_error() || frame.is_extended()) return fail(DecodeError::wrong_frame_kind);
  const CobIdInfo info = classify(frame.id());
  if (info.function != CobFunction::nmt_error_control) return fail(DecodeError::wrong_cob_id);
  return *NodeId::from(info.node);
}

}  // namespace

// ---- module control --------------------------------------------------------------------------

bool is_known(NmtCommand command) {
  switch (command) {
    case NmtCommand::start_remote_node:
    case NmtCommand::stop_remote_node:
    case NmtCommand::enter_pre_operational:
    case NmtCommand::reset_node:
    case NmtCommand::reset_communication: return true;
  }
  return false;
}

std::string_view to_string(NmtCommand command) {
  switch (command) {
    case NmtCommand::start_remote_node: return "start remote node";
    case NmtCommand::stop_remote_node: return "stop remote node";
    case NmtCommand::enter_pre_operational: return "enter pre-operational";
    case NmtCommand::reset_node: return "reset node";
    case NmtCommand::reset_communication: return "reset communication";
  }
  return "unknown NMT command";
}

std::ostream& operator<<(std::ostream& out, NmtCommand command) { return out << to_string(command); }

CanFrame encode_nmt(NmtCommand command, NodeId node) {
  return CanFrame::data(kCobIdNmt, IdFormat::standard, {byte_of(command), node.value()});
}

CanFrame encode_nmt_all(NmtCommand command) {
  return CanFrame::data(kCobIdNmt, IdFormat::standard, {byte_of(command), kNmtAllNodes});
}

CanFrame encode(const NmtRequest& request) {
  return request.node ? encode_nmt(request.command, *request.node) : encode_nmt_all(request.command);
}

Result<NmtRequest, DecodeError> decode_nmt(const CanFrame& frame) {
  if (!is_classic_standard_data(frame)) return fail(DecodeError::wrong_frame_kind);
  if (frame.id() != kCobIdNmt) return fail(DecodeError::wrong_cob_id);
  const auto payload = frame.payload();
  if (payload.size() != kNmtLength) return fail(DecodeError::wrong_length);
  const auto command = static_cast<NmtCommand>(payload[0]);
  if (!is_known(command)) return fail(DecodeError::unknown_command);
  if (payload[1] == kNmtAllNodes) return NmtRequest{command, std::nullopt};
  const std::optional<NodeId> node = NodeId::from(payload[1]);
  if (!node) return fail(DecodeError::invalid_value);
  return NmtRequest{command, node};
}

// ---- states ----------------------------------------------------------------------------------

bool is_known(NmtState state) {
  switch (state) {
    case NmtState::boot_up:
    case NmtState::stopped:
    case NmtState::operational:
    case NmtState::pre_operational: return true;
  }
  return false;
}

std::string_view to_string(NmtState state) {
  switch (state) {
    case NmtState::boot_up: return "boot-up";
    case NmtState::stopped: return "stopped";
    case NmtState::operational: return "operational";
    case NmtState::pre_operational: return "pre-operational";
  }
  return "unknown NMT state";
}

std::ostream& operator<<(std::ostream& out, NmtState state) { return out << to_string(state); }

NmtState apply(NmtCommand command, NmtState current) {
  switch (command) {
    // Every state accepts every command (CiA 301 NMT state machine); the resets re-initialise.
    case NmtCommand::start_remote_node: return NmtState::operational;
    case NmtCommand::stop_remote_node: return NmtState::stopped;
    case NmtCommand::enter_pre_operational: return NmtState::pre_operational;
    case NmtCommand::reset_node:
    case NmtCommand::reset_communication: return NmtState::boot_up;
  }
  return current;  // an unknown command changes nothing
}

// ---- heartbeat and boot-up -------------------------------------------------------------------

CanFrame encode_heartbeat(NodeId node, NmtState state) {
  return CanFrame::data(cob_id(CobFunction::nmt_error_control, node), IdFormat::standard, {byte_of(state)});
}

CanFrame encode_boot_up(NodeId node) { return encode_heartbeat(node, NmtState::boot_up); }

Result<Heartbeat, DecodeError> decode_heartbeat(const CanFrame& frame) {
  const auto node = error_control_node(frame);
  if (!node) return fail(node.error());
  if (frame.is_remote()) return fail(DecodeError::wrong_frame_kind);  // a node guarding request
  const auto payload = frame.payload();
  if (payload.size() != kErrorControlLength) return fail(DecodeError::wrong_length);
  // Bit 7 is reserved (0) in heartbeats; set, it is a node guarding answer.
  const auto state = static_cast<NmtState>(payload[0]);
  if (!is_known(state)) return fail(DecodeError::invalid_value);
  return Heartbeat{*node, state};
}

// ---- node guarding ---------------------------------------------------------------------------

CanFrame encode_guard_request(NodeId node) {
  return CanFrame::remote(cob_id(CobFunction::nmt_error_control, node), IdFormat::standard, kErrorControlLength);
}

Result<NodeId, DecodeError> decode_guard_request(const CanFrame& frame) {
  const auto node = error_control_node(frame);
  if (!node) return fail(node.error());
  if (!frame.is_remote()) return fail(DecodeError::wrong_frame_kind);
  // CiA 301 asks for a DLC of 1; a requested length of 0 is common enough to accept.
  if (frame.length() > kErrorControlLength) return fail(DecodeError::wrong_length);
  return *node;
}

CanFrame encode_guard_response(const GuardResponse& response) {
  const auto byte = static_cast<std::uint8_t>((response.toggle ? kGuardToggleBit : 0) | byte_of(response.state));
  return CanFrame::data(cob_id(CobFunction::nmt_error_control, response.node), IdFormat::standard, {byte});
}

Result<GuardResponse, DecodeError> decode_guard_response(const CanFrame& frame) {
  const auto node = error_control_node(frame);
  if (!node) return fail(node.error());
  if (frame.is_remote()) return fail(DecodeError::wrong_frame_kind);
  const auto payload = frame.payload();
  if (payload.size() != kErrorControlLength) return fail(DecodeError::wrong_length);
  const auto state = static_cast<NmtState>(payload[0] & kGuardStateMask);
  // Boot-up (00h) is not an answer to a guarding request.
  if (!is_known(state) || state == NmtState::boot_up) return fail(DecodeError::invalid_value);
  return GuardResponse{*node, state, (payload[0] & kGuardToggleBit) != 0};
}

}  // namespace legbench::canopen
