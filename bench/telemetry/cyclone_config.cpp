// ensure_cyclone_config: see cyclone_config.h.

#include <legbench/bench/telemetry/cyclone_config.h>

#include <legbench/bench/config/data_paths.h>

#include <cstdlib>
#include <mutex>
#include <system_error>

namespace legbench::telemetry {
std::filesystem::path find_loopback_config() {
  // An installed tree's share/legbench, or the source tree of a build (bench/config/data_paths.h).
  const std::filesystem::path file = config::data_path(kLoopbackConfigFileName);
  std::error_code error;
  return !file.empty() && std::filesystem::is_regular_file(file, error) ? std::filesystem::weakly_canonical(file, error)
                                                                        : std::filesystem::path();
}

CycloneConfig ensure_cyclone_config() {
  static std::mutex mutex;
  const std::lock_guard lock(mutex);
  if (const char* user = std::getenv(kCycloneUriVariable)) {
    return {CycloneConfigSource::user, user};
  }
  const std::filesystem::path file = find_loopback_config();
  if (file.empty()) return {CycloneConfigSource::builtin, {}};
  std::string uri = "file://" + file.string();
  ::setenv(kCycloneUriVariable, uri.c_str(), /*overwrite=*/0);
  return {CycloneConfigSource::loopback, std::move(uri)};
}

}  // namespace legbench::telemetry
