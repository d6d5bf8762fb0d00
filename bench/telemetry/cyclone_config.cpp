// ensure_cyclone_config: see cyclone_config.h.

#include "bench/telemetry/cyclone_config.h"

#include <cstdlib>
#include <mutex>
#include <system_error>

namespace legbench::telemetry {
namespace {

std::filesystem::path executable_directory() {
  std::error_code error;
  const std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::filesystem::path() : executable.parent_path();
}

bool is_file(const std::filesystem::path& path) {
  std::error_code error;
  return !path.empty() && std::filesystem::is_regular_file(path, error);
}

}  // namespace

std::filesystem::path find_loopback_config() {
  const std::filesystem::path exe_dir = executable_directory();
  if (!exe_dir.empty()) {
    for (const std::filesystem::path& candidate :
         {exe_dir / kLoopbackConfigFileName, exe_dir / ".." / "share" / "legbench" / kLoopbackConfigFileName}) {
      if (is_file(candidate)) return std::filesystem::weakly_canonical(candidate);
    }
  }
  const std::filesystem::path source(LEGBENCH_TELEMETRY_SOURCE_CONFIG);
  return is_file(source) ? source : std::filesystem::path();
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
