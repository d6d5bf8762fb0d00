// CanopenMaster (canopen_master.h): the heartbeat consumer (boot-ups, NMT states, a duplicate
// node-id in heartbeats) and the EMCY consumer.

#include <legbench/drivers/master/canopen_master.h>

#include <cstdio>
#include <utility>

#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/drivers/master/canopen_master_node.h>

namespace legbench::master {

using namespace std::chrono_literals;
using can::CanFrame;
using canopen::HeartbeatEvent;
using canopen::NmtState;

namespace {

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

}  // namespace legbench::master
