#pragma once
// Worst-case bus load of a CANopen configuration, computed before the bus is started, so that the
// daemon can refuse a configuration the bus cannot carry and say which frames cost what. Pure: no
// I/O, no clock.
//
// Bits per frame: can::worst_case_frame_bits() (bit_timing.h), the figure the virtual hub accounts
// with: every stuff bit that can occur does, and the 3-bit intermission (interframe space) is
// already part of the count, so nothing is added on top. A standard 8-byte frame is 135 bits, a
// standard 1-byte frame (heartbeat, SYNC with counter) 65, an empty one (SYNC) 55. Classic CAN only.
//
// Two figures, both worst case:
//   1. Load per second: every frame source at its highest rate (rows of the report), summed, over
//      the bit rate.
//        SYNC                       1 / sync_period
//        synchronous PDO, every N   1 / (N * sync_period)
//        event-driven PDO           1 / inhibit time, or 1 / event timer when there is no inhibit
//                                   time (then nothing else bounds the application's events: the
//                                   figure holds only if the PDO goes out on its timer alone)
//        heartbeat                  1 / producer time (1017h), the master's and every node's
//        EMCY                       1 / emcy_min_interval (e.g. the 1015h inhibit time), an allowance
//        SDO                        sdo_frames_per_s, an allowance (requests and responses together)
//   2. The SYNC cycle: what must fit between one SYNC and the next, the constraint of a 500 Hz or
//      1 kHz loop, assuming every synchronous frame is queued at the SYNC:
//        burst        SYNC + the synchronous RPDOs and TPDOs due in that cycle (worst_cycle_bits)
//        interference asynchronous frames of higher priority (smaller identifier) than the last
//                     frame of the burst, as many as can occur within one SYNC period
//        blocking     one asynchronous frame of lower priority, already on the bus at the SYNC
//                     (CAN does not preempt); the longest such frame
//      Which synchronous PDOs share a cycle: all of them, unless their phase is fixed. It is fixed
//      when the SYNC has a counter (1019h = overflow value O) and the PDO has a SYNC start value s
//      (1800h sub 6) and N divides O: the PDO then goes out in the cycles whose counter c has
//      c = s (mod N). So staggering TPDO2 of three drives with s = 1, 2, 3 puts one of them into a
//      cycle instead of three. For RPDOs the same fields say in which cycles the master sends them.
//      With fixed phases every counter value 1..O is evaluated and the worst cycle is the one that
//      takes longest (burst + interference + blocking); the others all count in every cycle.
//
// BusLoadReport::within(b): both the load and the worst cycle (burst + interference + blocking)
// use at most the fraction b of the bus; explain() is the table for the refusal message.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/drivers/canopen/pdo.h>
#include <legbench/drivers/canopen/sync.h>

namespace legbench::canopen {

inline constexpr std::uint32_t kDefaultBitrate = 1'000'000;

// A synchronous PDO: once every `every_n`th SYNC (1..240; transmission type N). sync_start: the
// SYNC start value 1..240 (1800h sub 6), used only when the SYNC has a counter (see above).
struct SyncEvery {
  unsigned every_n = 1;
  std::optional<std::uint8_t> sync_start{};
  friend bool operator==(const SyncEvery&, const SyncEvery&) = default;
};

// An event-driven PDO (transmission type 254/255), at worst once per inhibit time (1800h sub 3),
// or once per event timer period (sub 5) when there is no inhibit time. 0 = not set; one of them
// must be set.
struct EventDriven {
  std::chrono::nanoseconds inhibit_time{0};
  std::chrono::nanoseconds event_timer{0};
  friend bool operator==(const EventDriven&, const EventDriven&) = default;
};

using PdoTransmission = std::variant<SyncEvery, EventDriven>;

// The worst case of a PDO's communication parameters (pdo.h): types 1..240 every Nth SYNC, type 0
// (synchronous acyclic) at most every SYNC, 254/255 event-driven with the inhibit time and event
// timer as given. Nothing for the RTR-only types 252/253 (their rate is the requester's) and the
// reserved ones.
std::optional<PdoTransmission> worst_case_transmission(const PdoCommunication& communication);

struct PdoLoad {
  PdoDirection direction = PdoDirection::transmit;
  unsigned number = 1;  // 1..512
  // The COB-ID; by default the pre-defined connection set's (PDOs 1..4 only). A PDO whose COB-ID
  // is marked invalid is switched off: it puts nothing on the bus and gets no row.
  std::optional<PdoCobId> cob_id{};
  std::size_t data_bytes = kPdoMaxBytes;  // 0..8: the mapped length
  PdoTransmission transmission = SyncEvery{};
  // The frame's name in the report (its kind); empty: "RPDO<n>" / "TPDO<n>". For a PDO of a device
  // that is not a drive, e.g. the hip robot's "hip clock", so that it is not counted among the drives'.
  std::string name{};
};

struct NodeLoad {
  NodeId node;
  std::vector<PdoLoad> pdos{};
  std::chrono::nanoseconds heartbeat_period{0};   // producer heartbeat time 1017h; 0 = none
  std::chrono::nanoseconds emcy_min_interval{0};  // EMCY allowance: one per interval; 0 = none
};

struct BusLoadConfig {
  std::uint32_t bitrate_bps = kDefaultBitrate;
  std::chrono::nanoseconds sync_period{0};              // 1006h; 0 = no SYNC (then no synchronous PDOs)
  std::uint8_t sync_counter_overflow = kSyncNoCounter;  // 1019h: 0 = no counter byte, else 2..240
  std::uint32_t sync_cob_id = kCobIdSync;
  NodeId master_node{127};                              // names the master's heartbeat, 700h + id
  std::chrono::nanoseconds master_heartbeat_period{0};  // 0 = the master sends no heartbeat
  std::vector<NodeLoad> nodes{};
  // SDO allowance on the nodes' default SDO channels (580h/600h + node-id); 8-byte frames.
  std::uint32_t sdo_frames_per_s = 0;
};

enum class LoadSource : std::uint8_t { sync, rpdo, tpdo, heartbeat, emcy, sdo };

// The part a frame source plays in the worst SYNC cycle.
enum class CycleRole : std::uint8_t {
  burst,         // synchronous: sent in the worst cycle
  idle,          // synchronous, but not due in the worst cycle
  interference,  // asynchronous, higher priority than the burst's last frame
  blocking,      // asynchronous, lower priority: at most one such frame delays the burst
};

struct BusLoadRow {
  std::string frame;  // e.g. "TPDO2 node 3", "SYNC", "heartbeat master"
  std::string kind;   // the frame without the node, for grouping: "TPDO2", "SYNC", "heartbeat"
  LoadSource source = LoadSource::sync;
  std::optional<NodeId> node{};
  unsigned pdo_number = 0;  // PDOs only
  std::uint32_t can_id = 0;
  bool extended = false;
  std::size_t data_bytes = 0;
  std::uint32_t bits_per_frame = 0;  // worst case, bit_timing.h
  double frames_per_s = 0;
  double bits_per_s = 0;
  double bus_share = 0;  // bits_per_s / bit rate
  bool synchronous = false;
  CycleRole cycle_role = CycleRole::idle;
  std::uint32_t frames_in_worst_cycle = 0;  // burst: 1; interference: as many as can occur; blocking: 0
};

struct BusLoadReport {
  std::uint32_t bitrate_bps = kDefaultBitrate;
  std::chrono::nanoseconds sync_period{0};
  std::vector<BusLoadRow> rows;  // SYNC, then each node's PDOs, heartbeat and EMCY, the master, SDO

  double total_frames_per_s = 0;
  double total_bits_per_s = 0;
  double load_fraction = 0;  // total_bits_per_s / bit rate

  // The worst SYNC cycle (all zero without SYNC).
  double cycle_capacity_bits = 0;         // bit times in one SYNC period
  std::uint64_t worst_cycle_bits = 0;     // its burst: SYNC + the synchronous PDOs due
  double worst_cycle_fraction = 0;        // worst_cycle_bits / cycle_capacity_bits
  std::uint64_t cycle_interference_bits = 0;
  std::uint64_t cycle_blocking_bits = 0;
  std::uint64_t worst_cycle_completion_bits = 0;  // burst + interference + blocking
  double worst_cycle_completion_fraction = 0;
  std::uint8_t worst_cycle_counter = 0;  // its SYNC counter value when phases are fixed, else 0

  // Load and worst cycle (completion) both at most the budget (a fraction: 0.7 for 70 %).
  bool within(double budget_fraction) const { return within(budget_fraction, budget_fraction); }
  bool within(double load_budget, double cycle_budget) const;

  // The table: every frame source by cost (bits/s, share of the bus), the total, the cost by kind
  // ("costliest: ..."), and the worst SYNC cycle broken down. explain(budget) starts with the
  // verdict against the budget (one for both figures, or the load's and the cycle's), naming what
  // exceeds it.
  std::string explain() const;
  std::string explain(double budget_fraction) const;
  std::string explain(double load_budget, double cycle_budget) const;
};

// std::invalid_argument, naming the culprit, for a configuration that cannot be evaluated: bit
// rate 0, a negative period, SYNC period 0 with synchronous PDOs, N outside 1..240, a counter
// overflow value other than 0 or 2..240, a SYNC start value outside 1..240 or above the overflow
// value (never sent), more than 8 data bytes, a PDO number outside 1..512, a PDO above 4 without a
// COB-ID, an event-driven PDO with neither inhibit time nor event timer, a node twice, or two
// frame sources on one identifier.
BusLoadReport calculate_bus_load(const BusLoadConfig& config);

// ---- the legbench default ----------------------------------------------------------------------

inline constexpr std::chrono::nanoseconds kDefaultSyncPeriod = std::chrono::milliseconds(2);  // 500 Hz
// TPDO2 (velocity, averaged current: monitoring, not control) every 5th SYNC: 100 Hz at 2 ms,
// 200 Hz at 1 ms, plenty for logs, and it saves 4/5 of TPDO2's bus time. Note that it does not
// shorten the worst cycle (the cycles with TPDO2 still carry all three) unless TPDO2 is staggered
// with SYNC start values.
inline constexpr unsigned kDefaultTpdo2EveryN = 5;
inline constexpr std::chrono::nanoseconds kDefaultHeartbeatPeriod = std::chrono::milliseconds(100);

// 1 Mbit/s, SYNC without counter every sync_period; per drive RPDO1 (8 bytes) and TPDO1 (8 bytes)
// every SYNC, TPDO2 (8 bytes) every tpdo2_every_n-th SYNC, all on the pre-defined COB-IDs;
// heartbeats every 100 ms from each drive and from the master (node 127); no EMCY or SDO allowance.
BusLoadConfig legbench_default_config(const std::vector<NodeId>& node_ids = {1, 2, 3},
                                      std::chrono::nanoseconds sync_period = kDefaultSyncPeriod,
                                      unsigned tpdo2_every_n = kDefaultTpdo2EveryN);

}  // namespace legbench::canopen
