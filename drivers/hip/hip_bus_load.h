#pragma once
// What the daemon's frames to the hip-motion robot cost on the bus, for the master's bus-load check
// (canopen/bus_load.h): the scenario clock (hip_time_pdo.h, 200h + node) and the bring-up set-point
// (hip_bring_up_pdo.h, 300h + node), each 8 bytes, each sent every SYNC. They are not the master's
// PDOs (the bench loop sends them), but they share the SYNC cycle with the drives' (docs/drives.md).

#include <legbench/drivers/canopen/bus_load.h>
#include <legbench/drivers/canopen/cob_id.h>

namespace legbench::hip {

// The robot at `node` as the calculator's node: RPDO1 and RPDO2 every SYNC, on their COB-IDs; no
// heartbeat (legbench does not configure the robot's).
canopen::NodeLoad hip_robot_bus_load(canopen::NodeId node);

}  // namespace legbench::hip
