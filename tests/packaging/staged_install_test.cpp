// An installed copy runs on its own data: `cmake --install` into a fresh folder under /tmp (no source
// tree above it, no build beside it), then the staged binary, started from /, runs the acceptance gait
// from the staged scenarios and serves the dashboard's page from the staged share/legbench/web.

#include <gtest/gtest.h>
#include <stdlib.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "tests/support/background_process.h"
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"
#include "tests/support/websocket_client.h"

namespace legbench::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// One install for the whole suite: it is what every test looks at, and it takes a few seconds.
class StagedInstall : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::string pattern = (fs::temp_directory_path() / "legbench-stage-XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    root_ = new fs::path(pattern);
    const CliRun install = run_command(std::string(LEGBENCH_CMAKE) + " --install " + shell_quote(LEGBENCH_BUILD_DIR) +
                                           " --prefix " + shell_quote((*root_ / "usr").string()),
                                       *root_);
    ASSERT_EQ(install.exit_code, 0) << install.err;
  }
  static void TearDownTestSuite() {
    if (root_ != nullptr) fs::remove_all(*root_);
    delete root_;
    root_ = nullptr;
  }
  static fs::path prefix() { return *root_ / "usr"; }
  static fs::path* root_;
};
fs::path* StagedInstall::root_ = nullptr;

TEST_F(StagedInstall, InstallsTheBinaryItsDataTheUnitTheManualAndTheDocs) {
  ASSERT_NE(root_, nullptr);
  for (const char* file : {"bin/legbench", "share/legbench/web/index.html", "share/legbench/cyclonedds-loopback.xml",
                           "share/legbench/scenarios/acceptance_gait.yaml", "share/legbench/drives.yaml",
                           "share/legbench/bench.example.yaml", "lib/systemd/system/legbench-bench.service",
                           "lib/systemd/system/legbench-serve.service", "lib/legbench/check-can-up", "share/man/man1/legbench-run.1.gz",
                           "share/doc/legbench/README.md", "share/doc/legbench/docs/packaging.md",
                           "share/doc/legbench/copyright", "share/doc/legbench/changelog.Debian.gz"}) {
    EXPECT_TRUE(fs::is_regular_file(prefix() / file)) << file;
  }
  EXPECT_FALSE(fs::exists(prefix() / "share/legbench/scenarios/generators"));
  // The unit starts the binary of this install, wherever the prefix is.
  const std::string unit = read_file(prefix() / "lib/systemd/system/legbench-bench.service");
  EXPECT_NE(unit.find("ExecStart=" + (prefix() / "bin/legbench").string() + " run " +
                      (prefix() / "share/legbench/scenarios/acceptance_gait.yaml").string()),
            std::string::npos)
      << unit;
  EXPECT_NE(unit.find("ExecStartPre=" + (prefix() / "lib/legbench/check-can-up").string()), std::string::npos) << unit;
  const std::string serve_unit = read_file(prefix() / "lib/systemd/system/legbench-serve.service");
  EXPECT_NE(serve_unit.find("ExecStart=" + (prefix() / "bin/legbench").string() + " serve "), std::string::npos) << serve_unit;
  EXPECT_NE(serve_unit.find("Type=notify"), std::string::npos) << serve_unit;
}

TEST_F(StagedInstall, RunsItsAcceptanceGaitFromAnyDirectory) {
  ASSERT_NE(root_, nullptr);
  const TestDirectory out("staged_run_");
  const CliRun run = run_command("cd / && " + shell_quote((prefix() / "bin/legbench").string()) + " run " +
                                     shell_quote((prefix() / "share/legbench/scenarios/acceptance_gait.yaml").string()) +
                                     " --lockstep --cycles 1 --no-dds --quiet --out " + shell_quote(out.path("runs")),
                                 out.dir());
  EXPECT_EQ(run.exit_code, 0) << run.err;
}

TEST_F(StagedInstall, ServesTheDashboardsPageFromItsShareFolder) {
  ASSERT_NE(root_, nullptr);
  const TestDirectory dir("staged_dashboard_");
  // A mark only the staged page has: the page served must be this tree's, not the source tree's.
  const fs::path page_file = prefix() / "share/legbench/web/index.html";
  std::ofstream(page_file, std::ios::app) << "<!-- staged copy -->\n";
  BackgroundProcess dashboard(shell_quote((prefix() / "bin/legbench").string()) + " dashboard --port 0 --port-file " +
                                  shell_quote(dir.path("port")) + " --runs " + shell_quote(dir.path("runs")) + " --quiet",
                              dir.dir(), "dashboard", "/");
  ASSERT_TRUE(dashboard.started());
  std::string port;
  for (auto deadline = std::chrono::steady_clock::now() + 20s; port.empty(); std::this_thread::sleep_for(50ms)) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "no port file; stderr:\n" << dashboard.err();
    if (fs::exists(dir.path("port"))) port = read_file(dir.path("port"));
  }
  const HttpReply page = http_get("127.0.0.1", static_cast<std::uint16_t>(std::stoi(port)), "/");
  EXPECT_EQ(page.status, 200);
  EXPECT_EQ(page.body, read_file(page_file));
  EXPECT_NE(page.body.find("<!-- staged copy -->"), std::string::npos);
  dashboard.terminate();
  EXPECT_TRUE(dashboard.wait_for_exit(10s).has_value());
}

}  // namespace
}  // namespace legbench::test
