// find_data_root and data_path: see data_paths.h.

#include <legbench/bench/config/data_paths.h>

#include <array>
#include <fstream>
#include <string>
#include <system_error>
#include <utility>

namespace legbench::config {
namespace {

namespace fs = std::filesystem;

bool present(const fs::path& path) {  // no exception: an unreadable directory is simply not it
  std::error_code error;
  return fs::exists(path, error);
}

// The installed names (share/legbench/NAME) and where the same thing is in the source tree. The
// first component of a name decides, so "scenarios/level_walk.yaml" maps as "scenarios" does.
constexpr std::array<std::pair<std::string_view, std::string_view>, 5> kSourceLocations = {{
    {"web", "bench/dashboard/web"},
    {"cyclonedds-loopback.xml", "bench/telemetry/cyclonedds-loopback.xml"},
    {"scenarios", "scenarios"},
    {"drives.yaml", "plant/params/drives.yaml"},
    {"bench.example.yaml", "bench/config/bench.example.yaml"},
}};

bool is_source_tree(const fs::path& dir) {
  return present(dir / "CMakeLists.txt") && present(dir / "bench/dashboard/web/index.html");
}

// CMAKE_HOME_DIRECTORY of a CMakeCache.txt: the source tree of that build directory.
fs::path source_dir_of_cache(const fs::path& cache) {
  std::ifstream in(cache);
  const std::string key = "CMAKE_HOME_DIRECTORY:INTERNAL=";
  for (std::string line; std::getline(in, line);) {
    if (line.starts_with(key)) return line.substr(key.size());
  }
  return {};
}

}  // namespace

fs::path executable_directory() {
  std::error_code error;
  const fs::path executable = fs::read_symlink("/proc/self/exe", error);
  return error ? fs::path() : executable.parent_path();
}

DataRoot find_data_root(const fs::path& exe_dir) {
  if (exe_dir.empty()) return {};
  const fs::path share = exe_dir.parent_path() / "share" / "legbench";
  if (present(share / "web" / "index.html")) return {DataLayout::installed, share};
  // Walking up ends at the root, whose parent is itself.
  for (fs::path dir = exe_dir;; dir = dir.parent_path()) {
    if (is_source_tree(dir)) return {DataLayout::source_tree, dir};
    if (present(dir / "CMakeCache.txt")) {
      const fs::path source = source_dir_of_cache(dir / "CMakeCache.txt");
      if (!source.empty() && is_source_tree(source)) return {DataLayout::source_tree, source};
    }
    if (dir == dir.parent_path()) break;
  }
  return {};
}

const DataRoot& data_root() {
  static const DataRoot root = find_data_root(executable_directory());
  return root;
}

fs::path data_path(const DataRoot& root, std::string_view installed_name) {
  switch (root.layout) {
    case DataLayout::none:
      return {};
    case DataLayout::installed:
      return root.dir / installed_name;
    case DataLayout::source_tree:
      break;
  }
  const std::string_view head = installed_name.substr(0, installed_name.find('/'));
  const std::string_view rest = head.size() < installed_name.size() ? installed_name.substr(head.size() + 1) : "";
  for (const auto& [installed, source] : kSourceLocations) {
    if (installed == head) return rest.empty() ? root.dir / source : root.dir / source / rest;
  }
  return root.dir / installed_name;
}

fs::path data_path(std::string_view installed_name) { return data_path(data_root(), installed_name); }

}  // namespace legbench::config
