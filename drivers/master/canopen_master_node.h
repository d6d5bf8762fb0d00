#pragma once
// The master's own record of a node and of a queued SDO transfer (canopen_master.h's private Node and
// SdoRequest), shared by the files CanopenMaster is defined in. Not for users of the master.

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <legbench/drivers/master/canopen_master.h>

namespace legbench::master {

inline constexpr unsigned kTpdo1 = 1;
inline constexpr unsigned kTpdo2 = 2;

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
  std::optional<canopen::NmtState> commanded_nmt{};
  bool nmt_confirmed = false;     // a heartbeat has shown commanded_nmt since the command
  bool boot_up_expected = false;  // a reset was sent: the next boot-up is its answer
  // Duplicate node-id detection (see the header): the last heartbeat, and the TPDO1 answers owed.
  bool heartbeat_period_known = false;  // 1017h written: the node's producer time is ours
  std::optional<std::chrono::nanoseconds> last_heartbeat_at{};
  std::optional<canopen::NmtState> last_heartbeat_state{};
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

}  // namespace legbench::master
