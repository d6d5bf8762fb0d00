#pragma once
// Where legbench's data files are (the dashboard's page, the Cyclone loopback config, the shipped
// scenarios, the drive data, the example bench file), found at run time from the executable's own
// location, so that a tree installed or unpacked anywhere (cmake --install, dpkg-deb -x) runs as it
// is, and a build runs on its source tree. No path is compiled in. Lookup order (first match wins):
//   1. <dir of /proc/self/exe>/../share/legbench   an installed tree (docs/packaging.md)
//   2. a parent of the executable's directory that holds CMakeLists.txt and bench/dashboard/web:
//      the source tree of a build inside it (build/bin/legbench, build/tests/...)
//   3. a parent holding CMakeCache.txt: the source tree it names (CMAKE_HOME_DIRECTORY), for a
//      build directory outside the source tree (LEGBENCH_BUILD_DIR)

#include <filesystem>
#include <string_view>

namespace legbench::config {

enum class DataLayout { installed, source_tree, none };

struct DataRoot {
  DataLayout layout = DataLayout::none;
  std::filesystem::path dir;  // share/legbench, or the source tree; empty with DataLayout::none
};

// The directory of the running executable (/proc/self/exe), empty if it cannot be read.
std::filesystem::path executable_directory();

// The data root found from `exe_dir` by the order above (a parameter, for the tests).
DataRoot find_data_root(const std::filesystem::path& exe_dir);
// The same from this process's executable, looked up once.
const DataRoot& data_root();

// One data file or folder by its installed name (e.g. "web", "scenarios/acceptance_gait.yaml",
// "cyclonedds-loopback.xml"), mapped to where it is in the given root; empty with no root.
std::filesystem::path data_path(const DataRoot& root, std::string_view installed_name);
std::filesystem::path data_path(std::string_view installed_name);

}  // namespace legbench::config
