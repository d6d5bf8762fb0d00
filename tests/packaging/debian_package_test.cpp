// The .debs (cmake/package.cmake, `./legbench package`), legbench and legbench-dev: built by CPack into
// a folder of its own, their Depends and contents, the bench unpacked anywhere and run from there, and
// lintian's verdict on both (no error).

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <sstream>
#include <string>

#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace legbench::test {
namespace {

namespace fs = std::filesystem;

// One test, one build of the packages: building them is most of the time (CPack, strip,
// dpkg-shlibdeps), so every check is made on the same .debs rather than a build per test.
TEST(DebianPackage, IsNamedRightDependsOnWhatItUsesRunsUnpackedAnywhereAndLintianFindsNoError) {
  const TestDirectory dir("debian_package_");
  const CliRun cpack = run_command("cd " + shell_quote(LEGBENCH_BUILD_DIR) + " && " + LEGBENCH_CPACK +
                                       " -G DEB --config CPackConfig.cmake -B " + shell_quote(dir.path("out")),
                                   dir.dir());
  ASSERT_EQ(cpack.exit_code, 0) << cpack.out << cpack.err;
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir.path("out"))) {
    if (entry.path().extension() == ".deb") names.insert(entry.path().filename().string());
  }
  // <name>_<version>-<revision>_<arch>.deb: the bench and the CMake package (docs/packaging.md).
  const CliRun arch = run_command("dpkg --print-architecture", dir.dir());
  const std::string suffix = std::string("_") + LEGBENCH_VERSION + "-1_" + arch.out.substr(0, arch.out.find('\n')) + ".deb";
  ASSERT_EQ(names, (std::set<std::string>{"legbench" + suffix, "legbench-dev" + suffix})) << cpack.out;
  const fs::path deb = fs::path(dir.path("out")) / ("legbench" + suffix);
  const fs::path dev_deb = fs::path(dir.path("out")) / ("legbench-dev" + suffix);

  // The libraries' packages (dpkg-shlibdeps) and what it runs or serves; the browser is for tests only.
  const CliRun depends = run_command("dpkg-deb -f " + shell_quote(deb.string()) + " Depends", dir.dir());
  ASSERT_EQ(depends.exit_code, 0) << depends.err;
  for (const char* package : {"libddsc0debian", "libsimbody", "libyaml-cpp", "gnuplot-nox", "libjs-chart.js"}) {
    EXPECT_NE(depends.out.find(package), std::string::npos) << depends.out;
  }
  EXPECT_EQ(depends.out.find("chromium"), std::string::npos) << depends.out;
  // legbench-dev: what its CMake config finds, not the bench.
  const CliRun dev_depends = run_command("dpkg-deb -f " + shell_quote(dev_deb.string()) + " Depends", dir.dir());
  ASSERT_EQ(dev_depends.exit_code, 0) << dev_depends.err;
  for (const char* package : {"libeigen3-dev", "libsimbody-dev"}) {
    EXPECT_NE(dev_depends.out.find(package), std::string::npos) << dev_depends.out;
  }
  EXPECT_EQ(dev_depends.out.find("gnuplot"), std::string::npos) << dev_depends.out;

  // Each package holds its own part: no header in the bench's, no binary in the -dev.
  const CliRun contents = run_command("dpkg-deb -c " + shell_quote(deb.string()), dir.dir());
  EXPECT_NE(contents.out.find("./usr/bin/legbench"), std::string::npos) << contents.out;
  EXPECT_EQ(contents.out.find("./usr/include/"), std::string::npos) << contents.out;
  const CliRun dev_contents = run_command("dpkg-deb -c " + shell_quote(dev_deb.string()), dir.dir());
  for (const char* file : {"./usr/include/legbench/plant/newton_euler.h", "./usr/lib/cmake/legbench/legbench-config.cmake",
                           "./usr/lib/liblegbench_plant.a", "./usr/share/doc/legbench-dev/copyright"}) {
    EXPECT_NE(dev_contents.out.find(file), std::string::npos) << file << "\n" << dev_contents.out;
  }
  EXPECT_EQ(dev_contents.out.find("./usr/bin/"), std::string::npos) << dev_contents.out;

  // Unpacked anywhere, it runs its own acceptance gait from another directory.
  const fs::path root = dir.dir() / "root";
  const CliRun unpack = run_command("dpkg-deb -x " + shell_quote(deb.string()) + " " + shell_quote(root.string()), dir.dir());
  ASSERT_EQ(unpack.exit_code, 0) << unpack.err;
  const CliRun run = run_command("cd / && " + shell_quote((root / "usr/bin/legbench").string()) + " run " +
                                     shell_quote((root / "usr/share/legbench/scenarios/acceptance_gait.yaml").string()) +
                                     " --lockstep --cycles 1 --no-dds --quiet --out " + shell_quote(dir.path("runs")),
                                 dir.dir());
  EXPECT_EQ(run.exit_code, 0) << run.err;

  if (run_command("command -v lintian", dir.dir()).exit_code != 0) {
    GTEST_SKIP() << "lintian is not installed (./legbench test installs it); the other checks passed";
  }
  // Warnings and notes are judged in docs/packaging.md; an error fails. Exit 2 is lintian's own failure.
  const CliRun lintian = run_command("lintian --tag-display-limit 0 " + shell_quote(deb.string()) + " " +
                                         shell_quote(dev_deb.string()),
                                     dir.dir());
  std::istringstream lines(lintian.out);
  for (std::string line; std::getline(lines, line);) {
    EXPECT_FALSE(line.starts_with("E: ")) << line;
  }
  EXPECT_NE(lintian.exit_code, 2) << lintian.err;
}

}  // namespace
}  // namespace legbench::test
