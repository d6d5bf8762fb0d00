// "Not judged", end to end on the built binary (the embedded emulator in lockstep): a check that
// measured nothing is neither "ok" nor "FAILED" in any output of a run — the terminal, summary.json,
// report.md, report.html — and `legbench check` judges the run folder the same way, also one written
// by a daemon from before the state (its summary.json has only `passed`). The cases: telemetry loss
// without a DDS writer (--no-dds), and the drive temperatures of a run stopped before the drives
// answered their first temperature read (was: "0 degC FAILED").

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace legbench {
namespace {

namespace fs = std::filesystem;
using test::CliRun;
using test::run_legbench;
using test::shell_quote;

constexpr const char* kRun = "run scenarios/acceptance_gait.yaml --lockstep --cycles 1 --no-dds";

const nlohmann::json* check_named(const nlohmann::json& summary, const std::string& name) {
  for (const auto& c : summary["verdict"]["checks"]) {
    if (c["name"] == name) return &c;
  }
  return nullptr;
}

// The line of `text` that starts (after blanks) with `name` and a blank.
std::string line_of(const std::string& text, const std::string& name) {
  std::size_t at = 0;
  while ((at = text.find(name + " ", at)) != std::string::npos) {
    const std::size_t begin = text.rfind('\n', at) == std::string::npos ? 0 : text.rfind('\n', at) + 1;
    if (text.find_first_not_of(' ', begin) == at) return text.substr(begin, text.find('\n', at) - begin);
    at += name.size();
  }
  return "";
}

void expect_not_judged_in_summary(const nlohmann::json& summary, const std::string& name) {
  const nlohmann::json* c = check_named(summary, name);
  ASSERT_NE(c, nullptr) << name << " in " << summary["verdict"].dump(2);
  EXPECT_EQ((*c)["state"], "not_judged") << name;
  EXPECT_EQ((*c)["passed"], false) << name << ": a reader of `passed` alone must not take it for a pass";
  EXPECT_TRUE((*c)["measured"].is_null()) << name << ": nothing measured, no number";
}

void expect_not_judged_in_reports(const fs::path& folder, const std::string& name) {
  const std::string md = test::read_file(folder / "report.md");
  EXPECT_NE(md.find("| " + name + " | — | "), std::string::npos) << md;
  const std::size_t row = md.find("| " + name + " |");
  EXPECT_NE(md.substr(row, md.find('\n', row) - row).find("*not judged*"), std::string::npos) << md;
  const std::string html = test::read_file(folder / "report.html");
  EXPECT_NE(html.find("<tr class=\"not-judged\"><td>" + name + "</td><td class=\"n\">–</td>"), std::string::npos)
      << html.substr(html.find("<table id=\"checks\""), 4000);
  const std::size_t html_row = html.find("<td>" + name + "</td>");
  ASSERT_NE(html_row, std::string::npos);
  EXPECT_NE(html.substr(html_row, html.find("</tr>", html_row) - html_row).find("not judged"), std::string::npos);
}

TEST(NotJudged, ARunWithoutDdsHasItsTelemetryLossNotJudgedInEveryOutput) {
  const test::TestDirectory dir("notjudged-nodds");
  const fs::path out = dir.dir() / "out";
  const CliRun run = run_legbench(std::string(kRun) + " --out " + shell_quote(out.string()), dir.dir());
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  // Lockstep also leaves the overruns not judged (virtual time has no deadline): two of them.
  EXPECT_NE(run.out.find(": PASS (2 checks not judged)\n"), std::string::npos) << run.out;
  const std::string terminal = line_of(run.out, "telemetry_loss");
  EXPECT_NE(terminal.find("not judged"), std::string::npos) << run.out;
  EXPECT_EQ(terminal.find(" ok"), std::string::npos) << terminal;

  const fs::path folder = test::only_folder(out);
  const nlohmann::json summary = nlohmann::json::parse(test::read_file(folder / "summary.json"));
  EXPECT_EQ(summary["verdict"]["passed"], true);
  EXPECT_EQ(summary["verdict"]["not_judged"], 2);
  EXPECT_EQ(summary["telemetry"]["published"], false);
  expect_not_judged_in_summary(summary, "telemetry_loss");
  expect_not_judged_in_summary(summary, "overruns");
  EXPECT_EQ((*check_named(summary, "faults"))["state"], "passed");
  expect_not_judged_in_reports(folder, "telemetry_loss");
  EXPECT_EQ(test::read_file(folder / "report.md").rfind("# Run ", 0), 0u);
  EXPECT_NE(test::read_file(folder / "report.md").find(": PASS (2 checks not judged)\n"), std::string::npos);
  EXPECT_NE(test::read_file(folder / "report.html").find("class=\"verdict pass\">PASS (2 checks not judged)</span>"),
            std::string::npos);

  const CliRun check = run_legbench("check " + shell_quote(folder.string()), dir.dir());
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  EXPECT_NE(check.out.find(": PASS (2 checks not judged)\n"), std::string::npos) << check.out;
  EXPECT_NE(line_of(check.out, "telemetry_loss").find("not judged"), std::string::npos) << check.out;
  EXPECT_NE(check.out.find("agrees with the daemon"), std::string::npos) << check.out;
}

// A knee over-current 50 ms into the run stops it before the gait: the drives are read in turn (one
// SDO read on the bus at a time, temperature_poll.h), so the ankles never answered a temperature read.
TEST(NotJudged, TheTemperatureOfADriveNeverReadIsNotJudgedNotZeroDegreesFailed) {
  const test::TestDirectory dir("notjudged-temperature");
  const fs::path out = dir.dir() / "out";
  const CliRun run = run_legbench(std::string(kRun) + " --fault knee:over-current@0.05 --out " + shell_quote(out.string()),
                                  dir.dir());
  ASSERT_EQ(run.exit_code, 3) << run.out << run.err;  // the safe stop
  const std::string terminal = line_of(run.out, "drive_temperature_ankle_ie");
  EXPECT_NE(terminal.find("not judged"), std::string::npos) << run.out;
  EXPECT_EQ(terminal.find("FAILED"), std::string::npos) << terminal;
  EXPECT_EQ(terminal.find(" 0 degC"), std::string::npos) << terminal;

  const fs::path folder = test::only_folder(out);
  const nlohmann::json summary = nlohmann::json::parse(test::read_file(folder / "summary.json"));
  EXPECT_EQ(summary["verdict"]["passed"], false) << "the safe stop fails it (completed), not the temperatures";
  EXPECT_EQ((*check_named(summary, "completed"))["state"], "failed");
  for (const char* joint : {"ankle_pf", "ankle_ie"}) expect_not_judged_in_summary(summary, std::string("drive_temperature_") + joint);
  const nlohmann::json* knee = check_named(summary, "drive_temperature_knee");
  ASSERT_NE(knee, nullptr);
  EXPECT_EQ((*knee)["state"], "passed") << "read once before the stop: judged";
  expect_not_judged_in_reports(folder, "drive_temperature_ankle_ie");
  EXPECT_NE(test::read_file(folder / "report.md").find(": FAIL ("), std::string::npos);

  const CliRun check = run_legbench("check " + shell_quote(folder.string()), dir.dir());
  EXPECT_EQ(check.exit_code, 1) << check.out << check.err;
  EXPECT_NE(line_of(check.out, "drive_temperature_ankle_ie").find("not judged"), std::string::npos) << check.out;
  EXPECT_NE(check.out.find("agrees with the daemon"), std::string::npos) << check.out;
}

// A run folder from a daemon before the not-judged state: its summary.json has `passed` only, no
// telemetry.published, and it judged the telemetry loss of a --no-dds run as passed at 0 and a
// temperature never read as failed at 0 (which failed its verdict). `legbench check` judges them not
// judged, and says the daemon's states in notes instead of disagreeing (exit 1: the daemon's own
// verdict is not this check's to take back, but the run as judged now passes).
TEST(NotJudged, CheckAgreesWithAnOlderDaemonThatJudgedWhatItNeverMeasured) {
  const test::TestDirectory dir("notjudged-old");
  const fs::path out = dir.dir() / "out";
  const CliRun run = run_legbench(std::string(kRun) + " --quiet --out " + shell_quote(out.string()), dir.dir());
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const fs::path folder = test::only_folder(out);
  nlohmann::json summary = nlohmann::json::parse(test::read_file(folder / "summary.json"));
  summary["verdict"].erase("not_judged");
  summary["telemetry"].erase("published");
  for (nlohmann::json& c : summary["verdict"]["checks"]) {
    const bool was_not_judged = c["state"] == "not_judged";
    c.erase("state");
    if (was_not_judged) {
      c["measured"] = 0.0;
      c["passed"] = true;  // what the older daemon said of 0 overruns and 0 telemetry lost
    }
  }
  std::ofstream(folder / "summary.json") << summary.dump(2);

  const CliRun check = run_legbench("check " + shell_quote(folder.string()), dir.dir());
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  EXPECT_NE(check.out.find("agrees with the daemon"), std::string::npos) << check.out;
  EXPECT_NE(check.out.find("note: telemetry_loss: not judged here (nothing measured); the recording's daemon predates "
                           "the not-judged state and said ok"),
            std::string::npos)
      << check.out;

  // The same daemon failing a temperature it never read: its verdict FAIL, this check's PASS, a note.
  for (nlohmann::json& c : summary["verdict"]["checks"]) {
    if (c["name"] == "drive_temperature_ankle_ie") {
      c["measured"] = 0.0;
      c["passed"] = false;
    }
  }
  summary["verdict"]["passed"] = false;
  std::ofstream(folder / "summary.json") << summary.dump(2);
  // ... and the recording as that daemon saw it: the drive never answered.
  const CliRun blank = test::run_command(
      "cd " + shell_quote(folder.string()) +
          " && awk -F, -v OFS=, 'NR==1{for(i=1;i<=NF;i++) if($i==\"ankle_ie_temperature_C\") c=i; print; next} {$c=\"nan\"; print}'"
          " samples.csv > s && mv s samples.csv",
      dir.dir());
  ASSERT_EQ(blank.exit_code, 0) << blank.err;
  const CliRun again = run_legbench("check " + shell_quote(folder.string()), dir.dir());
  EXPECT_EQ(again.exit_code, 0) << again.out << again.err;
  EXPECT_NE(again.out.find("agrees with the daemon"), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("note: drive_temperature_ankle_ie: not judged here"), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("note: verdict: PASS (3 checks not judged) here, FAIL by the daemon"), std::string::npos)
      << again.out;
}

// A daemon of today that says a check is not judged where this check judges it is a real difference.
TEST(NotJudged, CheckDisagreesWhenTheDaemonLeftUnjudgedWhatTheRecordingJudges) {
  const test::TestDirectory dir("notjudged-differs");
  const fs::path out = dir.dir() / "out";
  const CliRun run = run_legbench(std::string(kRun) + " --quiet --out " + shell_quote(out.string()), dir.dir());
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const fs::path folder = test::only_folder(out);
  nlohmann::json summary = nlohmann::json::parse(test::read_file(folder / "summary.json"));
  for (nlohmann::json& c : summary["verdict"]["checks"]) {
    if (c["name"] == "faults") {
      c["state"] = "not_judged";
      c["measured"] = nullptr;
      c["passed"] = false;
    }
  }
  std::ofstream(folder / "summary.json") << summary.dump(2);
  const CliRun check = run_legbench("check " + shell_quote(folder.string()), dir.dir());
  EXPECT_EQ(check.exit_code, 4) << check.out << check.err;
  EXPECT_NE(check.out.find("faults: ok here, not judged by the daemon"), std::string::npos) << check.out;
}

}  // namespace
}  // namespace legbench
