#pragma once
// Which Cyclone DDS configuration the bench's participants use. Cyclone reads CYCLONEDDS_URI when a
// process creates its first participant on a domain. When the user has set it, that wins (a lab
// network with multicast, a tuned config). When it is unset, ensure_cyclone_config() points it at
// cyclonedds-loopback.xml, which works on a machine whose loopback cannot multicast: interface `lo`,
// no multicast, unicast discovery to 127.0.0.1 (see the file).
//
// The file is share/legbench/cyclonedds-loopback.xml of an installed tree, or
// bench/telemetry/cyclonedds-loopback.xml of the source tree a build runs from: found from the
// executable's location by bench/config/data_paths.h, never through a compiled-in path.
// DdsPublisher and DdsRecorder call ensure_cyclone_config() before they create their participant;
// call it yourself first when your process makes participants of its own.

#include <filesystem>
#include <string>

namespace legbench::telemetry {

inline constexpr const char* kCycloneUriVariable = "CYCLONEDDS_URI";
inline constexpr const char* kLoopbackConfigFileName = "cyclonedds-loopback.xml";

enum class CycloneConfigSource {
  user,      // CYCLONEDDS_URI was set (possibly to an empty string); left as it was
  loopback,  // CYCLONEDDS_URI was unset; now file://<the loopback config>
  builtin,   // unset and no loopback config file found: Cyclone's built-in defaults
};

struct CycloneConfig {
  CycloneConfigSource source = CycloneConfigSource::builtin;
  std::string uri;  // the value of CYCLONEDDS_URI after the call (empty for builtin)
};

// The loopback config file by the search order above; empty when none exists.
std::filesystem::path find_loopback_config();

// Sets CYCLONEDDS_URI=file://<find_loopback_config()> if it is unset. Thread-safe against itself
// (not against other threads calling setenv/getenv at the same moment — call it early).
CycloneConfig ensure_cyclone_config();

}  // namespace legbench::telemetry
