// The run report: summary.json parses back with the verdict, each check, the stop, the versions and
// the bench configuration; report.md leads with the verdict, tabulates the checks and shows the figures;
// the terminal's summary leads with the verdict too.
#include "bench/run/run_report.h"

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
  s.verdict.checks = {{"completed", 0.0, 1.0, "fraction", false}, {"following_error_knee", 3.5, 0.5, "deg", false}};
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

TEST(RunReport, ACompletedRunHasNoStop) {
  const legbench::test::TestDirectory dir("legbench_report_");
  RunSummary s;
  s.verdict.passed = true;
  write_run_report(dir.dir(), s);
  EXPECT_TRUE(nlohmann::json::parse(read_file(dir.dir() / "summary.json"))["stop"].is_null());
  EXPECT_THROW(write_run_report("/nonexistent/legbench", s), std::runtime_error);
}

}  // namespace
