// CanopenMaster (canopen_master.h): construction, the nodes, events and sending, service() and the
// dispatch of what it reads, the timers, NMT. The SDO queue, the heartbeat and EMCY consumers, TPDO
// tracking and lockstep, and node configuration are in canopen_master_*.cpp.

#include <legbench/drivers/master/canopen_master.h>

#include <poll.h>

#include <cstdarg>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include <legbench/drivers/can/readiness_wait.h>
#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/drivers/master/canopen_master_node.h>

namespace legbench::master {

using namespace std::chrono_literals;
using can::CanFrame;
using canopen::CobFunction;
using canopen::NmtCommand;
using canopen::NmtState;

namespace {

constexpr std::size_t kResultsKept = 256;

}  // namespace

std::string_view to_string(NodeSetup setup) {
  switch (setup) {
    case NodeSetup::unknown: return "unknown";
    case NodeSetup::booted: return "booted";
    case NodeSetup::configuring: return "configuring";
    case NodeSetup::configured: return "configured";
    case NodeSetup::failed: return "failed";
  }
  return "unknown";
}

// ---- nodes -----------------------------------------------------------------------------------

CanopenMaster::CanopenMaster(can::Bus& bus, BusClock& clock, MasterConfig config)
    : bus_(bus),
      clock_(clock),
      config_(std::move(config)),
      bus_load_(check_bus_load(config_)),
      sync_(config_.sync_period),
      heartbeat_(config_.master_node, config_.master_heartbeat_period, NmtState::operational),
      events_(config_.event_capacity),
      results_(kResultsKept) {
  for (const NodeConfig& node : config_.nodes) {
    if (find(node.node) != nullptr) {
      throw std::invalid_argument("CanopenMaster: node " + std::to_string(node.node.value()) + " configured twice");
    }
    if (node.node == config_.master_node) {
      throw std::invalid_argument("CanopenMaster: node " + std::to_string(node.node.value()) +
                                  " is the master's own node-id");
    }
    if (node.pdos.tpdo2_every_n < canopen::kPdoSynchronousCyclicMin ||
        node.pdos.tpdo2_every_n > canopen::kPdoSynchronousCyclicMax) {
      throw std::invalid_argument("CanopenMaster: node " + std::to_string(node.node.value()) +
                                  ": tpdo2_every_n must be 1..240, not " + std::to_string(node.pdos.tpdo2_every_n));
    }
    nodes_.push_back(std::make_unique<Node>(node, config_));
  }
  for (SdoResult& result : results_) result.data.reserve(canopen::kSdoExpeditedMaxSize);
  scratch_.data.reserve(canopen::kSdoExpeditedMaxSize);
}

CanopenMaster::~CanopenMaster() = default;

CanopenMaster::Node* CanopenMaster::find(NodeId node) {
  for (auto& n : nodes_) {
    if (n->config.node == node) return n.get();
  }
  return nullptr;
}
const CanopenMaster::Node* CanopenMaster::find(NodeId node) const {
  for (const auto& n : nodes_) {
    if (n->config.node == node) return n.get();
  }
  return nullptr;
}
CanopenMaster::Node& CanopenMaster::at(NodeId node) {
  Node* n = find(node);
  if (n == nullptr) throw std::out_of_range("CanopenMaster: node " + std::to_string(node.value()) + " is not configured");
  return *n;
}
const CanopenMaster::Node& CanopenMaster::at(NodeId node) const {
  const Node* n = find(node);
  if (n == nullptr) throw std::out_of_range("CanopenMaster: node " + std::to_string(node.value()) + " is not configured");
  return *n;
}

bool CanopenMaster::has_node(NodeId node) const { return find(node) != nullptr; }
const NodeStatus& CanopenMaster::status(NodeId node) const { return at(node).status; }
const CyclicPdoSet& CanopenMaster::pdos(NodeId node) const { return at(node).config.pdos; }

std::span<std::int64_t> CanopenMaster::rpdo1_values(NodeId node) {
  Node& n = at(node);
  return {n.rpdo1.data(), n.config.pdos.rpdo1.size()};
}
std::span<const std::int64_t> CanopenMaster::tpdo1_values(NodeId node) const {
  const Node& n = at(node);
  return {n.tpdo1.data(), n.config.pdos.tpdo1.size()};
}
std::span<const std::int64_t> CanopenMaster::tpdo2_values(NodeId node) const {
  const Node& n = at(node);
  return {n.tpdo2.data(), n.config.pdos.tpdo2.size()};
}

void CanopenMaster::report(EventKind kind, std::uint8_t node, std::uint32_t code, const char* format, ...) {
  MasterEvent event;
  event.kind = kind;
  event.node = node;
  event.code = code;
  event.time = clock_.now();
  va_list args;
  va_start(args, format);
  event.set_text_v(format, args);
  va_end(args);
  events_.push(event);
}

bool CanopenMaster::send(const CanFrame& frame) {
  can::SendResult result = bus_.send(frame);
  if (result.status == can::SendStatus::would_block && config_.transmit_wait > 0ns) {
    // Tried once more when the wait ends, room or not.
    const auto deadline = std::chrono::steady_clock::now() + config_.transmit_wait;
    for (bool last_try = false; result.status == can::SendStatus::would_block && !last_try;) {
      last_try = can::wait_for(bus_.poll_fd(), POLLOUT, deadline) == can::WaitOutcome::timed_out;
      result = bus_.send(frame);
    }
  }
  if (result.ok()) {
    ++stats_.frames_sent;
    return true;
  }
  ++stats_.send_failures;
  const std::string_view status = can::to_string(result.status);
  report(EventKind::send_failed, 0, static_cast<std::uint32_t>(result.status), "frame 0x%03X not sent: %.*s",
         static_cast<unsigned>(frame.id()), static_cast<int>(status.size()), status.data());
  return false;
}

// ---- the loop --------------------------------------------------------------------------------

void CanopenMaster::service() {
  // Every frame read now arrived after the previous service() began (which read the bus empty, unless
  // it stopped at its frame budget: then the window stays open further back).
  const auto now = clock_.now();
  if (!last_service_hit_budget_) service_window_start_ = last_service_start_.value_or(now);
  last_service_start_ = now;
  last_service_hit_budget_ = true;
  for (std::size_t i = 0; i < config_.max_frames_per_service; ++i) {
    CanFrame frame;
    const can::ReceiveResult received = bus_.receive(frame, 0ns);
    if (!received.ok()) {
      last_service_hit_budget_ = false;
      break;
    }
    ++stats_.frames_received;
    handle(frame);
  }
  check_timers();
  for (auto& node : nodes_) pump_sdo(*node);
}

void CanopenMaster::handle(const CanFrame& frame) {
  if (frame.is_error()) {
    ++stats_.error_frames;
    const can::ErrorState state = bus_.error_state();
    if (state != bus_state_) {
      const std::string_view from = can::to_string(bus_state_);
      const std::string_view to = can::to_string(state);
      report(EventKind::bus_error_state, 0, static_cast<std::uint32_t>(state), "bus %.*s -> %.*s",
             static_cast<int>(from.size()), from.data(), static_cast<int>(to.size()), to.data());
      bus_state_ = state;
    }
    return;
  }
  const canopen::CobIdInfo info = canopen::classify(frame);
  const auto node_id = NodeId::from(info.node);
  Node* node = node_id ? find(*node_id) : nullptr;
  if (handle_foreign(frame, info, node)) return;
  if (node == nullptr) {
    ++stats_.ignored_frames;
    return;
  }
  switch (info.function) {
    case CobFunction::nmt_error_control: handle_heartbeat(*node, frame); break;
    case CobFunction::emcy: handle_emcy(*node, frame); break;
    case CobFunction::sdo_tx: handle_sdo(*node, frame); break;
    case CobFunction::tpdo1: handle_tpdo(*node, kTpdo1, frame); break;
    case CobFunction::tpdo2: handle_tpdo(*node, kTpdo2, frame); break;
    default: ++stats_.ignored_frames; break;
  }
}

// Neither backend hands a sender its own frames back (the virtual hub never does; a SocketCAN socket
// only with CAN_RAW_RECV_OWN_MSGS, which legbench does not set): a frame that only a master sends,
// received here, was sent by someone else.
bool CanopenMaster::handle_foreign(const CanFrame& frame, const canopen::CobIdInfo& info, Node* node) {
  const auto id = static_cast<unsigned>(frame.id());
  switch (info.function) {
    case CobFunction::nmt: {
      const auto request = canopen::decode_nmt(frame);
      const std::string_view command =
          request ? canopen::to_string(request->command) : std::string_view("an undecodable command");
      const std::uint8_t target = request && request->node ? request->node->value() : 0;
      const std::uint32_t code = frame.length() >= canopen::kNmtLength
                                     ? id | std::uint32_t{frame.payload()[0]} << 16 | std::uint32_t{frame.payload()[1]} << 24
                                     : id;
      char to[24];
      if (target == 0) {
        std::snprintf(to, sizeof to, "all nodes");
      } else {
        std::snprintf(to, sizeof to, "node %u", unsigned{target});
      }
      report(EventKind::foreign_master, target, code, "NMT command (%.*s, %s) that this master did not send: another master on the bus",
             static_cast<int>(command.size()), command.data(), to);
      return true;
    }
    case CobFunction::sync:
      report(EventKind::foreign_master, 0, id, "SYNC (0x%03X) that this master did not send: another master on the bus", id);
      return true;
    case CobFunction::rpdo1:
    case CobFunction::rpdo2:
    case CobFunction::rpdo3:
    case CobFunction::rpdo4:
      if (node == nullptr) return false;  // another node's business (the hip robot's clock is ours, and not echoed)
      report(EventKind::foreign_master, info.node, id,
             "RPDO 0x%03X to node %u that this master did not send: another master on the bus", id, unsigned{info.node});
      return true;
    case CobFunction::sdo_rx: {
      if (node == nullptr) return false;
      // The command specifier and the multiplexer of an initiate request (CiA 301 7.2.4.3), for the text.
      const auto bytes = frame.payload();
      const unsigned ccs = bytes.empty() ? 0 : bytes[0] >> 5;
      const char* what = ccs == 1 ? "write" : ccs == 2 ? "read" : ccs == 4 ? "abort" : "segment";
      const unsigned index = bytes.size() >= 3 ? unsigned{bytes[1]} | unsigned{bytes[2]} << 8 : 0;
      const unsigned sub = bytes.size() >= 4 ? bytes[3] : 0;
      report(EventKind::foreign_sdo_request, info.node, id,
             "SDO request 0x%03X (%s 0x%04X:%02X) to node %u that this master did not send: another SDO client on the bus",
             id, what, index, sub, unsigned{info.node});
      return true;
    }
    case CobFunction::nmt_error_control:
      if (info.node != config_.master_node.value()) return false;
      report(EventKind::duplicate_node, info.node, id,
             "heartbeat 0x%03X with this master's own node-id %u: duplicate node id %u on the bus", id,
             unsigned{info.node}, unsigned{info.node});
      return true;
    case CobFunction::emcy: {
      if (node != nullptr) return false;
      const auto emcy = canopen::decode_emcy(frame);
      if (!emcy) return false;
      const std::string_view name = canopen::emcy_code_name(emcy->error_code);
      report(EventKind::unknown_node_emcy, info.node, emcy->error_code,
             "EMCY 0x%04X %.*s from node %u, which this master does not run", static_cast<unsigned>(emcy->error_code),
             static_cast<int>(name.size()), name.data(), unsigned{info.node});
      return true;
    }
    default:
      return false;
  }
}

void CanopenMaster::check_timers() {
  const auto now = clock_.now();
  for (auto& node : nodes_) {
    if (const auto timeout = node->heartbeat.check(now)) {
      node->status.heartbeat_lost = true;
      report(EventKind::heartbeat_lost, node->config.node.value(), 0, "no heartbeat within %.1f ms",
             static_cast<double>(node->config.heartbeat_consumer_time.count()) * 1e-6);
    }
    if (auto aborted = node->sdo.check_timeout(now)) {
      if (aborted->frame) send(*aborted->frame);
      node->sdo_response_owed = false;
      SdoResult& result = fresh_scratch(*node);
      result.object = aborted->object;
      result.abort = aborted->code;
      result.origin = aborted->origin;
      finish_sdo(*node, result);
    }
  }
  if (config_.master_heartbeat_period > 0ns) {
    if (const auto beat = heartbeat_.due(now)) send(*beat);
  }
}

// ---- NMT -------------------------------------------------------------------------------------

namespace {
bool stops_pdos(NmtCommand command) { return command != NmtCommand::start_remote_node; }

// The state a node reports once it has taken `command` (a reset: after its boot-up).
NmtState state_after(NmtCommand command) {
  switch (command) {
    case NmtCommand::start_remote_node: return NmtState::operational;
    case NmtCommand::stop_remote_node: return NmtState::stopped;
    case NmtCommand::enter_pre_operational:
    case NmtCommand::reset_node:
    case NmtCommand::reset_communication: return NmtState::pre_operational;
  }
  return NmtState::pre_operational;
}
bool is_reset(NmtCommand command) {
  return command == NmtCommand::reset_node || command == NmtCommand::reset_communication;
}
}  // namespace

void CanopenMaster::note_command(Node& node, NmtCommand command) {
  node.commanded_nmt = state_after(command);
  node.nmt_confirmed = false;
  if (is_reset(command)) node.boot_up_expected = true;
}

// A node just started answers the SYNCs from now on: what it owed before is no answer to wait for.
void CanopenMaster::forget_owed_answers(Node& node) {
  node.tpdo1_unanswered_syncs = 0;
  node.owed_at_last_sync = 0;
  node.steady_owed_syncs = 0;
  node.tpdo1_since_sync = false;
}

void CanopenMaster::nmt(NmtCommand command, NodeId node) {
  Node& n = at(node);
  send(canopen::encode_nmt(command, node));
  note_command(n, command);
  if (command == NmtCommand::start_remote_node) {
    n.status.pdos_expected = n.status.setup == NodeSetup::configured;
    n.tpdo2_phase.reset();  // the node counts SYNCs anew
    n.tpdo1_since_start = false;
    forget_owed_answers(n);
  } else if (stops_pdos(command)) {
    n.status.pdos_expected = false;
    n.tpdo1_owed = n.tpdo2_owed = false;
  }
}

void CanopenMaster::nmt_all(NmtCommand command) {
  send(canopen::encode_nmt_all(command));
  for (auto& n : nodes_) {
    note_command(*n, command);
    if (command == NmtCommand::start_remote_node) {
      n->status.pdos_expected = n->status.setup == NodeSetup::configured;
      n->tpdo2_phase.reset();
      n->tpdo1_since_start = false;
      forget_owed_answers(*n);
    } else {
      n->status.pdos_expected = false;
      n->tpdo1_owed = n->tpdo2_owed = false;
    }
  }
}

}  // namespace legbench::master
