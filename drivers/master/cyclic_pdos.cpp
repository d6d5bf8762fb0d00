#include <legbench/drivers/master/cyclic_pdos.h>

namespace legbench::master {

using canopen::PdoDirection;

canopen::PdoMapping rpdo1_mapping_for(cia402::Mode mode) {
  switch (mode) {
    case cia402::Mode::cyclic_sync_velocity: return kCsvRpdo1Mapping;
    case cia402::Mode::cyclic_sync_torque: return kCstRpdo1Mapping;
    default: return cia402::default_pdos::kRpdo1Mapping;
  }
}

CyclicPdoSet cyclic_pdos_for(cia402::Mode mode) {
  CyclicPdoSet set;
  set.rpdo1 = rpdo1_mapping_for(mode);
  return set;
}

std::vector<canopen::SdoWrite> configuration_writes(canopen::NodeId node, const CyclicPdoSet& pdos) {
  namespace dp = cia402::default_pdos;
  std::vector<canopen::SdoWrite> writes;
  const auto append = [&writes](const std::vector<canopen::SdoWrite>& more) {
    writes.insert(writes.end(), more.begin(), more.end());
  };
  canopen::PdoCommunication rpdo1 = dp::rpdo1_communication(node);
  rpdo1.event_timer_ms = pdos.rpdo1_event_timer_ms;
  append(canopen::pdo_configuration_writes(PdoDirection::receive, 1, rpdo1, pdos.rpdo1));
  append(canopen::pdo_configuration_writes(PdoDirection::transmit, 1, dp::tpdo1_communication(node), pdos.tpdo1));
  canopen::PdoCommunication tpdo2 = dp::tpdo2_communication(node);
  if (pdos.tpdo2.empty()) {
    tpdo2.cob_id.valid = false;
    writes.push_back(canopen::pdo_disable_write(PdoDirection::transmit, 2, tpdo2.cob_id));
  } else {
    tpdo2.transmission_type = static_cast<std::uint8_t>(pdos.tpdo2_every_n);
    append(canopen::pdo_configuration_writes(PdoDirection::transmit, 2, tpdo2, pdos.tpdo2));
  }
  constexpr std::uint32_t kRpdoBases[] = {canopen::kCobIdRpdo2Base, canopen::kCobIdRpdo3Base,
                                          canopen::kCobIdRpdo4Base};
  for (unsigned n = 2; n <= 4; ++n) {
    writes.push_back(canopen::pdo_disable_write(PdoDirection::receive, n,
                                                canopen::PdoCobId{.can_id = kRpdoBases[n - 2] + node.value()}));
  }
  constexpr std::uint32_t kTpdoBases[] = {canopen::kCobIdTpdo3Base, canopen::kCobIdTpdo4Base};
  for (unsigned n = 3; n <= 4; ++n) {
    writes.push_back(canopen::pdo_disable_write(
        PdoDirection::transmit, n, canopen::PdoCobId{.can_id = kTpdoBases[n - 3] + node.value(), .rtr_allowed = false}));
  }
  return writes;
}

std::optional<std::size_t> find_entry(const canopen::PdoMapping& mapping, canopen::ObjectAddress object) {
  const auto entries = mapping.entries();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (entries[i].object == object) return i;
  }
  return std::nullopt;
}

}  // namespace legbench::master
