#pragma once
// What belongs to a bench rather than to a scenario: the bus, the drives' node-ids, the drive data, the
// limits the supervisor enforces, real-time settings. `legbench run --config bench.yaml`; without a file
// the defaults below run the embedded emulator on a virtual bus (a laptop or CI).
//
// Schema (every key optional; unknown keys are errors with a suggestion):
//
//   bench: lab-bench-1            # the bench's name in telemetry and reports (default: the host name)
//   bus: socketcan:can0           # a bus URL (drivers/can/bus_url.h); default: embedded, i.e. the daemon
//                                 # hosts a virtual hub and the drive emulator itself
//   sync_period_ms: 2             # the SYNC (and loop) period, 1..10 ms, whole ms (60C2h is set from it)
//   nodes: {knee: 1, ankle_pf: 2, ankle_ie: 3}   # CANopen node-ids 1..127, distinct; or per joint a map:
//     knee: {id: 1, profile: cia402, product_code: 0x..., absolute_encoder: true, home_offset_counts: 30000}
//       profile             epos4 (default) or cia402: the identity expected and the objects a drive must
//                           have (docs/drive-profiles.md, bench/run/drive_profile.h)
//       vendor_id           1018h:01 expected (epos4: maxon's 0x000000FB; cia402: not checked)
//       product_code        1018h:02 expected (default: not checked)
//       absolute_encoder    the drive's position survives power-off: home_offset_counts (the position
//       home_offset_counts  actual value at joint angle 0, increments) applies from the first TPDO1 and
//                           the run does not home the joint at its start pose
//   hip_node: 4                   # the hip-motion robot's node (scenario time to follow), 1..127
//   drives: drives.yaml           # drive, gear and encoder data (default: the built-in plant/params/drives.yaml);
//                                 # relative to this file
//   limits:
//     following_error_stop_deg: 3       # supervisor: safe stop beyond this |target - actual|
//     following_error_window_deg: 2     # the drives' own window (6065h), per joint at the joint
//     hard_margin_deg: 3                # hard limits = the joint ranges widened by this
//     ramp_speed_deg_per_s: 30          # the ramps to the start pose and back
//     missing_tpdo_cycles: 3
//     overruns_in_a_row: 5
//   realtime:
//     priority: 80                # SCHED_FIFO priority 1..99 (0 = do not ask for it)
//     cpu: -1                     # pin the loop thread to this CPU (-1 = no affinity)
//     lock_memory: true           # mlockall
//   lead_in_s: 0.5                # the gait's warped start and stop (bench/run/time_warp.h)
//   bring_up:                     # how the hip robot brings the leg up (docs/bring-up.md)
//     foot_clearance_m: 0.03      # the sole's clearance above the ground from connect to the end of ramp
//     hip_lift_max_m: 0.25        # the hip robot's travel above the scenario's start height
//     load_s: 1.5                 # the load phase (lifted -> the scenario's state at t = 0), >= 0.2 s
//     treadmill_speed_max_mps: 2  # the fastest belt the bench runs
//
// Errors: ConfigError "FILE:LINE:COL: key.path: message".

#include <array>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>

#include <legbench/plant/drive_parameters.h>
#include <legbench/plant/leg_parameters.h>

namespace legbench::config {

inline constexpr const char* kEmbeddedBus = "embedded";

struct BenchLimits {
  double following_error_stop_rad = 3.0 * std::numbers::pi / 180.0;
  double following_error_window_rad = 2.0 * std::numbers::pi / 180.0;
  double hard_margin_rad = 3.0 * std::numbers::pi / 180.0;
  double ramp_speed_radps = 30.0 * std::numbers::pi / 180.0;
  int missing_tpdo_cycles = 3;
  int overruns_in_a_row = 5;
};

struct RealtimeSettings {
  int priority = 80;
  int cpu = -1;
  bool lock_memory = true;
};

// Which drive a node is: what the bench expects of it (bench/run/drive_profile.h).
enum class DriveProfileKind : std::uint8_t { epos4, cia402 };
std::string_view to_string(DriveProfileKind profile);
std::optional<DriveProfileKind> drive_profile_named(std::string_view name);  // "epos4", "cia402"; else none

inline constexpr std::uint32_t kMaxonVendorId = 0x000000FB;

struct NodeSettings {
  DriveProfileKind profile = DriveProfileKind::epos4;
  std::optional<std::uint32_t> vendor_id{};     // 1018h:01; none: not checked
  std::optional<std::uint32_t> product_code{};  // 1018h:02; none: not checked
  bool absolute_encoder = false;
  std::int32_t home_offset_counts = 0;  // absolute encoder: 6064h at joint angle 0
};
NodeSettings default_node_settings(DriveProfileKind profile);

// The bring-up of the leg by the hip robot and the treadmill (bench/run/bring_up.h, docs/bring-up.md).
struct BringUpSettings {
  double foot_clearance_m = 0.03;       // from connect to the end of ramp, the sole stays this far up
  double hip_lift_max_m = 0.25;         // the robot's vertical travel above the scenario's hip at t = 0
  double load_s = 1.5;                  // the load phase when there is something to blend
  double treadmill_speed_max_mps = 2.0;  // the belt's top speed
};

struct BenchConfig {
  std::string bench;  // empty: the host name
  std::string bus = kEmbeddedBus;
  int sync_period_ms = 2;
  std::array<int, plant::kJointCount> nodes{1, 2, 3};
  std::array<NodeSettings, plant::kJointCount> node_settings{default_node_settings(DriveProfileKind::epos4),
                                                             default_node_settings(DriveProfileKind::epos4),
                                                             default_node_settings(DriveProfileKind::epos4)};
  int hip_node = 4;
  plant::DriveSet drives;
  std::string drives_source;  // what the drive data was read from
  BenchLimits limits;
  RealtimeSettings realtime;
  double lead_in_s = 0.5;
  BringUpSettings bring_up;
  std::string source;  // the file, or "(defaults)"

  bool embedded() const { return bus == kEmbeddedBus; }
};

BenchConfig default_bench_config();
BenchConfig load_bench_config(const std::filesystem::path& path);
BenchConfig parse_bench_config(const std::string& yaml_text, const std::string& display_name,
                               const std::filesystem::path& base_dir);

}  // namespace legbench::config
