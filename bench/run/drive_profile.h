#pragma once
// A drive profile: what `legbench run` expects of the drive at a node — its identity and every object
// the bench writes or reads, each required or optional (docs/drive-profiles.md is the same table in
// prose, with the reasons). The run reads every object of the table by SDO before it configures
// anything (drive_probe.h): a required one missing refuses the run (exit 2, naming the node, the object
// and the SDO abort code) before any drive is enabled; an optional one missing turns its feature off,
// with one warning and a line in the run report saying what replaces it.
//
//   epos4    maxon EPOS4 (the default): maxon's vendor-id, the manufacturer objects 3001h:02 (current
//            limit), 30D1h:02 (current actual, TPDO2) and 3201h:02 (motor temperature) on top
//   cia402   any CiA 402 servo drive: CiA 301 and CiA 402 objects only; no current or temperature is
//            measured (they have no standard object legbench could rely on)

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <legbench/bench/config/bench_config.h>
#include <legbench/drivers/canopen/object_dictionary.h>
#include <legbench/drivers/cia402/modes.h>
#include <legbench/drivers/master/cyclic_pdos.h>

namespace legbench::bench {

enum class ObjectNeed : std::uint8_t { required, optional, unused };

// What goes off when an optional object is missing.
enum class DriveFeature : std::uint8_t {
  none,
  product_code_check,
  heartbeat_consumer,      // 1016h:01
  interpolation_period,    // 60C2h
  following_error_window,  // 6065h
  max_speed,               // 6080h
  quick_stop_option,       // 605Ah
  current_limit,           // 3001h:02
  temperature,             // 3201h:02
};

// Which cyclic modes an object belongs to (the mode's target is required in that mode only).
enum ModeMask : std::uint8_t { kCsp = 1, kCsv = 2, kCst = 4, kAllModes = kCsp | kCsv | kCst };

struct ProfileObject {
  canopen::ObjectAddress object;
  const char* name;
  ObjectNeed epos4;
  ObjectNeed cia402;
  std::uint8_t modes;
  DriveFeature feature;       // optional objects: the feature that goes off
  const char* when_missing;   // optional objects: what the run does without it
};

// The table (the PDO communication and mapping objects come from the PDO set: pdo_objects()).
std::span<const ProfileObject> profile_objects();
ObjectNeed need_of(const ProfileObject& object, config::DriveProfileKind profile);

// The objects the run probes on a node of this profile in this mode: the table's, then every PDO
// communication and mapping object the master writes for `pdos` (all required: the cyclic exchange,
// and the RPDO1 watchdog 1400h:05, which is what stops a drive whose daemon died).
struct ProbeItem {
  canopen::ObjectAddress object;
  std::string name;
  bool required = true;
  DriveFeature feature = DriveFeature::none;
  std::string when_missing;
};
std::vector<ProbeItem> probe_items(const config::NodeSettings& node, cia402::Mode mode, canopen::NodeId id,
                                   const master::CyclicPdoSet& pdos);

// The cyclic PDOs of a profile in a mode: epos4 maps 30D1h:02 (current actual) into TPDO2, cia402
// TPDO2 carries the velocity only.
master::CyclicPdoSet profile_pdos(config::DriveProfileKind profile, cia402::Mode mode);
// Whether the drive's motor current is measured (TPDO2 has 30D1h:02).
bool measures_current(config::DriveProfileKind profile);

}  // namespace legbench::bench
