// bench/config/data_paths.h: the data root found from an executable's directory, installed tree
// first, then the source tree of a build (inside it, or named by a build directory's CMakeCache.txt).

#include <legbench/bench/config/data_paths.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/support/test_directory.h"

namespace legbench::config {
namespace {

namespace fs = std::filesystem;

void touch(const fs::path& file) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << "x\n";
}

TEST(DataPaths, AnInstalledTreeIsShareLegbenchBesideBin) {
  const test::TestDirectory tmp("data_paths_");
  touch(tmp.dir() / "usr/share/legbench/web/index.html");
  const DataRoot root = find_data_root(tmp.dir() / "usr/bin");
  EXPECT_EQ(root.layout, DataLayout::installed);
  EXPECT_EQ(root.dir, tmp.dir() / "usr/share/legbench");
  EXPECT_EQ(data_path(root, "scenarios/acceptance_gait.yaml"), root.dir / "scenarios/acceptance_gait.yaml");
  EXPECT_EQ(data_path(root, "web"), root.dir / "web");
}

TEST(DataPaths, ABuildInsideTheSourceTreeFindsItByWalkingUp) {
  const test::TestDirectory tmp("data_paths_");
  touch(tmp.dir() / "CMakeLists.txt");
  touch(tmp.dir() / "bench/dashboard/web/index.html");
  const DataRoot root = find_data_root(tmp.dir() / "build/tests");
  EXPECT_EQ(root.layout, DataLayout::source_tree);
  EXPECT_EQ(root.dir, tmp.dir());
  EXPECT_EQ(data_path(root, "web"), tmp.dir() / "bench/dashboard/web");
  EXPECT_EQ(data_path(root, "cyclonedds-loopback.xml"), tmp.dir() / "bench/telemetry/cyclonedds-loopback.xml");
  EXPECT_EQ(data_path(root, "scenarios/level_walk.yaml"), tmp.dir() / "scenarios/level_walk.yaml");
  EXPECT_EQ(data_path(root, "drives.yaml"), tmp.dir() / "plant/params/drives.yaml");
  EXPECT_EQ(data_path(root, "bench.example.yaml"), tmp.dir() / "bench/config/bench.example.yaml");
}

TEST(DataPaths, ABuildOutsideTheSourceTreeFindsItThroughItsCMakeCache) {
  const test::TestDirectory tmp("data_paths_");
  touch(tmp.dir() / "src/CMakeLists.txt");
  touch(tmp.dir() / "src/bench/dashboard/web/index.html");
  fs::create_directories(tmp.dir() / "out/bin");
  std::ofstream(tmp.dir() / "out/CMakeCache.txt") << "CMAKE_HOME_DIRECTORY:INTERNAL=" << (tmp.dir() / "src").string() << "\n";
  const DataRoot root = find_data_root(tmp.dir() / "out/bin");
  EXPECT_EQ(root.layout, DataLayout::source_tree);
  EXPECT_EQ(root.dir, tmp.dir() / "src");
}

TEST(DataPaths, TheInstalledTreeWinsOverASourceTreeAbove) {
  const test::TestDirectory tmp("data_paths_");
  touch(tmp.dir() / "CMakeLists.txt");
  touch(tmp.dir() / "bench/dashboard/web/index.html");
  touch(tmp.dir() / "stage/share/legbench/web/index.html");
  EXPECT_EQ(find_data_root(tmp.dir() / "stage/bin").layout, DataLayout::installed);
}

TEST(DataPaths, NothingFoundIsEmpty) {
  const test::TestDirectory tmp("data_paths_");
  const DataRoot root = find_data_root(tmp.dir() / "bin");
  EXPECT_EQ(root.layout, DataLayout::none);
  EXPECT_TRUE(data_path(root, "web").empty());
}

TEST(DataPaths, ThisBuildRunsOnItsSourceTree) {
  EXPECT_EQ(data_root().layout, DataLayout::source_tree);
  EXPECT_EQ(fs::weakly_canonical(data_root().dir), fs::weakly_canonical(LEGBENCH_SOURCE_DIR));
}

}  // namespace
}  // namespace legbench::config
