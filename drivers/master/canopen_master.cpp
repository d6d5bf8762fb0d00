#include <legbench/drivers/master/canopen_master.h>

#include <poll.h>

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/drivers/canopen/object_dictionary.h>
#include <legbench/drivers/canopen/sdo_abort.h>

namespace legbench::master {

using namespace std::chrono_literals;
using can::CanFrame;
using canopen::AbortCode;
using canopen::AbortOrigin;
using canopen::CobFunction;
using canopen::HeartbeatEvent;
using canopen::NmtCommand;
using canopen::NmtState;

namespace {

// Answers a drive may owe before older SYNCs are taken as lost (a lost TPDO1 is the supervisor's:
// missing_tpdo_cycles; a drive emulated on a stalled host is allowed up to kHostStallLimit_s, 250
// SYNCs at 2 ms): 1 s at 2 ms.
constexpr unsigned kMaxUnansweredSyncs = 512;
// SYNCs in a row that a drive answered while owing no fewer older answers than at the SYNC before:
// then one was lost on the way (a dropped frame), not late — a drive that fell behind catches up, in
// bursts that leave it owing fewer.
constexpr unsigned kLostAnswerSyncs = 16;

constexpr std::size_t kResultsKept = 256;

// EventKind::tpdo_length's code: the PDO number, the frame's length << 8, the mapped length << 16.
std::uint32_t tpdo_length_code(unsigned number, std::size_t length, std::size_t mapped) {
  return number | static_cast<std::uint32_t>(length) << 8 | static_cast<std::uint32_t>(mapped) << 16;
}
constexpr unsigned kTpdo1 = 1;
constexpr unsigned kTpdo2 = 2;

// The CiA 301 text of an abort code without allocating (unknown codes get a fixed text).
std::string_view abort_name(AbortCode code) {
  return canopen::known_abort_code_name(code).value_or("abort code not defined by CiA 301");
}

// "generic, current" into `out`, without allocating.
void error_register_names(std::uint8_t reg, char* out, std::size_t size) {
  static constexpr std::pair<std::uint8_t, const char*> kBits[] = {
      {canopen::kErrorRegisterGeneric, "generic"},         {canopen::kErrorRegisterCurrent, "current"},
      {canopen::kErrorRegisterVoltage, "voltage"},         {canopen::kErrorRegisterTemperature, "temperature"},
      {canopen::kErrorRegisterCommunication, "communication"}, {canopen::kErrorRegisterDeviceProfile, "device profile"},
      {canopen::kErrorRegisterReserved, "reserved"},       {canopen::kErrorRegisterManufacturer, "manufacturer"},
  };
  std::size_t used = 0;
  out[0] = '\0';
  for (const auto& [bit, name] : kBits) {
    if ((reg & bit) == 0) continue;
    const int n = std::snprintf(out + used, size - used, "%s%s", used == 0 ? "" : ", ", name);
    if (n < 0 || static_cast<std::size_t>(n) >= size - used) break;
    used += static_cast<std::size_t>(n);
  }
  if (used == 0) std::snprintf(out, size, "none");
}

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

// ---- bus load --------------------------------------------------------------------------------

canopen::BusLoadConfig bus_load_config(const MasterConfig& config) {
  canopen::BusLoadConfig load;
  load.bitrate_bps = config.bitrate_bps;
  load.sync_period = config.sync_period;
  load.master_node = config.master_node;
  load.master_heartbeat_period = config.master_heartbeat_period;
  load.sdo_frames_per_s = config.sdo_frames_per_s_allowance;
  for (const NodeConfig& node : config.nodes) {
    canopen::NodeLoad n{.node = node.node};
    const CyclicPdoSet& pdos = node.pdos;
    if (!pdos.rpdo1.empty()) {
      n.pdos.push_back({.direction = canopen::PdoDirection::receive, .number = 1,
                        .data_bytes = pdos.rpdo1.byte_length(), .transmission = canopen::SyncEvery{1}});
    }
    if (!pdos.tpdo1.empty()) {
      n.pdos.push_back({.direction = canopen::PdoDirection::transmit, .number = 1,
                        .data_bytes = pdos.tpdo1.byte_length(), .transmission = canopen::SyncEvery{1}});
    }
    if (!pdos.tpdo2.empty()) {
      n.pdos.push_back({.direction = canopen::PdoDirection::transmit, .number = 2,
                        .data_bytes = pdos.tpdo2.byte_length(),
                        .transmission = canopen::SyncEvery{pdos.tpdo2_every_n}});
    }
    n.heartbeat_period = node.heartbeat_period;
    load.nodes.push_back(std::move(n));
  }
  load.nodes.insert(load.nodes.end(), config.other_bus_traffic.begin(), config.other_bus_traffic.end());
  return load;
}

BusLoadCheck check_bus_load(const MasterConfig& config) {
  BusLoadCheck check;
  check.report = canopen::calculate_bus_load(bus_load_config(config));
  check.within = check.report.within(config.bus_load_budget, config.bus_cycle_budget);
  check.text = check.report.explain(config.bus_load_budget, config.bus_cycle_budget);
  return check;
}

// ---- nodes -----------------------------------------------------------------------------------

struct CanopenMaster::SdoRequest {
  enum class Kind : std::uint8_t { download, upload, barrier };
  Kind kind = Kind::download;
  ObjectAddress object{};
  std::vector<std::uint8_t> data{};
  std::uint32_t ticket = 0;
  std::uint32_t batch = 0;
  SdoCallback callback{};
};

struct CanopenMaster::Node {
  Node(const NodeConfig& node_config, const MasterConfig& master)
      : config(node_config),
        heartbeat(node_config.node, node_config.heartbeat_consumer_time),
        sdo(node_config.node, master.sdo),
        queue(master.sdo_queue_capacity) {
    status.node = node_config.node;
  }

  NodeConfig config;
  canopen::HeartbeatConsumer heartbeat;
  canopen::SdoClient sdo;
  can::FixedRing<SdoRequest> queue;
  std::optional<SdoRequest> running{};
  bool sdo_response_owed = false;
  std::uint32_t failed_batch = 0;
  std::uint32_t config_batch = 0;  // the batch of the latest configure_node
  std::string failure{};  // why the configuration failed, for its event
  NodeStatus status{};
  std::array<std::int64_t, canopen::kPdoMaxEntries> rpdo1{};
  std::array<std::int64_t, canopen::kPdoMaxEntries> tpdo1{};
  std::array<std::int64_t, canopen::kPdoMaxEntries> tpdo2{};
  bool tpdo1_owed = false;
  bool tpdo2_owed = false;
  bool tpdo1_since_start = false;  // RPDO1 waits for it: the first set-point is built from it
  bool reported_missing_tpdo = false;
  std::optional<std::uint64_t> tpdo2_phase{};  // SYNC count mod N of its TPDO2
  // NMT as the master commanded it, to tell the node's own transitions (or a spoofer's) from ours.
  std::optional<NmtState> commanded_nmt{};
  bool nmt_confirmed = false;     // a heartbeat has shown commanded_nmt since the command
  bool boot_up_expected = false;  // a reset was sent: the next boot-up is its answer
  // Duplicate node-id detection (see the header): the last heartbeat, and the TPDO1 answers owed.
  bool heartbeat_period_known = false;  // 1017h written: the node's producer time is ours
  std::optional<std::chrono::nanoseconds> last_heartbeat_at{};
  std::optional<NmtState> last_heartbeat_state{};
  // SYNCs sent while TPDO1 was expected that no TPDO1 has answered yet (at most
  // kMaxUnansweredSyncs). A drive answers each SYNC once, late or not; a TPDO1 when none is owed is a
  // second sender's. Counting the answers, not TPDO1s per period, keeps late answers (a stalled host)
  // from looking like a duplicate.
  unsigned tpdo1_unanswered_syncs = 0;
  bool reported_duplicate = false;
  // Lost-answer detection: a TPDO1 came since the last SYNC; SYNCs in a row it did with answers owed.
  bool tpdo1_since_sync = false;
  unsigned steady_owed_syncs = 0;
  unsigned owed_at_last_sync = 0;  // tpdo1_unanswered_syncs when the last SYNC went out (before counting it)
};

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
    const auto deadline = std::chrono::steady_clock::now() + config_.transmit_wait;
    while (result.status == can::SendStatus::would_block) {
      const auto left = deadline - std::chrono::steady_clock::now();
      if (left <= 0ns) break;
      const auto left_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
      const timespec timeout{static_cast<time_t>(left_ns / 1'000'000'000), static_cast<long>(left_ns % 1'000'000'000)};
      pollfd fd{bus_.poll_fd(), POLLOUT, 0};
      ::ppoll(&fd, 1, &timeout, nullptr);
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

void CanopenMaster::handle_heartbeat(Node& node, const CanFrame& frame) {
  const std::uint8_t id = node.config.node.value();
  const auto beat = canopen::decode_heartbeat(frame);
  if (!beat) {
    ++stats_.malformed_frames;
    report(EventKind::malformed_frame, id, frame.id(), "heartbeat frame that does not decode (length %zu)",
           frame.length());
    return;
  }
  const auto now = clock_.now();
  if (beat->is_boot_up()) {
    node.last_heartbeat_at.reset();
    node.last_heartbeat_state.reset();
  } else {
    check_duplicate_heartbeat(node, beat->state, now);
  }
  const auto event = node.heartbeat.feed(frame, now);
  if (!event) return;
  const auto state_name = [](std::optional<NmtState> state) {
    return state ? canopen::to_string(*state) : std::string_view("unknown");
  };
  switch (event->kind) {
    case HeartbeatEvent::Kind::boot_up: {
      const bool expected = node.boot_up_expected;
      node.boot_up_expected = false;
      // A boot-up in the middle of the configuration (a second one after power-on and our reset, or
      // a node that reset itself) undoes what was written: abandon that batch and configure again.
      if (node.status.setup == NodeSetup::configuring) {
        node.failed_batch = node.config_batch;
        node.status.setup = NodeSetup::booted;
        node.heartbeat_period_known = false;  // back at the node's default until 1017h is written again
        report(EventKind::boot_up, id, 0, "boot-up during configuration: configuring it again");
        (void)configure_node(node.config.node);
        node.status.nmt_state = canopen::after_boot_up();
        node.status.pdos_expected = false;
        node.tpdo1_owed = node.tpdo2_owed = false;
        node.tpdo2_phase.reset();
        break;
      }
      if (!expected && node.status.setup == NodeSetup::configured) {
        // Not the answer to a reset of ours: the node restarted on its own, or another node sent a
        // boot-up with its id. The PDOs stay as they are, so that a safe stop still reaches the drive
        // if the node is in fact running.
        node.status.setup = NodeSetup::booted;
        node.status.nmt_state = canopen::after_boot_up();
        node.nmt_confirmed = false;
        report(EventKind::unexpected_boot_up, id, 0,
               "boot-up that this master did not cause (no reset sent): the node restarted, or another node "
               "uses id %u", unsigned{id});
        break;
      }
      const bool was_set_up = node.status.setup == NodeSetup::configured;
      node.heartbeat_period_known = false;
      node.status.setup = NodeSetup::booted;
      node.status.nmt_state = canopen::after_boot_up();
      node.status.pdos_expected = false;
      node.status.missing = false;
      node.tpdo1_owed = node.tpdo2_owed = false;
      node.tpdo2_phase.reset();
      report(EventKind::boot_up, id, 0, was_set_up ? "boot-up: the node restarted and must be configured again"
                                                   : "boot-up");
      break;
    }
    case HeartbeatEvent::Kind::state_changed: {
      node.status.nmt_state = event->state;
      const std::string_view to = state_name(event->state);
      const std::string_view from = state_name(event->previous_state);
      report(EventKind::nmt_state, id, event->state ? static_cast<std::uint32_t>(*event->state) : 0, "NMT %.*s -> %.*s",
             static_cast<int>(from.size()), from.data(), static_cast<int>(to.size()), to.data());
      judge_nmt_state(node, event->state);
      break;
    }
    case HeartbeatEvent::Kind::resumed:
      node.status.heartbeat_lost = false;
      node.status.nmt_state = event->state;
      report(EventKind::heartbeat_resumed, id, 0, "heartbeat resumed");
      judge_nmt_state(node, event->state);
      break;
    case HeartbeatEvent::Kind::timeout:
      break;  // reported by check()
  }
}

// Only the master changes a node's NMT state here: once a heartbeat has confirmed the state it
// commanded, a heartbeat with any other state is the node's own doing or someone else's (another
// master, a spoofer). The PDOs are left as they are (see the boot-up above).
void CanopenMaster::judge_nmt_state(Node& node, std::optional<NmtState> state) {
  if (!node.commanded_nmt || !state) return;
  if (*state == *node.commanded_nmt) {
    node.nmt_confirmed = true;
    return;
  }
  if (!node.nmt_confirmed) return;  // a heartbeat sent before the node took our command
  const std::string_view now_in = canopen::to_string(*state);
  const std::string_view commanded = canopen::to_string(*node.commanded_nmt);
  report(EventKind::unexpected_nmt_state, node.config.node.value(), static_cast<std::uint32_t>(*state),
         "heartbeat reports NMT %.*s, but this master put the node in %.*s", static_cast<int>(now_in.size()),
         now_in.data(), static_cast<int>(commanded.size()), commanded.data());
}

// Two heartbeats of one node in the same state less than half its producer time apart cannot both be
// its own: another node uses its id. A heartbeat read in this service() arrived after the previous
// service() began, so `now - that start` bounds the gap from above and a late service() cannot make
// two heartbeats look close.
void CanopenMaster::check_duplicate_heartbeat(Node& node, NmtState state, std::chrono::nanoseconds now) {
  const std::chrono::nanoseconds period = node.config.heartbeat_period;
  if (node.heartbeat_period_known && period > 0ns && node.last_heartbeat_at && node.last_heartbeat_state == state &&
      (now - *node.last_heartbeat_at) * 2 <= period && !node.reported_duplicate) {
    node.reported_duplicate = true;
    const std::string_view name = canopen::to_string(state);
    report(EventKind::duplicate_node, node.config.node.value(), canopen::kCobIdNmtErrorControlBase + node.config.node.value(),
           "two heartbeats (%.*s) within %.1f ms, producer time %lld ms: duplicate node id %u on the bus",
           static_cast<int>(name.size()), name.data(),
           static_cast<double>((now - *node.last_heartbeat_at).count()) * 1e-6,
           static_cast<long long>(period.count()), unsigned{node.config.node.value()});
  }
  node.last_heartbeat_at = service_window_start_;
  node.last_heartbeat_state = state;
}

void CanopenMaster::handle_emcy(Node& node, const CanFrame& frame) {
  const std::uint8_t id = node.config.node.value();
  const auto emcy = canopen::decode_emcy(frame);
  if (!emcy) {
    ++stats_.malformed_frames;
    report(EventKind::malformed_frame, id, frame.id(), "EMCY frame that does not decode (length %zu)", frame.length());
    return;
  }
  node.status.last_emcy = *emcy;
  ++node.status.emcy_count;
  const std::string_view name = canopen::emcy_code_name(emcy->error_code);
  char reg[96];
  error_register_names(emcy->error_register, reg, sizeof reg);
  report(EventKind::emcy, id, emcy->error_code, "EMCY 0x%04X %.*s, error register 0x%02X (%s)",
         static_cast<unsigned>(emcy->error_code), static_cast<int>(name.size()), name.data(),
         static_cast<unsigned>(emcy->error_register), reg);
}

void CanopenMaster::handle_sdo(Node& node, const CanFrame& frame) {
  const auto now = clock_.now();
  canopen::SdoClientEvent event = node.sdo.on_frame(frame, now);  // not const: the bytes go back to the client
  if (std::holds_alternative<canopen::SdoIgnored>(event)) {
    // No transfer running: a late answer to one that timed out, or the answer to another client's
    // request (foreign_sdo_request names that one).
    ++stats_.ignored_frames;
    report(EventKind::unexpected_sdo_response, node.config.node.value(), frame.id(),
           "SDO response 0x%03X that no transfer of this master asked for (late, or another client's)",
           static_cast<unsigned>(frame.id()));
    return;
  }
  node.sdo_response_owed = false;
  mark_answering(node);
  if (const auto* next = std::get_if<canopen::SdoSend>(&event)) {
    if (send(next->frame)) node.sdo_response_owed = true;
    return;
  }
  SdoResult& result = fresh_scratch(node);
  if (auto* done = std::get_if<canopen::SdoCompleted>(&event)) {
    result.object = done->object;
    result.ok = true;
    result.data.assign(done->data.begin(), done->data.end());  // into reserved storage: no allocation
    node.sdo.recycle(std::move(done->data));
  } else if (const auto* aborted = std::get_if<canopen::SdoAborted>(&event)) {
    if (aborted->frame) send(*aborted->frame);
    result.object = aborted->object;
    result.abort = aborted->code;
    result.origin = aborted->origin;
  }
  finish_sdo(node, result);
}

SdoResult& CanopenMaster::fresh_scratch(const Node& node) {
  scratch_.ticket = 0;
  scratch_.node = node.config.node;
  scratch_.object = {};
  scratch_.ok = false;
  scratch_.abort = AbortCode::general_error;
  scratch_.origin = AbortOrigin::server;
  scratch_.data.clear();
  return scratch_;
}

void CanopenMaster::store_result(const SdoResult& result) {
  // Field by field: the slot keeps its reserved byte storage (a move would take it away).
  SdoResult& slot = results_[results_next_];
  slot.ticket = result.ticket;
  slot.node = result.node;
  slot.object = result.object;
  slot.ok = result.ok;
  slot.abort = result.abort;
  slot.origin = result.origin;
  slot.data.assign(result.data.begin(), result.data.end());
  results_next_ = (results_next_ + 1) % results_.size();
}

void CanopenMaster::handle_tpdo(Node& node, unsigned number, const CanFrame& frame) {
  const std::uint8_t id = node.config.node.value();
  const canopen::PdoMapping& mapping = number == kTpdo1 ? node.config.pdos.tpdo1 : node.config.pdos.tpdo2;
  if (mapping.empty()) {
    ++stats_.ignored_frames;
    return;
  }
  const auto values = mapping.unpack(frame);
  if (!values) {
    ++stats_.malformed_frames;
    if (values.error().kind == canopen::PdoErrorKind::payload_too_short) {
      report(EventKind::tpdo_length, id, tpdo_length_code(number, frame.length(), mapping.byte_length()), "TPDO%u of %zu bytes, %zu mapped: not the mapping this master configured",
             number, frame.length(), mapping.byte_length());
    } else {
      report(EventKind::pdo_error, id, number, "TPDO%u does not unpack: not a data frame (length %zu)", number,
             frame.length());
    }
    return;
  }
  if (values->length_exceeded()) {
    // CiA 301 lets a receiver use the mapped bytes of a longer PDO; a drive we configured never sends
    // one, so the sender is not that drive (or its mapping changed): the values are not taken.
    ++stats_.malformed_frames;
    report(EventKind::tpdo_length, id, tpdo_length_code(number, frame.length(), mapping.byte_length()), "TPDO%u of %zu bytes, %zu mapped: not the mapping this master configured",
           number, frame.length(), mapping.byte_length());
    return;
  }
  if (number == kTpdo1 && node.status.pdos_expected) {
    // One TPDO1 per SYNC: one more than the SYNCs sent is another node's.
    if (node.tpdo1_unanswered_syncs > 0) {
      --node.tpdo1_unanswered_syncs;
    } else if (!node.reported_duplicate) {
      node.reported_duplicate = true;
      report(EventKind::duplicate_node, id, frame.id(),
             "two TPDO1 (0x%03X) after one SYNC: duplicate node id %u on the bus", static_cast<unsigned>(frame.id()),
             unsigned{id});
    }
  }
  auto& store = number == kTpdo1 ? node.tpdo1 : node.tpdo2;
  std::copy(values->span().begin(), values->span().end(), store.begin());
  if (number == kTpdo1) {
    ++node.status.tpdo1_received;
    // A drive answers SYNCs in order: this TPDO1 answers the oldest one still owed (the latest SYNC when
    // it is on time), so that a late reading is compared with its own SYNC's reference.
    node.status.sync_of_last_tpdo1 = node.status.pdos_expected ? syncs_ - node.tpdo1_unanswered_syncs : syncs_;
    node.tpdo1_since_sync = true;
    node.tpdo1_owed = false;
    node.tpdo1_since_start = true;
  } else {
    ++node.status.tpdo2_received;
    // A node sends TPDO1 and TPDO2 after the same SYNC, TPDO1 first (the lower identifier wins
    // arbitration; one sender's frames keep their order): this TPDO2 belongs to the SYNC of the
    // node's last TPDO1, even when it is read only after the next SYNC went out.
    if (!node.tpdo2_phase) node.tpdo2_phase = node.status.sync_of_last_tpdo1 % node.config.pdos.tpdo2_every_n;
    node.tpdo2_owed = false;
  }
  if (!node.tpdo1_owed && !node.tpdo2_owed) node.reported_missing_tpdo = false;
  mark_answering(node);
}

void CanopenMaster::mark_answering(Node& node) {
  if (!node.status.missing) return;
  node.status.missing = false;
  report(EventKind::node_answering, node.config.node.value(), 0, "answers again");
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

void CanopenMaster::pump_sdo(Node& node) {
  while (!node.running && !node.sdo.busy() && !node.queue.empty()) {
    SdoRequest request = node.queue.front();
    node.queue.pop();
    const bool batch_failed = request.batch != 0 && request.batch == node.failed_batch;
    if (request.kind == SdoRequest::Kind::barrier || batch_failed) {
      SdoResult& result = fresh_scratch(node);
      result.ticket = request.ticket;
      result.object = request.object;
      result.ok = !batch_failed;
      result.origin = AbortOrigin::client;
      if (request.callback) request.callback(result);
      store_result(result);
      continue;
    }
    const auto now = clock_.now();
    auto frame = request.kind == SdoRequest::Kind::download
                     ? node.sdo.start_download(request.object, request.data, now)
                     : node.sdo.start_upload(request.object, now);
    if (!frame) continue;  // cannot happen: the client is idle and the data fits
    node.running = std::move(request);
    node.sdo_response_owed = send(*frame);
  }
}

void CanopenMaster::finish_sdo(Node& node, SdoResult& result) {
  if (!node.running) return;
  SdoRequest request = std::move(*node.running);
  node.running.reset();
  result.ticket = request.ticket;
  if (!result.ok) {
    // As canopen::to_string(ObjectAddress) writes it, without allocating (an abort may come while the
    // leg moves: a polled object the drive lacks).
    char object[16];
    std::snprintf(object, sizeof object, "0x%04X:%02X", static_cast<unsigned>(result.object.index),
                  static_cast<unsigned>(result.object.sub));
    const std::string_view name = abort_name(result.abort);
    report(EventKind::sdo_abort, node.config.node.value(), canopen::value_of(result.abort),
           "SDO %s %s aborted by the %s: 0x%08X %.*s", request.kind == SdoRequest::Kind::upload ? "read" : "write",
           object, result.origin == AbortOrigin::server ? "drive" : "master",
           static_cast<unsigned>(canopen::value_of(result.abort)), static_cast<int>(name.size()), name.data());
    if (request.batch != 0) {
      node.failed_batch = request.batch;
      if (node.failure.empty()) {
        node.failure = "SDO " + std::string(object) + ": " + std::string(name);
      }
    }
  }
  if (request.callback) request.callback(result);
  store_result(result);
}

void CanopenMaster::send_rpdos() {
  for (auto& node : nodes_) {
    if (!node->status.pdos_expected || !node->tpdo1_since_start || node->config.pdos.rpdo1.empty()) continue;
    const canopen::PdoMapping& mapping = node->config.pdos.rpdo1;
    const auto payload = mapping.pack(std::span<const std::int64_t>(node->rpdo1.data(), mapping.size()));
    if (!payload) {
      report(EventKind::pdo_error, node->config.node.value(), 1, "RPDO1 not sent: value %zu out of range of its type",
             payload.error().entry);
      continue;
    }
    send(CanFrame::data(canopen::kCobIdRpdo1Base + node->config.node.value(), can::IdFormat::standard,
                        payload->span()));
  }
}

void CanopenMaster::check_owed_tpdos() {
  for (auto& node : nodes_) {
    if (!node->tpdo1_owed && !node->tpdo2_owed) continue;
    ++node->status.tpdo_missed;
    node->status.missing = true;  // cleared, with a node_answering event, by its next TPDO
    if (!node->reported_missing_tpdo) {
      node->reported_missing_tpdo = true;
      report(EventKind::missing_tpdo, node->config.node.value(), node->tpdo1_owed ? kTpdo1 : kTpdo2,
             "TPDO%u of SYNC %llu did not arrive before the next SYNC", node->tpdo1_owed ? kTpdo1 : kTpdo2,
             static_cast<unsigned long long>(syncs_));
    }
    node->tpdo1_owed = node->tpdo2_owed = false;
  }
}

void CanopenMaster::send_sync() {
  check_owed_tpdos();
  const bool on_bus = send(sync_.next());
  if (!on_bus) ++syncs_refused_;
  ++syncs_;
  ++stats_.syncs;
  clock_.on_sync(config_.sync_period);
  for (auto& node : nodes_) {
    if (!node->status.pdos_expected) continue;
    if (!on_bus) {
      // A SYNC the bus did not take (a full transmit queue): no drive answers it, so nothing is owed
      // for it, and the drives' own SYNC count, which places TPDO2, is one short of ours: re-learned.
      node->tpdo1_owed = node->tpdo2_owed = false;
      node->tpdo2_phase.reset();
      continue;
    }
    if (!node->config.pdos.tpdo1.empty()) {
      // Steady: answered since the last SYNC, yet owing as many as then (one that catches up owes fewer).
      const bool steady = node->tpdo1_since_sync && node->tpdo1_unanswered_syncs > 0 &&
                          node->tpdo1_unanswered_syncs >= node->owed_at_last_sync;
      node->owed_at_last_sync = node->tpdo1_unanswered_syncs;
      node->steady_owed_syncs = steady ? node->steady_owed_syncs + 1 : 0;
      if (node->steady_owed_syncs >= kLostAnswerSyncs && !config_.frames_never_lost) {
        node->tpdo1_unanswered_syncs = 0;  // lost, not owed: the next answer is this SYNC's
        node->steady_owed_syncs = 0;
      }
      node->tpdo1_since_sync = false;
      node->tpdo1_unanswered_syncs = std::min(node->tpdo1_unanswered_syncs + 1, kMaxUnansweredSyncs);
    }
    node->tpdo1_owed = !node->config.pdos.tpdo1.empty();
    node->tpdo2_owed = !node->config.pdos.tpdo2.empty() && node->tpdo2_phase &&
                       syncs_ % node->config.pdos.tpdo2_every_n == *node->tpdo2_phase;
  }
}

void CanopenMaster::cycle() {
  service();
  send_rpdos();
  send_sync();
}

bool CanopenMaster::owes_answer(const Node& node) const {
  return !node.status.missing && (node.tpdo1_owed || node.tpdo2_owed || node.sdo_response_owed);
}

bool CanopenMaster::lockstep_cycle() {
  cycle();
  const auto deadline = std::chrono::steady_clock::now() + config_.lockstep_guard;
  for (;;) {
    service();
    const bool waiting = std::any_of(nodes_.begin(), nodes_.end(), [this](const auto& n) { return owes_answer(*n); });
    if (!waiting) return true;
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= 0ns) break;
    const auto left_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
    const timespec timeout{static_cast<time_t>(left_ns / 1'000'000'000), static_cast<long>(left_ns % 1'000'000'000)};
    pollfd fd{bus_.poll_fd(), POLLIN, 0};
    ::ppoll(&fd, 1, &timeout, nullptr);
  }
  ++stats_.lockstep_waits_timed_out;
  for (auto& node : nodes_) {
    if (!owes_answer(*node)) continue;
    node->status.missing = true;
    const char* what = node->tpdo1_owed ? "TPDO1" : node->tpdo2_owed ? "TPDO2" : "SDO response";
    report(EventKind::missing_tpdo, node->config.node.value(), node->tpdo1_owed ? kTpdo1 : node->tpdo2_owed ? kTpdo2 : 0,
           "%s of SYNC %llu missing after the %.0f ms lockstep guard; not waited for until the node answers", what,
           static_cast<unsigned long long>(syncs_),
           static_cast<double>(std::chrono::duration_cast<std::chrono::milliseconds>(config_.lockstep_guard).count()));
    if (node->tpdo1_owed || node->tpdo2_owed) ++node->status.tpdo_missed;
    node->tpdo1_owed = node->tpdo2_owed = false;
    node->reported_missing_tpdo = true;
  }
  return false;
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

// ---- SDO -------------------------------------------------------------------------------------

std::uint32_t CanopenMaster::enqueue(NodeId node, SdoRequest request) {
  Node* n = find(node);
  if (n == nullptr) return 0;
  if (n->queue.full()) {
    report(EventKind::sdo_abort, node.value(), canopen::value_of(AbortCode::out_of_memory),
           "SDO queue full (%zu requests): request for %s refused", n->queue.capacity(),
           canopen::to_string(request.object).c_str());
    return 0;
  }
  request.ticket = ++last_ticket_;
  const std::uint32_t ticket = request.ticket;
  n->queue.push(std::move(request));
  return ticket;
}

std::uint32_t CanopenMaster::sdo_write(NodeId node, ObjectAddress object, std::span<const std::uint8_t> data,
                                       SdoCallback callback, std::uint32_t batch) {
  return enqueue(node, SdoRequest{.kind = SdoRequest::Kind::download, .object = object,
                                  .data = {data.begin(), data.end()}, .batch = batch, .callback = std::move(callback)});
}

std::uint32_t CanopenMaster::sdo_read(NodeId node, ObjectAddress object, SdoCallback callback, std::uint32_t batch) {
  return enqueue(node, SdoRequest{.kind = SdoRequest::Kind::upload, .object = object, .batch = batch,
                                  .callback = std::move(callback)});
}

std::uint32_t CanopenMaster::sdo_barrier(NodeId node, SdoCallback callback, std::uint32_t batch) {
  return enqueue(node, SdoRequest{.kind = SdoRequest::Kind::barrier, .batch = batch, .callback = std::move(callback)});
}

std::optional<SdoResult> CanopenMaster::sdo_result(std::uint32_t ticket) const {
  const SdoResult* result = find_sdo_result(ticket);
  if (result == nullptr) return std::nullopt;
  return *result;
}

const SdoResult* CanopenMaster::find_sdo_result(std::uint32_t ticket) const {
  if (ticket == 0) return nullptr;
  for (const SdoResult& result : results_) {
    if (result.ticket == ticket) return &result;
  }
  return nullptr;
}

void CanopenMaster::start_sdo() {
  for (auto& node : nodes_) pump_sdo(*node);
}

bool CanopenMaster::sdo_idle(NodeId node) const {
  const Node& n = at(node);
  return !n.running && n.queue.empty() && !n.sdo.busy();
}

bool CanopenMaster::sdo_idle() const {
  return std::all_of(nodes_.begin(), nodes_.end(), [this](const auto& n) { return sdo_idle(n->config.node); });
}

// ---- configuration ---------------------------------------------------------------------------

NodeConfig& CanopenMaster::node_config(NodeId node) { return at(node).config; }

canopen::Result<void, std::string> CanopenMaster::configure_node(NodeId node) {
  Node& n = at(node);
  const std::uint8_t id = node.value();
  if (!bus_load_.within) {
    report(EventKind::bus_load, id, 0, "%s", bus_load_.text.c_str());
    return canopen::fail("the configuration does not fit the bus:\n" + bus_load_.text);
  }
  const std::uint32_t batch = new_batch();
  n.config_batch = batch;
  n.status.setup = NodeSetup::configuring;
  n.failure.clear();
  if (n.config.check_identity) {
    struct Check {
      ObjectAddress object;
      std::optional<std::uint32_t> expected;
      std::uint32_t NodeStatus::*field;
      const char* what;
    };
    const Check checks[] = {
        {{canopen::od::kDeviceType, 0}, n.config.expected_device_type, &NodeStatus::device_type, "device type"},
        {{canopen::od::kIdentity, canopen::od::kIdentityVendorId}, n.config.expected_vendor_id, &NodeStatus::vendor_id,
         "vendor-id"},
        {{canopen::od::kIdentity, canopen::od::kIdentityProductCode}, n.config.expected_product_code,
         &NodeStatus::product_code, "product code"},
    };
    for (const Check& check : checks) {
      if (check.field == &NodeStatus::product_code && !n.config.read_product_code && !check.expected) continue;
      sdo_read(node, check.object, [this, &n, check, batch](const SdoResult& result) {
        if (!result.ok) return;
        const auto value = canopen::read_le<std::uint32_t>(result.data);
        if (value) n.status.*check.field = *value;
        if (check.expected && (!value || *value != *check.expected)) {
          const std::string object = canopen::to_string(check.object);
          report(EventKind::identity_mismatch, n.config.node.value(), value.value_or(0),
                 "%s %s is 0x%08X (%zu bytes), expected 0x%08X", object.c_str(), check.what,
                 static_cast<unsigned>(value.value_or(0)), result.data.size(), static_cast<unsigned>(*check.expected));
          n.failed_batch = batch;
          if (n.failure.empty()) n.failure = std::string("identity: ") + check.what + " differs";
        }
      }, batch);
    }
  }
  const auto heartbeat_ms = static_cast<std::uint16_t>(std::clamp<std::int64_t>(n.config.heartbeat_period.count(), 0, 0xFFFF));
  // From the moment the node has its producer time, its heartbeat is due: a first heartbeat that never
  // comes is a loss like any other (HeartbeatConsumer::watch_from).
  sdo_write_value(node, {canopen::od::kProducerHeartbeatTime, 0}, heartbeat_ms, [this, &n](const SdoResult& result) {
    if (!result.ok) return;
    n.heartbeat.watch_from(clock_.now());
    n.heartbeat_period_known = true;
    n.last_heartbeat_at.reset();
    n.last_heartbeat_state.reset();
  }, batch);
  if (n.config.master_heartbeat_consumer_time.count() > 0) {
    const auto consumer_ms =
        static_cast<std::uint16_t>(std::clamp<std::int64_t>(n.config.master_heartbeat_consumer_time.count(), 1, 0xFFFF));
    sdo_write_value(node, {canopen::od::kConsumerHeartbeatTime, 1},
                    canopen::od::consumer_heartbeat_entry(config_.master_node.value(), consumer_ms), {}, batch);
  }
  if (n.config.configure_pdos) {
    for (const canopen::SdoWrite& write : configuration_writes(node, n.config.pdos)) {
      sdo_write(node, write.object, write.data.span(), {}, batch);
    }
  }
  sdo_barrier(node, [this, &n, batch](const SdoResult& result) {
    if (batch != n.config_batch) return;  // abandoned for a newer configuration (boot-up meanwhile)
    if (result.ok) {
      n.status.setup = NodeSetup::configured;
      report(EventKind::configured, n.config.node.value(), 0, "configured: identity, heartbeat %lld ms, PDOs",
             static_cast<long long>(n.config.heartbeat_period.count()));
    } else {
      n.status.setup = NodeSetup::failed;
      report(EventKind::configuration_failed, n.config.node.value(), 0, "configuration failed: %s", n.failure.c_str());
    }
  }, batch);
  return {};
}

canopen::Result<void, std::string> CanopenMaster::configure_all() {
  for (auto& n : nodes_) {
    auto result = configure_node(n->config.node);
    if (!result) return result;
  }
  return {};
}

bool CanopenMaster::configured(NodeId node) const { return at(node).status.setup == NodeSetup::configured; }

bool CanopenMaster::all_configured() const {
  return std::all_of(nodes_.begin(), nodes_.end(),
                     [](const auto& n) { return n->status.setup == NodeSetup::configured; });
}

}  // namespace legbench::master
