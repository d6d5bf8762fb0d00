// The verdict: each check against its limit; a safe-stopped run fails whatever it measured.
#include <legbench/bench/run/acceptance.h>

#include <algorithm>
#include <numbers>

#include <gtest/gtest.h>

namespace {

using namespace legbench::bench;
using legbench::config::AcceptanceLimits;
using legbench::plant::JointVector;

const AcceptanceCheck& check(const AcceptanceVerdict& v, const std::string& name) {
  const auto it = std::find_if(v.checks.begin(), v.checks.end(), [&](const AcceptanceCheck& c) { return c.name == name; });
  EXPECT_NE(it, v.checks.end()) << name;
  return *it;
}

TEST(Acceptance, AGoodRunPassesEveryCheck) {
  RunStatistics s;
  for (int k = 0; k < 100; ++k) s.add_tracking(JointVector(0.1, 0.0, 0.0), JointVector(0.1 + 1e-3, 0.0, -2e-4));
  s.gait_cycles = 100;
  s.add_currents(JointVector(-3.0, 1.0, 0.1));
  const AcceptanceVerdict v = evaluate_acceptance(AcceptanceLimits{}, s, {.planned_gait_cycles = 100});
  EXPECT_TRUE(v.passed);
  EXPECT_NEAR(check(v, "following_error_knee").measured, 1e-3 * 180.0 / std::numbers::pi, 1e-9);
  EXPECT_NEAR(check(v, "following_error_knee").limit, 1.0, 1e-12);
  EXPECT_EQ(check(v, "completed").measured, 1.0);
  EXPECT_TRUE(std::none_of(v.checks.begin(), v.checks.end(), [](const AcceptanceCheck& c) { return c.name == "wakeup_latency_p999"; }));
}

TEST(Acceptance, EachLimitCanFailTheRun) {
  AcceptanceLimits limits;
  limits.current_max_A = std::array<double, 3>{2.0, 2.0, 2.0};
  RunStatistics s;
  s.add_tracking(JointVector::Zero(), JointVector(0.0, 0.03, 0.0));  // 1.7 deg at ankle_pf
  s.gait_cycles = 1;
  s.add_currents(JointVector(2.5, 0.0, 0.0));
  s.faults = 1;
  s.overruns = 2;
  s.telemetry_loss = 3;
  s.wakeup_latency_p999_s = 600e-6;
  const AcceptanceVerdict v = evaluate_acceptance(limits, s, {.planned_gait_cycles = 1, .real_time = true});
  EXPECT_FALSE(v.passed);
  for (const char* failing : {"following_error_ankle_pf", "current_knee", "faults", "overruns", "telemetry_loss",
                              "wakeup_latency_p999"}) {
    EXPECT_FALSE(check(v, failing).passed()) << failing;
  }
  EXPECT_TRUE(check(v, "following_error_knee").passed());
  EXPECT_TRUE(check(v, "completed").passed());
}

// The drives' winding temperatures (3201h:02): the highest against the limit, a drive never read is
// not judged (neither a pass nor a failure, no made-up 0 degC), and a recording without the
// temperature columns has no such check.
TEST(Acceptance, DriveTemperatureAgainstItsLimitAndNeverReadIsNotJudged) {
  RunStatistics s;
  s.gait_cycles = 1;
  const RunFacts facts{.planned_gait_cycles = 1};
  const auto named = [](const AcceptanceVerdict& v, const std::string& name) {
    return std::any_of(v.checks.begin(), v.checks.end(), [&](const AcceptanceCheck& c) { return c.name == name; });
  };
  EXPECT_FALSE(named(evaluate_acceptance(AcceptanceLimits{}, s, facts), "drive_temperature_knee"));
  s.drive_temperature_recorded = true;
  s.max_drive_temperature_C = {31.5, 100.0, 26.0};
  AcceptanceVerdict v = evaluate_acceptance(AcceptanceLimits{}, s, facts);
  EXPECT_TRUE(v.passed);
  EXPECT_EQ(check(v, "drive_temperature_knee").measured, 31.5);
  EXPECT_EQ(check(v, "drive_temperature_knee").limit, 100.0);
  EXPECT_EQ(check(v, "drive_temperature_knee").unit, "degC");
  EXPECT_TRUE(check(v, "drive_temperature_ankle_pf").passed()) << "at the limit is within it";
  AcceptanceLimits tight;
  tight.drive_temperature_max_C = {30.0, 100.0, 100.0};
  v = evaluate_acceptance(tight, s, facts);
  EXPECT_FALSE(v.passed);
  EXPECT_FALSE(check(v, "drive_temperature_knee").passed());
  EXPECT_TRUE(check(v, "drive_temperature_ankle_ie").passed());
  s.max_drive_temperature_C[2].reset();  // ankle_ie never answered
  v = evaluate_acceptance(AcceptanceLimits{}, s, facts);
  EXPECT_EQ(check(v, "drive_temperature_ankle_ie").state, CheckState::not_judged);
  EXPECT_EQ(check(v, "drive_temperature_knee").state, CheckState::passed);
  EXPECT_TRUE(v.passed) << "a check not judged does not fail the run";
  EXPECT_EQ(v.not_judged(), 1u + 3u + 1u) << "ankle_ie; the motor duty of a recording without rows; lockstep overruns";
  // ... nor does it pass one: a judged failure beside it still fails the run.
  v = evaluate_acceptance(tight, s, facts);
  EXPECT_FALSE(v.passed);
  EXPECT_EQ(check(v, "drive_temperature_ankle_ie").state, CheckState::not_judged);
}

// Checks that measured nothing are not judged, with a measured 0 that means nothing: telemetry loss
// without a DDS writer (--no-dds), overruns in lockstep (virtual time has no deadline), following
// error when no gait cycle ran, the motor duty without a recorded row.
TEST(Acceptance, WhatWasNotMeasuredIsNotJudged) {
  RunStatistics s;
  s.gait_cycles = 10;
  s.motor_duty_recorded = true;
  const AcceptanceVerdict dds = evaluate_acceptance(AcceptanceLimits{}, s, {.planned_gait_cycles = 10, .real_time = true});
  EXPECT_EQ(check(dds, "telemetry_loss").state, CheckState::passed);
  EXPECT_EQ(check(dds, "overruns").state, CheckState::passed);
  EXPECT_EQ(dds.not_judged(), 0u);
  EXPECT_TRUE(dds.passed);

  const AcceptanceVerdict no_dds =
      evaluate_acceptance(AcceptanceLimits{}, s, {.planned_gait_cycles = 10, .telemetry_published = false});
  EXPECT_EQ(check(no_dds, "telemetry_loss").state, CheckState::not_judged);
  EXPECT_EQ(check(no_dds, "overruns").state, CheckState::not_judged) << "lockstep";
  EXPECT_EQ(check(no_dds, "following_error_knee").state, CheckState::passed);
  EXPECT_EQ(check(no_dds, "motor_duty_knee").state, CheckState::passed);
  EXPECT_EQ(no_dds.not_judged(), 2u);
  EXPECT_TRUE(no_dds.passed);

  RunStatistics stopped_before_gait;
  const AcceptanceVerdict stopped =
      evaluate_acceptance(AcceptanceLimits{}, stopped_before_gait, {.planned_gait_cycles = 10, .safe_stopped = true});
  for (const char* name : {"following_error_knee", "following_error_ankle_pf", "following_error_ankle_ie",
                           "motor_duty_knee", "motor_duty_ankle_pf", "motor_duty_ankle_ie"}) {
    EXPECT_EQ(check(stopped, name).state, CheckState::not_judged) << name;
    EXPECT_EQ(check(stopped, name).measured, 0.0) << name;
  }
  EXPECT_EQ(check(stopped, "completed").state, CheckState::failed);
  EXPECT_FALSE(stopped.passed);
}

// An unreadable recording: recording_judged fails the run (a fact of it), the motor duty it could not
// compute is not judged instead of a failed 0.
TEST(Acceptance, AnUnreadableRecordingFailsRecordingJudgedAndLeavesTheMotorDutyNotJudged) {
  RunStatistics s;
  s.gait_cycles = 1;
  s.motor_duty_recorded = true;
  s.recording_unjudged = true;
  const AcceptanceVerdict v = evaluate_acceptance(AcceptanceLimits{}, s, {.planned_gait_cycles = 1, .real_time = true});
  EXPECT_EQ(check(v, "recording_judged").state, CheckState::failed);
  EXPECT_EQ(check(v, "motor_duty_knee").state, CheckState::not_judged);
  EXPECT_FALSE(v.passed);
}

TEST(Acceptance, AVerdictWithNothingJudgedIsNoPass) {
  EXPECT_FALSE(verdict_passed({}));
  EXPECT_FALSE(verdict_passed({{"telemetry_loss", 0.0, 0.0, "count", CheckState::not_judged}}));
  EXPECT_TRUE(verdict_passed({{"telemetry_loss", 0.0, 0.0, "count", CheckState::not_judged},
                              {"faults", 0.0, 0.0, "count", CheckState::passed}}));
}

// A drive whose profile has no temperature or current object (drive_profile.h): "not measured", no
// check at all, which is neither the failure of a drive that did not answer nor a pass.
TEST(Acceptance, AQuantityTheDriveCannotReportIsNotMeasured) {
  RunStatistics s;
  s.gait_cycles = 1;
  const RunFacts facts{.planned_gait_cycles = 1};
  const auto named = [](const AcceptanceVerdict& v, const std::string& name) {
    return std::any_of(v.checks.begin(), v.checks.end(), [&](const AcceptanceCheck& c) { return c.name == name; });
  };
  s.drive_temperature_recorded = true;
  s.max_drive_temperature_C = {31.5, std::nullopt, 26.0};
  s.temperature_measured = {true, false, true};
  AcceptanceLimits limits;
  limits.current_max_A = std::array<double, 3>{10.0, 10.0, 10.0};
  s.current_measured = {false, true, true};
  const AcceptanceVerdict v = evaluate_acceptance(limits, s, facts);
  EXPECT_FALSE(named(v, "drive_temperature_ankle_pf"));
  EXPECT_TRUE(named(v, "drive_temperature_knee"));
  EXPECT_FALSE(named(v, "current_knee"));
  EXPECT_TRUE(named(v, "current_ankle_pf"));
}

TEST(Acceptance, ASafeStopFailsTheRun) {
  RunStatistics s;
  s.add_tracking(JointVector::Zero(), JointVector::Zero());
  const AcceptanceVerdict v = evaluate_acceptance(AcceptanceLimits{}, s, {.planned_gait_cycles = 1, .safe_stopped = true});
  EXPECT_FALSE(v.passed);
  EXPECT_FALSE(check(v, "completed").passed());
}

TEST(Acceptance, AModelCheckThatComparedTooFewRowsFailsInsteadOfVanishing) {
  // A run with gait rows whose model check compared (next to) none has no residual checks to fail:
  // the coverage check says so.
  RunStatistics s;
  s.gait_cycles = 100;
  const AcceptanceVerdict none = evaluate_acceptance(AcceptanceLimits{}, s, {.planned_gait_cycles = 100});
  EXPECT_TRUE(std::none_of(none.checks.begin(), none.checks.end(),
                           [](const AcceptanceCheck& c) { return c.name == "model_check_coverage"; }))
      << "no gait rows in the recording: nothing to cover";
  s.model_check_coverage = 0.0;
  const AcceptanceVerdict nothing_compared = evaluate_acceptance(AcceptanceLimits{}, s, {.planned_gait_cycles = 100});
  EXPECT_FALSE(nothing_compared.passed);
  EXPECT_FALSE(check(nothing_compared, "model_check_coverage").passed());
  EXPECT_EQ(check(nothing_compared, "model_check_coverage").limit, 0.1);
  s.model_check_coverage = 0.45;
  s.model_checked = true;
  const AcceptanceVerdict covered = evaluate_acceptance(AcceptanceLimits{}, s, {.planned_gait_cycles = 100});
  EXPECT_TRUE(check(covered, "model_check_coverage").passed());
  EXPECT_TRUE(covered.passed);
  // A safe stop: `completed` fails the run, the coverage of its short gait is not judged.
  s.model_check_coverage = 0.01;
  const AcceptanceVerdict stopped = evaluate_acceptance(AcceptanceLimits{}, s, {.planned_gait_cycles = 100, .safe_stopped = true});
  EXPECT_FALSE(stopped.passed);
  EXPECT_TRUE(std::none_of(stopped.checks.begin(), stopped.checks.end(),
                           [](const AcceptanceCheck& c) { return c.name == "model_check_coverage"; }));
}

}  // namespace
