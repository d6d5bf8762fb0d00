#include <legbench/bench/run/drive_setup.h>

#include <chrono>
#include <cstdint>

#include <legbench/bench/config/drive_data_units.h>
#include <legbench/bench/run/drive_profile.h>
#include <legbench/bench/run/mode_control.h>
#include <legbench/bench/run/supervisor.h>
#include <legbench/drivers/cia402/drive_units.h>
#include <legbench/drivers/hip/hip_bus_load.h>
#include <legbench/drivers/master/cyclic_pdos.h>
#include <legbench/plant/drive_parameters.h>

namespace legbench::bench {

namespace {

// RPDO1 is watched by the drives: no set-point for this long and they fault (EMCY 8250h), so a daemon
// that dies cannot leave a leg enabled on its last target.
constexpr std::uint16_t kRpdoWatchdog_ms = 50;
constexpr auto kInProcessRpdoWatchdog_ms = static_cast<std::uint16_t>(kHostStallLimit_s * 1000.0);
constexpr auto kMasterHeartbeatConsumer = std::chrono::milliseconds(300);
constexpr auto kLockstepHeartbeatConsumer = std::chrono::milliseconds(1000);

}  // namespace

master::MasterConfig master_config(const config::BenchConfig& bench, const config::ControlScenario& control,
                                   bool lockstep, bool drives_in_process) {
  master::MasterConfig config;
  config.sync_period = std::chrono::milliseconds(bench.sync_period_ms);
  // Lockstep: how long (wall time) the exchange waits for a drive before it counts it missing. Long: an
  // emulated drive that is only starved of CPU (a loaded CI machine) must not make virtual time run on
  // without it, which would make the run depend on the host; a drive that is really silent is found
  // all the same, 10 s later.
  config.lockstep_guard = std::chrono::seconds(10);
  config.frames_never_lost = drives_in_process;
  if (drives_in_process) {
    config.transmit_wait = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(kHostStallLimit_s));
  }
  for (int j = 0; j < plant::kJointCount; ++j) {
    master::NodeConfig node;
    node.node = *canopen::NodeId::from(static_cast<unsigned>(bench.nodes[j]));
    node.master_heartbeat_consumer_time = kMasterHeartbeatConsumer;
    // Lockstep: the drives' heartbeats are watched on virtual time with a 1 s window. They used to slip
    // under CPU contention (the emulator looked at its timers only after draining a batch of frames,
    // which could hold several SYNCs); since it looks after every frame they come every 50 SYNCs, and
    // the longer window is margin only. A silent drive is caught by the exchange's own wait and the
    // missing-TPDO check long before.
    if (lockstep) node.heartbeat_consumer_time = kLockstepHeartbeatConsumer;
    // The identity the node's drive profile expects (drive_profile.h), as the bench file may narrow it.
    const config::NodeSettings& settings = bench.node_settings[j];
    node.expected_vendor_id = settings.vendor_id;
    node.expected_product_code = settings.product_code;
    // RPDO1 carries the set-point of the joint's mode (cyclic_pdos.h: 607Ah, 60FFh or 6071h); TPDO2 the
    // profile's actual values.
    node.pdos = profile_pdos(settings.profile, cia402_mode(control.modes[j]));
    // In real time a starved hub delays every RPDO1 to emulated drives; their watchdog guards against a
    // daemon that died, which in-process drives do not outlive (lockstep counts virtual time: unchanged).
    node.pdos.rpdo1_event_timer_ms = drives_in_process && !lockstep ? kInProcessRpdoWatchdog_ms : kRpdoWatchdog_ms;
    config.nodes.push_back(node);
  }
  // The loop sends the hip robot its clock and bring-up set-point every SYNC (bench_loop.cpp): on the
  // bus, so in its load.
  if (const auto hip_node = canopen::NodeId::from(static_cast<unsigned>(bench.hip_node))) {
    config.other_bus_traffic.push_back(hip::hip_robot_bus_load(*hip_node));
  }
  return config;
}

master::DriveConfig drive_config(const config::BenchConfig& bench, const config::ControlScenario& control, int joint) {
  const plant::DriveParameters& drive = bench.drives[joint];
  master::DriveConfig config;
  config.units = config::drive_units(drive);
  config.mode = cia402_mode(control.modes[joint]);
  // 6072h: what the gearhead may take for short peaks (its intermittent torque at the output, at the
  // joint through the linkage, kinematic as the drive's units are), written in every mode so that a
  // drive never keeps another run's limit. In cst the loop asks for torque itself, and RPDO1 and the
  // loop's clamp hold it there too; in csp and csv the drive's current limit binds first (24 A at the
  // knee against 19 A, with the shipped data).
  config.max_torque_Nm = drive.gearhead.max_intermittent_torque_Nm * plant::linkage_ratio(drive.linkage);
  config.following_error_window_rad = bench.limits.following_error_window_rad;
  config.max_speed_radps = plant::drive_speed_limit_radps(drive) / plant::total_ratio(drive);
  // The drive data's output current limit, when it gives one (else the drive keeps its own); 3001h:02 is
  // maxon's: a generic CiA 402 drive keeps its own.
  const config::NodeSettings& settings = bench.node_settings[joint];
  if (settings.profile == config::DriveProfileKind::epos4) config.output_current_limit_A = drive.output_current_limit_A;
  // An absolute encoder: the bench file's stored offset is the position at joint angle 0 from the start.
  if (settings.absolute_encoder) {
    config.absolute_encoder = true;
    config.units.home_offset_increments = settings.home_offset_counts;
  }
  return config;
}

}  // namespace legbench::bench
