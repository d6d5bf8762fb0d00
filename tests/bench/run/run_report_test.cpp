// The run report: summary.json parses back with the verdict, each check, the stop, the versions and
// the bench configuration; report.md leads with the verdict, tabulates the checks and shows the figures;
// the terminal's summary leads with the verdict too.
#include <legbench/bench/report/run_report.h>

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/test_directory.h"

namespace {

using namespace legbench::bench;

using legbench::test::read_file;

TEST(RunReport, JsonAndSummaryCarryTheVerdictChecksAndStop) {
  const legbench::test::TestDirectory dir("legbench_report_");
  RunSummary s;
  s.run_id = "acceptance_gait-20261214T031500Z-42";
  s.scenario = "acceptance_gait";
  s.lockstep = true;
  s.cycles = 4750;
  s.period_s = 0.002;
  s.phases = {{RunPhase::connect, 0, 10}, {RunPhase::gait, 200, 4700}};
  s.stop_reason = "following_error";
  s.stop_detail = "knee following error 0.061 rad exceeds 0.05 rad";
  s.verdict.passed = false;
  s.verdict.checks = {{"completed", 0.0, 1.0, "fraction", CheckState::failed},
                      {"following_error_knee", 3.5, 0.5, "deg", CheckState::failed}};
  s.figures = {{"joints.png", "Joint angles"}};
  write_run_report(dir.dir(), s);
  const nlohmann::json report = nlohmann::json::parse(read_file(dir.dir() / "summary.json"));
  EXPECT_EQ(report["run_id"], s.run_id);
  EXPECT_EQ(report["mode"], "lockstep");
  EXPECT_EQ(report["verdict"]["passed"], false);
  ASSERT_EQ(report["verdict"]["checks"].size(), 2u);
  EXPECT_EQ(report["verdict"]["checks"][1]["name"], "following_error_knee");
  EXPECT_DOUBLE_EQ(report["verdict"]["checks"][1]["measured"].get<double>(), 3.5);
  EXPECT_EQ(report["stop"]["reason"], "following_error");
  EXPECT_EQ(report["phases"][1]["phase"], "gait");
  EXPECT_EQ(report["versions"]["cyclonedds"], "0.10.2");
  EXPECT_EQ(report["bench_config"]["sync_period_ms"], 2);
  EXPECT_EQ(report["figures"][0]["file"], "joints.png");
  const std::string markdown = read_file(dir.dir() / "report.md");
  EXPECT_EQ(markdown.rfind("# Run acceptance_gait-20261214T031500Z-42: FAIL\n", 0), 0u) << markdown;
  EXPECT_NE(markdown.find("| following_error_knee | 3.5 | 0.5 | deg | **FAILED** |"), std::string::npos) << markdown;
  EXPECT_NE(markdown.find("![Joint angles](joints.png)"), std::string::npos) << markdown;
  EXPECT_NE(markdown.find("**Safe stop: following_error**"), std::string::npos) << markdown;
  const std::string summary = summary_text(s);
  EXPECT_EQ(summary.rfind("Run acceptance_gait-20261214T031500Z-42: FAIL\n", 0), 0u) << summary;
  EXPECT_NE(summary.find("SAFE STOP: following_error: knee following error 0.061 rad exceeds 0.05 rad"), std::string::npos);
  EXPECT_NE(summary.find("following_error_knee"), std::string::npos);
}

// A check not judged, in each file: summary.json says its state and no number (and `passed` false, so
// that a reader of `passed` alone never takes it for a pass); report.md and the terminal neither "ok"
// nor "FAILED", and the verdict with the count.
TEST(RunReport, ACheckNotJudgedIsNeitherOkNorFailedAndTheVerdictCountsIt) {
  const legbench::test::TestDirectory dir("legbench_report_");
  RunSummary s;
  s.run_id = "r-7";
  s.verdict.checks = {{"completed", 1.0, 1.0, "fraction", CheckState::passed},
                      {"telemetry_loss", 0.0, 0.0, "count", CheckState::not_judged}};
  s.verdict.passed = verdict_passed(s.verdict.checks);
  s.telemetry_published = false;
  write_run_report(dir.dir(), s);
  const nlohmann::json report = nlohmann::json::parse(read_file(dir.dir() / "summary.json"));
  EXPECT_EQ(report["verdict"]["passed"], true);
  EXPECT_EQ(report["verdict"]["not_judged"], 1);
  EXPECT_EQ(report["telemetry"]["published"], false);
  const nlohmann::json& loss = report["verdict"]["checks"][1];
  EXPECT_EQ(loss["state"], "not_judged");
  EXPECT_EQ(loss["passed"], false);
  EXPECT_TRUE(loss["measured"].is_null());
  EXPECT_EQ(report["verdict"]["checks"][0]["state"], "passed");
  const std::string markdown = read_file(dir.dir() / "report.md");
  EXPECT_EQ(markdown.rfind("# Run r-7: PASS (1 check not judged)\n", 0), 0u) << markdown;
  EXPECT_NE(markdown.find("| telemetry_loss | — | 0 | count | *not judged* |"), std::string::npos) << markdown;
  const std::string text = summary_text(s);
  EXPECT_EQ(text.rfind("Run r-7: PASS (1 check not judged)\n", 0), 0u) << text;
  const std::size_t row = text.find("  telemetry_loss");
  ASSERT_NE(row, std::string::npos) << text;
  const std::string line = text.substr(row, text.find('\n', row) - row);
  EXPECT_TRUE(line.ends_with("not judged")) << line;
  EXPECT_NE(line.find(" - count "), std::string::npos) << "no measured 0: " << line;
  // And a failure beside it: FAIL, with the count still said.
  s.verdict.checks[0].state = CheckState::failed;
  s.verdict.passed = verdict_passed(s.verdict.checks);
  EXPECT_EQ(summary_text(s).rfind("Run r-7: FAIL (1 check not judged)\n", 0), 0u);
}

TEST(RunReport, ACompletedRunHasNoStop) {
  const legbench::test::TestDirectory dir("legbench_report_");
  RunSummary s;
  s.verdict.passed = true;
  write_run_report(dir.dir(), s);
  EXPECT_TRUE(nlohmann::json::parse(read_file(dir.dir() / "summary.json"))["stop"].is_null());
  EXPECT_THROW(write_run_report("/nonexistent/legbench", s), std::runtime_error);
}

}  // namespace
