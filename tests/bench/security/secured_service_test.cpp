// The service on a secured lab (issue 15, "Who may move the leg"): with the lab's files made by
// `legbench security init`, an operator's request runs, a viewer may not request one (`submit` exits
// 2, "not permitted"), and a participant without security is not heard at all. Real processes, real
// certificates, a domain of their own.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "tests/support/background_process.h"
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace legbench {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using test::shell_quote;

std::string cli() { return shell_quote(LEGBENCH_CLI); }

// Cyclone's access control reads domains up to 230.
std::uint32_t secured_domain() {
  for (;;) {
    const std::uint32_t domain = test::process_test_domain();
    if (domain <= 230) return domain;
  }
}

TEST(SecuredService, AnOperatorsRequestRunsAViewersIsNotPermittedAndAStrangerIsNotHeard) {
  const test::TestDirectory dir("secured_service_");
  const fs::path lab = dir.dir() / "lab";
  const test::CliRun init = test::run_command(cli() + " security init " + shell_quote(lab.string()), dir.dir());
  ASSERT_EQ(init.exit_code, 0) << init.err;
  const std::string domain = std::to_string(secured_domain());
  test::BackgroundProcess service(cli() + " serve --security " + shell_quote(lab.string()) + " --domain " + domain + " --out " +
                                      shell_quote((dir.dir() / "runs").string()),
                                  dir.dir(), "serve");
  ASSERT_TRUE(service.wait_for_output("bench idle", 120000ms)) << service.err();
  const std::string submit = cli() + " submit " + shell_quote(std::string(LEGBENCH_SOURCE_DIR) + "/scenarios/acceptance_gait.yaml") +
                             " --lockstep --cycles 1 --domain " + domain;

  const test::CliRun operator_run = test::run_command(submit + " --security " + shell_quote(lab.string()) + " --role operator --timeout 60", dir.dir());
  EXPECT_EQ(operator_run.exit_code, 0) << operator_run.err << operator_run.out;

  const test::CliRun viewer = test::run_command(submit + " --security " + shell_quote(lab.string()) + " --role viewer --timeout 5", dir.dir());
  EXPECT_EQ(viewer.exit_code, 2) << viewer.err;
  EXPECT_NE(viewer.err.find("not permitted"), std::string::npos) << viewer.err;

  const test::CliRun stranger = test::run_command(submit + " --timeout 3", dir.dir());
  EXPECT_EQ(stranger.exit_code, 2) << stranger.err;
  EXPECT_NE(stranger.err.find("no service answered"), std::string::npos) << stranger.err;

  const test::CliRun status = test::run_command(cli() + " status --security " + shell_quote(lab.string()) + " --domain " + domain, dir.dir());
  EXPECT_EQ(status.exit_code, 0) << status.err;
  EXPECT_NE(status.out.find("runs done 1"), std::string::npos) << status.out;  // only the operator's ran

  service.terminate();
  EXPECT_EQ(service.wait_for_exit(60000ms), 0) << service.err();
}

}  // namespace
}  // namespace legbench
