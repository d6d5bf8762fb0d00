// CanopenMaster (canopen_master.h): node configuration (identity check, heartbeat times, the cyclic
// PDO set, by queued SDO transfers) and the bus-load check that guards it.

#include <legbench/drivers/master/canopen_master.h>

#include <algorithm>
#include <string>
#include <utility>

#include <legbench/drivers/canopen/object_dictionary.h>
#include <legbench/drivers/master/canopen_master_node.h>

namespace legbench::master {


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
