// The .deb (cmake/package.cmake, `./legbench package`): built by CPack into a folder of its own,
// its Depends, unpacked anywhere and run from there, and lintian's verdict (no error).

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace legbench::test {
namespace {

namespace fs = std::filesystem;

// One test, one package: building it is most of the time (CPack, strip, dpkg-shlibdeps), so every
// check is made on the same .deb rather than a build per test.
TEST(DebianPackage, IsNamedRightDependsOnWhatItUsesRunsUnpackedAnywhereAndLintianFindsNoError) {
  const TestDirectory dir("debian_package_");
  const CliRun cpack = run_command("cd " + shell_quote(LEGBENCH_BUILD_DIR) + " && " + LEGBENCH_CPACK +
                                       " -G DEB --config CPackConfig.cmake -B " + shell_quote(dir.path("out")),
                                   dir.dir());
  ASSERT_EQ(cpack.exit_code, 0) << cpack.out << cpack.err;
  fs::path deb;
  for (const auto& entry : fs::directory_iterator(dir.path("out"))) {
    if (entry.path().extension() == ".deb") deb = entry.path();
  }
  ASSERT_FALSE(deb.empty()) << cpack.out;

  // legbench_<version>-<revision>_<arch>.deb
  const CliRun arch = run_command("dpkg --print-architecture", dir.dir());
  EXPECT_EQ(deb.filename().string(),
            std::string("legbench_") + LEGBENCH_VERSION + "-1_" + arch.out.substr(0, arch.out.find('\n')) + ".deb");

  // The libraries' packages (dpkg-shlibdeps) and what it runs or serves; the browser is for tests only.
  const CliRun depends = run_command("dpkg-deb -f " + shell_quote(deb.string()) + " Depends", dir.dir());
  ASSERT_EQ(depends.exit_code, 0) << depends.err;
  for (const char* package : {"libddsc0debian", "libsimbody", "libyaml-cpp", "gnuplot-nox", "libjs-chart.js"}) {
    EXPECT_NE(depends.out.find(package), std::string::npos) << depends.out;
  }
  EXPECT_EQ(depends.out.find("chromium"), std::string::npos) << depends.out;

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
  const CliRun lintian = run_command("lintian --tag-display-limit 0 " + shell_quote(deb.string()), dir.dir());
  std::istringstream lines(lintian.out);
  for (std::string line; std::getline(lines, line);) {
    EXPECT_FALSE(line.starts_with("E: ")) << line;
  }
  EXPECT_NE(lintian.exit_code, 2) << lintian.err;
}

}  // namespace
}  // namespace legbench::test
