#pragma once
// CanopenMaster: the CANopen (CiA 301) master as ONE event loop over ONE can::Bus, with no thread of
// its own and none per node. The bench loop calls it; nothing blocks except the lockstep helper.
//
//   service()          every frame waiting on the bus, then every expired timer; never blocks:
//                        heartbeats and boot-ups (HeartbeatConsumer per node, 1016h style), EMCY
//                        (decoded, named, per node), SDO responses (one transfer at a time per node
//                        from its queue), TPDOs (unpacked into per-node values, no allocation),
//                        error frames (bus error state), the master's own heartbeat (producer).
//   send_rpdos()       packs RPDO1 of every node in operational from its set-point values and sends it
//                        (from the first TPDO1 after NMT start on: the first set-point is built from it)
//   send_sync()        sends SYNC, advances the BusClock (lockstep: virtual time += period) and
//                        notes which TPDOs each node owes for it; a TPDO still owed when the next
//                        SYNC goes out is reported missing (real-time mode)
//   cycle()            service(), send_rpdos(), send_sync(): one real-time period
//   lockstep_cycle()   cycle(), then waits (poll on the bus fd, wall-time guard, default 2 s) until
//                        every node has answered what it owes: its due TPDOs and the SDO response it
//                        was sent. A node that did not answer within the guard is reported missing
//                        and not waited for again until it answers, so a silent drive cannot hang a
//                        lockstep run. Time then moves only with SYNCs, so runs repeat exactly.
//
// Bring-up, all by queued SDO transfers that service() runs (results by callback or polled by
// ticket; aborts reported as events with the CiA 301 abort name):
//   reset_communication_all() / nmt(...)    NMT module control; nodes answer with boot-up
//   configure_node(node)   identity check (1000h device type, 1018h:01 vendor, :02 product, expected
//                          values configurable, mismatch = event + failed), producer heartbeat time
//                          1017h, optionally 1016h:01 (the node watches the master's heartbeat), the
//                          cyclic PDO set (cyclic_pdos.h); then configured()
//   start_all() / start(node)               NMT start: the node's TPDOs are then expected
// The bus load of the whole configuration is checked first (canopen::calculate_bus_load); over the
// budget, configure_node refuses with the calculator's explain() text.
//
// Foreign traffic. Neither bus hands a sender its own frames back, so a frame only a master sends
// (NMT 000h, SYNC 080h, an RPDO or SDO request to one of our nodes, a heartbeat with the master's own
// node-id) was sent by someone else; each is an event (foreign_master, foreign_sdo_request,
// duplicate_node). A node's traffic is checked against what the master did: a boot-up it did not
// cause by a reset, once the node is configured (unexpected_boot_up); a heartbeat state other than
// the one it commanded, once a heartbeat has confirmed that one (unexpected_nmt_state); a duplicate
// node-id (duplicate_node): two heartbeats in one state within half the producer time (1017h as
// written; the gap's upper bound, so a late service() never makes one), or a TPDO1 when every SYNC
// sent has had its answer (more TPDO1s than SYNCs: late answers, a stalled host, never make one); a
// TPDO of another length than mapped (tpdo_length, values not
// taken). EMCYs of unknown nodes and SDO responses nobody asked for are events too. None of these
// changes what the master sends: the supervisor decides, and its safe stop still needs the RPDOs.
//
// PDO tracking: TPDO1 is owed on every SYNC. TPDO2 (every Nth SYNC) is owed once its phase is known:
// the master cannot know which SYNC a node counts from, so it learns it from the first TPDO2 that
// arrives (it belongs to the SYNC of the node's last TPDO1) and then expects one every N SYNCs.
// Lockstep runs are therefore deterministic in everything but the cycle after which that very first
// TPDO2's values become visible (the one it came with or the next): from then on, exactly.
//
// Allocation: at construction and for configuration work; a cycle with no SDO pending (service
// with TPDOs, RPDO packing, SYNC, events) allocates nothing, and neither does an expedited upload
// (<= 4 bytes) queued without a callback and picked up by find_sdo_result, nor its abort: the loop's
// low-rate reads (tests/drivers/master prove both). Downloads and segmented uploads allocate.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <legbench/drivers/can/bus.h>
#include <legbench/drivers/can/error_state.h>
#include <legbench/drivers/can/fixed_ring.h>
#include <legbench/drivers/canopen/bus_load.h>
#include <legbench/drivers/canopen/emcy.h>
#include <legbench/drivers/canopen/heartbeat.h>
#include <legbench/drivers/canopen/nmt.h>
#include <legbench/drivers/canopen/pdo.h>
#include <legbench/drivers/canopen/sdo_client.h>
#include <legbench/drivers/canopen/sync.h>
#include <legbench/drivers/master/bus_clock.h>
#include <legbench/drivers/master/cyclic_pdos.h>
#include <legbench/drivers/master/master_event.h>

namespace legbench::master {

using canopen::NodeId;
using canopen::ObjectAddress;

// Device type 1000h of a CiA 402 servo drive: profile 402 (0x0192) in bits 15..0, "servo drive"
// (0x02) in the type bits 23..16.
inline constexpr std::uint32_t kCia402DeviceType = 0x00020192;
inline constexpr std::chrono::nanoseconds kDefaultLockstepGuard = std::chrono::seconds(2);

struct NodeConfig {
  NodeId node{1};
  std::uint32_t expected_device_type = kCia402DeviceType;
  std::optional<std::uint32_t> expected_vendor_id{};     // 1018h:01; nothing = not checked
  std::optional<std::uint32_t> expected_product_code{};  // 1018h:02
  bool read_product_code = true;  // false: a drive without 1018h:02 (never with an expected code)
  bool check_identity = true;
  // Written to the node's 1017h; the master consumes it with heartbeat_consumer_time (0 = no
  // monitoring; CiA 301 advises at least 1.5 x the producer time).
  std::chrono::milliseconds heartbeat_period =
      std::chrono::duration_cast<std::chrono::milliseconds>(canopen::kDefaultHeartbeatPeriod);
  std::chrono::nanoseconds heartbeat_consumer_time = std::chrono::milliseconds(300);
  // Written to the node's 1016h:01 (it then watches the master's heartbeat and faults, EMCY 8130h,
  // when the master falls silent); 0 = not written.
  std::chrono::milliseconds master_heartbeat_consumer_time{0};
  CyclicPdoSet pdos{};
  bool configure_pdos = true;
};

struct MasterConfig {
  std::vector<NodeConfig> nodes{};
  std::chrono::nanoseconds sync_period = canopen::kDefaultSyncPeriod;
  NodeId master_node{127};
  std::chrono::nanoseconds master_heartbeat_period = canopen::kDefaultHeartbeatPeriod;  // 0 = none
  std::uint32_t bitrate_bps = canopen::kDefaultBitrate;
  double bus_load_budget = 0.7;  // fraction of the bit rate the configuration may use, per second
  // Fraction of a SYNC period its worst cycle may take (a deadline: every frame of the cycle out before
  // the next SYNC). The 15 % left (300 bit times at 2 ms, 1 Mbit/s) hold an error frame and the longest
  // frame sent again (about 155 bits) with room to spare; the bench's own 2 ms set with the hip robot
  // takes 80.25 % (docs/drives.md).
  double bus_cycle_budget = 0.85;
  // Frames other senders of the bench put on the bus every cycle, as more nodes of the bus-load check
  // (the hip robot's PDOs, hip/hip_bus_load.h): counted, not configured or watched by the master.
  std::vector<canopen::NodeLoad> other_bus_traffic{};
  // SDO frames per second budgeted beside the cyclic traffic. 0 by default: configuration runs
  // before motion, and the drives' figures then match canopen::legbench_default_config (3 drives at
  // 2 ms: worst cycle 66.75 %); with an allowance one SDO frame may block the SYNC burst (+3.5 %).
  // Low-rate reads while the leg moves (the bench's temperature reads, 12 frames/s) are not counted
  // when each request is sent right after the SYNC (start_sdo), where it cannot block one (docs/drives.md).
  std::uint32_t sdo_frames_per_s_allowance = 0;
  canopen::SdoClientOptions sdo{};
  std::size_t sdo_queue_capacity = 128;  // per node
  std::size_t event_capacity = 512;
  std::chrono::nanoseconds lockstep_guard = kDefaultLockstepGuard;  // wall time
  std::size_t max_frames_per_service = 4096;  // a flooded bus cannot keep service() from returning
  // The bus loses no frame (an in-process virtual hub, whose backlog outlasts any stall a run allows):
  // a TPDO1 that has not come is late, never lost, so the answers owed are never written off as lost
  // (a drive that stays a cycle behind would look like a lost answer: its readings would be taken as
  // a cycle fresher than they are).
  bool frames_never_lost = false;
  // How long a frame waits for room in a full transmit queue (0: not at all, the frame is not sent).
  // An in-process hub that the host has not run yet takes it late: a late SYNC and its RPDOs stretch a
  // period (the loop counts an overrun), where dropped ones would leave the drives interpolating a
  // jump of several periods and their plant behind the run for good.
  std::chrono::nanoseconds transmit_wait{0};
};

// The bus-load check of a configuration, as the master runs it.
struct BusLoadCheck {
  canopen::BusLoadReport report;
  bool within = false;
  std::string text;  // explain(budget)
};
canopen::BusLoadConfig bus_load_config(const MasterConfig& config);
BusLoadCheck check_bus_load(const MasterConfig& config);

// One SDO transfer's result.
struct SdoResult {
  std::uint32_t ticket = 0;
  NodeId node{1};
  ObjectAddress object{};
  bool ok = false;
  canopen::AbortCode abort = canopen::AbortCode::general_error;  // when !ok
  canopen::AbortOrigin origin = canopen::AbortOrigin::server;
  std::vector<std::uint8_t> data{};  // an upload's bytes
};
using SdoCallback = std::function<void(const SdoResult&)>;

enum class NodeSetup : std::uint8_t { unknown, booted, configuring, configured, failed };
std::string_view to_string(NodeSetup setup);

// What the master knows of a node, for the loop and the supervisor.
struct NodeStatus {
  NodeId node{1};
  NodeSetup setup = NodeSetup::unknown;
  std::optional<canopen::NmtState> nmt_state{};  // from its heartbeats / boot-up
  bool heartbeat_lost = false;
  bool missing = false;  // did not answer within the lockstep guard (or owes TPDOs in real time)
  bool pdos_expected = false;
  std::optional<canopen::EmcyMessage> last_emcy{};
  std::uint64_t emcy_count = 0;
  std::uint64_t tpdo1_received = 0;
  std::uint64_t tpdo2_received = 0;
  std::uint64_t tpdo_missed = 0;
  std::uint64_t sync_of_last_tpdo1 = 0;  // the SYNC count when it came
  std::uint32_t device_type = 0, vendor_id = 0, product_code = 0;  // as read by the identity check
};

struct MasterStats {
  std::uint64_t frames_received = 0;
  std::uint64_t frames_sent = 0;
  std::uint64_t error_frames = 0;
  std::uint64_t malformed_frames = 0;
  std::uint64_t ignored_frames = 0;  // other services or nodes the master does not run
  std::uint64_t send_failures = 0;
  std::uint64_t syncs = 0;
  std::uint64_t lockstep_waits_timed_out = 0;
};

class CanopenMaster {
 public:
  // `bus` and `clock` must outlive the master. std::invalid_argument for a configuration that
  // cannot be evaluated (a node twice, a SYNC period <= 0, ...); the bus-load verdict is not a
  // construction error (see configure_node).
  CanopenMaster(can::Bus& bus, BusClock& clock, MasterConfig config);
  ~CanopenMaster();
  CanopenMaster(const CanopenMaster&) = delete;
  CanopenMaster& operator=(const CanopenMaster&) = delete;

  // ---- the loop -------------------------------------------------------------------------------
  void service();
  void send_rpdos();
  void send_sync();
  void cycle();
  // True when every node answered within the guard.
  bool lockstep_cycle();

  // ---- NMT ------------------------------------------------------------------------------------
  void nmt(canopen::NmtCommand command, NodeId node);
  void nmt_all(canopen::NmtCommand command);
  void reset_communication_all() { nmt_all(canopen::NmtCommand::reset_communication); }
  void start(NodeId node) { nmt(canopen::NmtCommand::start_remote_node, node); }
  void start_all() { nmt_all(canopen::NmtCommand::start_remote_node); }
  void stop_all() { nmt_all(canopen::NmtCommand::stop_remote_node); }
  void pre_operational_all() { nmt_all(canopen::NmtCommand::enter_pre_operational); }

  // ---- SDO ------------------------------------------------------------------------------------
  // Queue a transfer; the ticket (> 0) names its result. 0 when the node is unknown or its queue is
  // full (reported as an event). `batch`: a failed transfer drops the queued transfers of the same
  // batch (0 = no batch), so a configuration stops at its first error.
  std::uint32_t sdo_write(NodeId node, ObjectAddress object, std::span<const std::uint8_t> data,
                          SdoCallback callback = {}, std::uint32_t batch = 0);
  template <canopen::CanopenInteger T>
  std::uint32_t sdo_write_value(NodeId node, ObjectAddress object, T value, SdoCallback callback = {},
                                std::uint32_t batch = 0) {
    const auto bytes = canopen::to_le_bytes(value);
    return sdo_write(node, object, bytes, std::move(callback), batch);
  }
  std::uint32_t sdo_read(NodeId node, ObjectAddress object, SdoCallback callback = {}, std::uint32_t batch = 0);
  // The result of a finished transfer (the last 256 are kept); nothing while it runs.
  std::optional<SdoResult> sdo_result(std::uint32_t ticket) const;
  // The same without a copy (the loop's path: no allocation): valid until 256 more transfers finish.
  const SdoResult* find_sdo_result(std::uint32_t ticket) const;
  // Sends the next queued request of every idle node now, as service() does. For a transfer queued
  // after the SYNC: sent at once it queues behind the SYNC burst (the drives' TPDOs win arbitration)
  // instead of going out ahead of the next cycle's RPDOs and SYNC.
  void start_sdo();
  bool sdo_idle(NodeId node) const;  // nothing queued, nothing running
  bool sdo_idle() const;             // for every node
  std::uint32_t new_batch() { return ++last_batch_; }
  // A marker in the node's queue: `callback` runs once every transfer queued before it is done
  // (ok = false when the batch failed before reaching it).
  std::uint32_t sdo_barrier(NodeId node, SdoCallback callback, std::uint32_t batch = 0);

  // ---- configuration --------------------------------------------------------------------------
  // Queues identity check, 1017h and the PDO set; the node is configured() when all succeeded.
  // Fails at once (event bus_load, error text) when the configuration does not fit the bus.
  canopen::Result<void, std::string> configure_node(NodeId node);
  // The node's configuration, to change before configure_node (a drive found to lack an optional
  // object: 1016h:01 not written, 1018h:02 not read). Not the node-id nor the PDOs: the cyclic
  // exchange was laid out for them.
  NodeConfig& node_config(NodeId node);
  canopen::Result<void, std::string> configure_all();
  bool configured(NodeId node) const;
  bool all_configured() const;
  const BusLoadCheck& bus_load() const { return bus_load_; }

  // ---- cyclic values --------------------------------------------------------------------------
  // The node's RPDO1 values in mapping order (drive units); send_rpdos() packs them.
  std::span<std::int64_t> rpdo1_values(NodeId node);
  // The latest TPDO values in mapping order; all zero before the first.
  std::span<const std::int64_t> tpdo1_values(NodeId node) const;
  std::span<const std::int64_t> tpdo2_values(NodeId node) const;
  const CyclicPdoSet& pdos(NodeId node) const;

  // ---- state ----------------------------------------------------------------------------------
  const NodeStatus& status(NodeId node) const;  // std::out_of_range for a node not configured
  bool has_node(NodeId node) const;
  std::span<const NodeConfig> nodes() const { return config_.nodes; }
  const MasterConfig& config() const { return config_; }
  EventQueue& events() { return events_; }
  const MasterStats& stats() const { return stats_; }
  can::ErrorState bus_error_state() const { return bus_state_; }
  std::uint64_t syncs_sent() const { return syncs_; }
  // SYNCs the bus did not take (a full transmit queue): the drives, and the plant an emulator steps
  // once per SYNC, are that many periods behind syncs_sent() for good.
  std::uint64_t syncs_refused() const { return syncs_refused_; }
  BusClock& clock() { return clock_; }
  can::Bus& bus() { return bus_; }

  // Report an event (for the drive control on top: it shares the one queue).
  void report(EventKind kind, std::uint8_t node, std::uint32_t code, const char* format, ...)
      __attribute__((format(printf, 5, 6)));

 private:
  struct Node;
  struct SdoRequest;

  Node* find(NodeId node);
  const Node* find(NodeId node) const;
  Node& at(NodeId node);
  const Node& at(NodeId node) const;
  void handle(const can::CanFrame& frame);
  bool handle_foreign(const can::CanFrame& frame, const canopen::CobIdInfo& info, Node* node);
  void handle_heartbeat(Node& node, const can::CanFrame& frame);
  void judge_nmt_state(Node& node, std::optional<canopen::NmtState> state);
  void forget_owed_answers(Node& node);
  void check_duplicate_heartbeat(Node& node, canopen::NmtState state, std::chrono::nanoseconds now);
  void note_command(Node& node, canopen::NmtCommand command);
  void handle_emcy(Node& node, const can::CanFrame& frame);
  void handle_sdo(Node& node, const can::CanFrame& frame);
  void handle_tpdo(Node& node, unsigned number, const can::CanFrame& frame);
  void check_timers();
  void pump_sdo(Node& node);
  void finish_sdo(Node& node, SdoResult& result);
  SdoResult& fresh_scratch(const Node& node);
  void store_result(const SdoResult& result);
  void mark_answering(Node& node);
  void check_owed_tpdos();
  bool owes_answer(const Node& node) const;
  bool send(const can::CanFrame& frame);
  std::uint32_t enqueue(NodeId node, SdoRequest request);

  can::Bus& bus_;
  BusClock& clock_;
  MasterConfig config_;
  BusLoadCheck bus_load_;
  std::vector<std::unique_ptr<Node>> nodes_;
  canopen::SyncProducer sync_;
  canopen::HeartbeatProducer heartbeat_;
  EventQueue events_;
  MasterStats stats_;
  can::ErrorState bus_state_ = can::ErrorState::error_active;
  std::uint64_t syncs_ = 0;
  std::uint64_t syncs_refused_ = 0;
  // The span of time the frames of the current service() arrived in (check_duplicate_heartbeat).
  std::chrono::nanoseconds service_window_start_{0};
  std::optional<std::chrono::nanoseconds> last_service_start_{};
  bool last_service_hit_budget_ = false;
  std::uint32_t last_ticket_ = 0;
  std::uint32_t last_batch_ = 0;
  std::vector<SdoResult> results_;  // ring of the last kResultsKept
  std::size_t results_next_ = 0;
  SdoResult scratch_;  // the result being finished: its byte storage reserved once
};

}  // namespace legbench::master
