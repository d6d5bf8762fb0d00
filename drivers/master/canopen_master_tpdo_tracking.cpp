// CanopenMaster (canopen_master.h): the cyclic exchange. TPDOs in (which SYNC each answers, what each
// node still owes, a duplicate node-id in TPDO1s), RPDOs and SYNC out, and the lockstep cycle that
// waits for the answers owed (docs/drives.md).

#include <legbench/drivers/master/canopen_master.h>

#include <poll.h>

#include <algorithm>
#include <chrono>

#include <legbench/drivers/can/readiness_wait.h>
#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/drivers/master/canopen_master_node.h>

namespace legbench::master {

using namespace std::chrono_literals;
using can::CanFrame;

namespace {

// Answers a drive may owe before older SYNCs are taken as lost (a lost TPDO1 is the supervisor's:
// missing_tpdo_cycles; a drive emulated on a stalled host is allowed up to kHostStallLimit_s, 250
// SYNCs at 2 ms): 1 s at 2 ms.
constexpr unsigned kMaxUnansweredSyncs = 512;
// SYNCs in a row that a drive answered while owing no fewer older answers than at the SYNC before:
// then one was lost on the way (a dropped frame), not late — a drive that fell behind catches up, in
// bursts that leave it owing fewer.
constexpr unsigned kLostAnswerSyncs = 16;

// EventKind::tpdo_length's code: the PDO number, the frame's length << 8, the mapped length << 16.
std::uint32_t tpdo_length_code(unsigned number, std::size_t length, std::size_t mapped) {
  return number | static_cast<std::uint32_t>(length) << 8 | static_cast<std::uint32_t>(mapped) << 16;
}

}  // namespace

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
  // Serviced once more when the guard ends: what came in the last wait counts.
  const auto deadline = std::chrono::steady_clock::now() + config_.lockstep_guard;
  for (bool last_look = false;;) {
    service();
    const bool waiting = std::any_of(nodes_.begin(), nodes_.end(), [this](const auto& n) { return owes_answer(*n); });
    if (!waiting) return true;
    if (last_look) break;
    last_look = can::wait_for(bus_.poll_fd(), POLLIN, deadline) == can::WaitOutcome::timed_out;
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

}  // namespace legbench::master
