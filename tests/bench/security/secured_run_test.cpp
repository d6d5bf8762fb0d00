// A secured run end to end, the built binaries as a lab runs them: `legbench run --security DIR` (the
// service) records nothing it should not, `legbench record --security DIR` (the viewer) records the
// whole run with nothing lost and ends with its verdict, and a `legbench record` without security on
// the same domain sees no run at all.

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/bench/security/security_test_support.h"
#include "tests/support/background_process.h"
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using legbench::test::BackgroundProcess;
using legbench::test::CliRun;
using legbench::test::only_folder;
using legbench::test::read_file;
using legbench::test::run_legbench;
using legbench::test::shell_quote;

// Bounds on waits for another process, never asserted on: they only keep a failing test from hanging.
constexpr auto kRecorderStartBound = 30s;
constexpr auto kRecorderEndBound = 90s;

TEST(SecuredRun, TheViewerRecordsTheWholeRunAndAPlainRecorderSeesNone) {
  legbench::test::TestDirectory dir("legbench_secured_run_");
  const fs::path lab = legbench::test::make_lab(dir.dir());
  const std::string domain = std::to_string(legbench::test::security_test_domain());
  const std::string cli = shell_quote(LEGBENCH_CLI);
  BackgroundProcess secured(cli + " record --domain " + domain + " --out " + shell_quote(dir.path("secured")) +
                                " --security " + shell_quote(lab.string()),
                            dir.dir(), "secured", LEGBENCH_SOURCE_DIR);
  BackgroundProcess plain(cli + " record --domain " + domain + " --out " + shell_quote(dir.path("plain")), dir.dir(), "plain",
                          LEGBENCH_SOURCE_DIR);
  ASSERT_TRUE(secured.wait_for_output("recording domain", kRecorderStartBound)) << secured.err();
  ASSERT_TRUE(plain.wait_for_output("recording domain", kRecorderStartBound)) << plain.err();

  const CliRun run = run_legbench("run scenarios/acceptance_gait.yaml --lockstep --cycles 1 --quiet --domain " + domain +
                                      " --out " + shell_quote(dir.path("runs")) + " --security " + shell_quote(lab.string()),
                                  dir.dir());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const fs::path run_folder = only_folder(dir.path("runs"));
  const nlohmann::json summary = nlohmann::json::parse(read_file(run_folder / "summary.json"));
  const std::uint64_t written = summary.at("telemetry").at("written").at("JointState").get<std::uint64_t>();
  ASSERT_GT(written, 1000U);
  EXPECT_EQ(summary.at("telemetry").at("write_errors"), 0U);

  // The viewer's recording: ended by the run's verdict, every JointState from seq 0, none lost.
  const std::optional<int> secured_exit = secured.wait_for_exit(kRecorderEndBound);
  ASSERT_EQ(secured_exit.value_or(-1), 0) << secured.out() << secured.err();
  EXPECT_NE(secured.out().find("stopped by the run's AcceptanceResult"), std::string::npos) << secured.out();
  const fs::path recording = dir.dir() / "secured" / summary.at("run_id").get<std::string>();
  const nlohmann::json recorded = nlohmann::json::parse(read_file(recording / "recording.json"));
  EXPECT_EQ(recorded["first_seq"], 0);
  EXPECT_EQ(recorded["last_seq"], written - 1);
  EXPECT_EQ(recorded["joint_states_received"], written);
  EXPECT_EQ(recorded["seq_gaps"], 0);
  EXPECT_EQ(recorded["telemetry_lost"], 0);
  EXPECT_EQ(recorded["complete"], true);

  // The plain recorder, on the same domain all along, saw no run.
  plain.terminate();
  ASSERT_TRUE(plain.wait_for_exit(kRecorderEndBound).has_value()) << plain.err();
  EXPECT_NE(plain.out().find("no run seen on domain " + domain), std::string::npos) << plain.out() << plain.err();
  EXPECT_FALSE(fs::exists(dir.path("plain")) && !fs::is_empty(dir.path("plain")));
}

}  // namespace
