#pragma once
// How `legbench run` sets up the CANopen master and the three CiA 402 drives for a bench and a
// scenario: node-ids, heartbeats, the RPDO1 watchdog, each joint's mode of operation (the scenario's
// control block) with the RPDO1 mapping of that mode, units, limits. Shared by the daemon and the tests
// that run the loop in-process, so that both bring the drives up alike.

#include <legbench/bench/config/bench_config.h>
#include <legbench/bench/config/scenario.h>
#include <legbench/drivers/master/canopen_master.h>
#include <legbench/drivers/master/drive_control.h>

namespace legbench::bench {

// lockstep: the drives' heartbeats are watched with a longer window (see the .cpp). drives_in_process:
// the drives are emulated in the daemon's own process (and die with it): their RPDO1 watchdog is set to
// what the host may stall them (supervisor.h, kHostStallLimit_s) instead of a real drive's, and their
// in-process hub loses no frame (MasterConfig::frames_never_lost).
master::MasterConfig master_config(const config::BenchConfig& bench, const config::ControlScenario& control,
                                   bool lockstep, bool drives_in_process = false);
master::DriveConfig drive_config(const config::BenchConfig& bench, const config::ControlScenario& control, int joint);

}  // namespace legbench::bench
