#include <legbench/drivers/cia402/default_pdos.h>

namespace legbench::cia402::default_pdos {

using canopen::kCobIdRpdo2Base;
using canopen::kCobIdRpdo3Base;
using canopen::kCobIdRpdo4Base;
using canopen::kCobIdTpdo3Base;
using canopen::kCobIdTpdo4Base;
using canopen::NodeId;
using canopen::pdo_configuration_writes;
using canopen::pdo_disable_write;
using canopen::PdoCobId;
using canopen::PdoDirection;
using canopen::SdoWrite;

std::vector<SdoWrite> pdo_configuration(NodeId node) {
  std::vector<SdoWrite> writes;
  const auto append = [&writes](const std::vector<SdoWrite>& more) {
    writes.insert(writes.end(), more.begin(), more.end());
  };
  append(pdo_configuration_writes(PdoDirection::receive, 1, rpdo1_communication(node), kRpdo1Mapping));
  append(pdo_configuration_writes(PdoDirection::transmit, 1, tpdo1_communication(node), kTpdo1Mapping));
  append(pdo_configuration_writes(PdoDirection::transmit, 2, tpdo2_communication(node), kTpdo2Mapping));
  constexpr std::uint32_t kRpdoBases[] = {kCobIdRpdo2Base, kCobIdRpdo3Base, kCobIdRpdo4Base};
  for (unsigned n = 2; n <= 4; ++n) {
    writes.push_back(pdo_disable_write(PdoDirection::receive, n, PdoCobId{.can_id = kRpdoBases[n - 2] + node.value()}));
  }
  constexpr std::uint32_t kTpdoBases[] = {kCobIdTpdo3Base, kCobIdTpdo4Base};
  for (unsigned n = 3; n <= 4; ++n) {
    writes.push_back(pdo_disable_write(PdoDirection::transmit, n,
                                       PdoCobId{.can_id = kTpdoBases[n - 3] + node.value(), .rtr_allowed = false}));
  }
  return writes;
}

}  // namespace legbench::cia402::default_pdos
