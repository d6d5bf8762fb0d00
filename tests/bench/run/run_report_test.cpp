// The run report: report.json parses back with the verdict, each check and the stop; summary.txt
// leads with the verdict.
#include "bench/run/run_report.h"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/test_directory.h"

namespace {

using namespace legbench::bench;

std::string read(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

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
  write_run_report(dir.dir(), s);
  const nlohmann::json report = nlohmann::json::parse(read(dir.dir() / "report.json"));
  EXPECT_EQ(report["run_id"], s.run_id);
  EXPECT_EQ(report["mode"], "lockstep");
  EXPECT_EQ(report["verdict"]["passed"], false);
  ASSERT_EQ(report["verdict"]["checks"].size(), 2u);
  EXPECT_EQ(report["verdict"]["checks"][1]["name"], "following_error_knee");
  EXPECT_DOUBLE_EQ(report["verdict"]["checks"][1]["measured"].get<double>(), 3.5);
  EXPECT_EQ(report["stop"]["reason"], "following_error");
  EXPECT_EQ(report["phases"][1]["phase"], "gait");
  const std::string summary = read(dir.dir() / "summary.txt");
  EXPECT_EQ(summary.rfind("Run acceptance_gait-20261214T031500Z-42: FAIL\n", 0), 0u) << summary;
  EXPECT_NE(summary.find("SAFE STOP: following_error: knee following error 0.061 rad exceeds 0.05 rad"), std::string::npos);
  EXPECT_NE(summary.find("following_error_knee"), std::string::npos);
}

TEST(RunReport, ACompletedRunHasNoStop) {
  const legbench::test::TestDirectory dir("legbench_report_");
  RunSummary s;
  s.verdict.passed = true;
  write_run_report(dir.dir(), s);
  EXPECT_TRUE(nlohmann::json::parse(read(dir.dir() / "report.json"))["stop"].is_null());
  EXPECT_THROW(write_run_report("/nonexistent/legbench", s), std::runtime_error);
}

}  // namespace
