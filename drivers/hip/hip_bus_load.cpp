#include <legbench/drivers/hip/hip_bus_load.h>

#include <legbench/drivers/hip/hip_bring_up_pdo.h>
#include <legbench/drivers/hip/hip_time_pdo.h>

namespace legbench::hip {

canopen::NodeLoad hip_robot_bus_load(canopen::NodeId node) {
  const auto rpdo = [](unsigned number, const char* name, std::uint32_t cob_id, const canopen::PdoMapping& mapping) {
    return canopen::PdoLoad{.direction = canopen::PdoDirection::receive,
                            .number = number,
                            .cob_id = canopen::PdoCobId{.can_id = cob_id},
                            .data_bytes = mapping.byte_length(),
                            .transmission = canopen::SyncEvery{1},
                            .name = name};
  };
  return canopen::NodeLoad{.node = node,
                           .pdos = {rpdo(1, "hip clock", scenario_clock_cob_id(node), kScenarioClockMapping),
                                    rpdo(2, "hip bring-up", bring_up_cob_id(node), kBringUpMapping)}};
}

}  // namespace legbench::hip
