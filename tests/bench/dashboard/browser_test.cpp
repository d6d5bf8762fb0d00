// The dashboard's page in a real headless Chromium (issue 5, section 4): `legbench dashboard` and
// `legbench run --lockstep` as a user starts them, the page driven and read over the DevTools
// protocol (tests/support/headless_chromium.h). What is asserted is what the page shows (the DOM,
// window.legbench) once it has had the time to show it: every wait has a timeout and nothing is
// timed. Each test has a DDS domain of its own (61..64), so that the others running at the same time
// under ctest -j do not show up on its page, and keeps its screenshots, the page's log and the
// programs' output in <build>/browser-tests/<test>/ (printed).

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <future>
#include <memory>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include <legbench/bench/commands/child_process.h>
#include "tests/bench/dashboard/dashboard_page.h"
#include "tests/support/headless_chromium.h"
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace legbench::test {
namespace {

namespace fs = std::filesystem;
using commands::ChildProcess;
using nlohmann::json;
using namespace std::chrono_literals;

constexpr auto kPageTimeout = 60s;      // for the page to show something it has been sent
constexpr auto kStartTimeout = 60s;     // for the dashboard and Chromium to be up
constexpr int kRunTimeoutS = 240;       // a lockstep run's bound (timeout(1)), under ctest's 300 s
constexpr int kWidth = 1400, kHeight = 1300;  // the screenshot of README.md and docs/dashboard.md

// The phases of a run in order (bench/run/run_phase.h), then the page's own 'done' for the verdict.
const std::vector<std::string> kPhaseOrder = {"connect", "configure", "home",    "enable", "ramp",    "load",
                                              "gait",    "rest",      "disable", "report", "done"};

// The build directory: the CLI is <build>/bin/legbench.
fs::path build_dir() { return fs::path(LEGBENCH_CLI).parent_path().parent_path(); }

std::string tail_of(const fs::path& file, std::size_t lines) {
  const std::string text = read_file(file);
  std::size_t at = text.size();
  for (std::size_t n = 0; n <= lines && at != std::string::npos && at > 0; ++n) at = text.rfind('\n', at - 1);
  return at == std::string::npos || at == 0 ? text : text.substr(at + 1);
}

// What the page shows, for failure messages: its state, the DOM the tests read, and its text.
constexpr const char* kPageState = R"JS((() => {
  const s = window.legbench;
  const text = (selector) => { const e = document.querySelector(selector); return e ? e.textContent : null; };
  return JSON.stringify({
    url: location.href,
    legbench: s ? {
      connected: s.connected, messages: s.messages, drops: s.drops, daemons: s.daemons, mode: s.mode,
      shown: s.shown, past: s.past ? s.past.folder : null, phasesSeen: s.phasesSeen, pointsDrawn: s.pointsDrawn,
      runs: [...s.runs.values()].map((r) => ({ id: r.id, state: r.state, phase: r.status ? r.status.phase : null,
        events: r.events.length, passed: r.acceptance ? r.acceptance.passed : null,
        points: { joints: r.points.joints.length, contact: r.points.contact.length } })),
    } : 'window.legbench is not defined',
    canvases: Object.fromEntries([...document.querySelectorAll('canvas')].map((c) => [c.id, c.dataset.points || null])),
    runId: text('#run-id'), runState: text('#run-state'), phase: text('#phase'), cycle: text('#cycle'),
    verdict: text('#verdict'), checks: document.querySelectorAll('#checks tbody tr').length,
    events: [...document.querySelectorAll('#events li')].slice(-5).map((li) => li.className + ': ' + li.textContent),
    eventCount: document.querySelectorAll('#events li').length,
    liveRuns: [...document.querySelectorAll('#live-runs li')].map((li) => li.textContent),
    pastRuns: [...document.querySelectorAll('#past-runs li')].map((li) => li.textContent),
    files: [...document.querySelectorAll('#files a')].map((a) => a.textContent),
    body: document.body ? document.body.innerText.slice(0, 2000) : null,
  }, null, 1);
})())JS";

// Every chart has drawn points (data-points, set when Chart.js has drawn them).
constexpr const char* kAllChartsHavePoints =
    "(() => { const c = [...document.querySelectorAll('.charts canvas')];"
    " return c.length === 8 && c.every((e) => Number(e.dataset.points) > 0); })()";

std::string js_string(const std::string& text) { return json(text).dump(); }

// `verdict` ("PASS", "FAIL") as every output shows it for the run of `summary`: with the count of its
// checks not judged, "PASS (1 check not judged)" (bench/report/verdict_text.h; a lockstep run has its
// overruns not judged).
std::string shown_verdict(const json& summary, const std::string& verdict) {
  const std::size_t n = summary.value("verdict", json::object()).value("not_judged", std::size_t{0});
  return n == 0 ? verdict : verdict + " (" + std::to_string(n) + (n == 1 ? " check" : " checks") + " not judged)";
}

// The verdict the past runs list shows for `folder` ("PASS", "STOP drive_fault", ...), null while
// the folder is not listed.
std::string listed_verdict(const std::string& folder) {
  return "(() => { const v = document.querySelector('#past-runs a[data-folder=' + JSON.stringify(" + js_string(folder) +
         ") + '] span'); return v ? v.textContent + ' ' + v.className : null; })()";
}

// "rgb(198, 40, 40)" (or rgba) -> {198, 40, 40}; nullopt for anything else.
std::optional<std::array<int, 3>> rgb_of(const std::string& css) {
  static const std::regex pattern(R"(rgba?\((\d+),\s*(\d+),\s*(\d+))");
  std::smatch match;
  if (!std::regex_search(css, match, pattern)) return std::nullopt;
  return std::array<int, 3>{std::stoi(match[1]), std::stoi(match[2]), std::stoi(match[3])};
}

::testing::AssertionResult is_red(const std::string& css) {
  const auto rgb = rgb_of(css);
  if (rgb && (*rgb)[0] >= 150 && (*rgb)[1] <= 100 && (*rgb)[2] <= 100) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "the colour " << css << " is not red";
}

// A finished `legbench run`: its exit, its output and its run folder.
struct FinishedRun {
  CliRun cli;
  fs::path folder;   // empty when it made none
  json summary;      // summary.json, null when there is none
  std::string run_id() const { return summary.is_object() ? summary.value("run_id", "") : ""; }
  std::string describe() const {
    return "exit " + std::to_string(cli.exit_code) + " (124: timed out), folder " + folder.string() + "\nstderr:\n" +
           cli.err.substr(cli.err.size() > 3000 ? cli.err.size() - 3000 : 0);
  }
};

class Browser : public ::testing::Test {
 protected:
  void SetUp() override {
    chromium_ = commands::find_on_path("chromium");
    if (chromium_.empty()) chromium_ = commands::find_on_path("chromium-browser");
    if (chromium_.empty()) GTEST_SKIP() << "no chromium on PATH: the browser tests need it (./legbench test installs it)";
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    out_ = build_dir() / "browser-tests" / info->name();
    fs::remove_all(out_);
    fs::create_directories(out_);
    runs_ = dir_.dir() / "runs";
    fs::create_directories(runs_);
    std::printf("[ browser  ] output of this test: %s\n", out_.c_str());
  }

  void TearDown() override {
    if (HasFailure()) print_what_the_page_showed();
    // Chromium closed by itself ends its helper processes; the ChildProcess's SIGTERM is the fallback.
    if (view_ && view_->is_open()) view_->page().close_browser();
  }

  void print_what_the_page_showed() {
    std::string page = "(no page)";
    if (view_ && view_->is_open()) {
      try {
        page = state();
        view_->page().save_screenshot(out_ / "failure.png");
        std::printf("[ browser  ] the page when it failed: %s\n", (out_ / "failure.png").c_str());
      } catch (const std::exception& error) {
        page += std::string(" (") + error.what() + ")";
      }
    }
    std::printf("[ browser  ] what the page showed at the end:\n%s\nits log:\n%s"
                "the dashboard's stderr (last lines):\n%sChromium's stderr (last lines):\n%s\n",
                page.c_str(), view_ && view_->is_open() ? view_->page().log_text().c_str() : "  (no page)\n",
                tail_of(out_ / "dashboard.err", 30).c_str(), tail_of(out_ / "chromium.err", 15).c_str());
    std::fflush(stdout);
  }

  // `legbench dashboard` on `domain`, any free port, past runs from runs_.
  void start_dashboard(int domain) {
    domain_ = domain;
    const fs::path port_file = dir_.dir() / "dashboard.port";
    dashboard_ = std::make_unique<ChildProcess>(
        std::vector<std::string>{LEGBENCH_CLI, "dashboard", "--domain", std::to_string(domain), "--port", "0",
                                 "--port-file", port_file.string(), "--runs", runs_.string()},
        out_ / "dashboard.out", out_ / "dashboard.err");
    const auto deadline = std::chrono::steady_clock::now() + kStartTimeout;
    std::string port;
    while ((port = read_file(port_file)).empty()) {
      ASSERT_LT(std::chrono::steady_clock::now(), deadline)
          << "legbench dashboard wrote no " << port_file << "; its stderr:\n" << read_file(out_ / "dashboard.err");
      std::this_thread::sleep_for(50ms);
    }
    url_ = "http://127.0.0.1:" + std::to_string(std::stoi(port)) + "/";
  }

  // Headless Chromium, attached over DevTools, on `url`.
  void open_page(const std::string& url) {
    view_ = std::make_unique<DashboardPage>(chromium_, out_, kPageState, Viewport{kWidth, kHeight});
    ASSERT_NO_FATAL_FAILURE(view_->open(url, dir_.dir() / "chromium-profile", kStartTimeout));
  }

  // The page connected to the dashboard's feed.
  void open_live_page() {
    ASSERT_NO_FATAL_FAILURE(open_page(url_));
    ASSERT_TRUE(eventually("window.legbench && window.legbench.connected === true"));
  }

  std::string state() const {
    try {
      return view_->page().evaluate(kPageState).get<std::string>();
    } catch (const std::exception& error) {
      return std::string("(the page's state cannot be read: ") + error.what() + ")";
    }
  }

  ::testing::AssertionResult eventually(const std::string& expression, std::chrono::milliseconds timeout = kPageTimeout) {
    return view_->eventually(expression, timeout);
  }

  json evaluate(const std::string& expression) { return view_->evaluate(expression); }

  fs::path screenshot(const std::string& name) { return view_->screenshot(name); }

  std::set<std::string> run_folders() const {
    std::set<std::string> folders;
    for (const auto& entry : fs::directory_iterator(runs_)) {
      if (entry.is_directory()) folders.insert(entry.path().filename().string());
    }
    return folders;
  }

  // `legbench run scenarios/acceptance_gait.yaml --lockstep --quiet` on the test's domain into runs_,
  // with `extra` options; bounded by timeout(1); its output in out_/<name>/. Blocking; nothing here
  // touches gtest, so it may run on another thread (start_run).
  FinishedRun lockstep_run(const std::string& extra, const std::string& name) const {
    const fs::path capture = out_ / name;
    fs::create_directories(capture);
    const std::set<std::string> before = run_folders();
    FinishedRun run;
    run.cli = run_command("cd " + shell_quote(LEGBENCH_SOURCE_DIR) + " && timeout -k 10 " + std::to_string(kRunTimeoutS) +
                              " " + shell_quote(LEGBENCH_CLI) + " run scenarios/acceptance_gait.yaml --lockstep --quiet --out " +
                              shell_quote(runs_.string()) + " --domain " + std::to_string(domain_) + " " + extra,
                          capture);
    for (const std::string& folder : run_folders()) {
      if (!before.contains(folder)) run.folder = runs_ / folder;
    }
    if (!run.folder.empty()) run.summary = json::parse(read_file(run.folder / "summary.json"), nullptr, false);
    if (run.summary.is_discarded()) run.summary = nullptr;
    return run;
  }

  std::future<FinishedRun> start_run(const std::string& extra, const std::string& name) const {
    return std::async(std::launch::async, [this, extra, name] { return lockstep_run(extra, name); });
  }

  // The page shows `run` (the one on the page is the one the test made, not another's) to its
  // verdict, with the phases it went through in order, 'gait' among them.
  void expect_shown_to_its_verdict(const FinishedRun& run) {
    ASSERT_FALSE(run.run_id().empty()) << "no run id in " << run.folder / "summary.json" << "; " << run.describe();
    ASSERT_TRUE(eventually("window.legbench.shown === " + js_string(run.run_id()) +
                           " && window.legbench.phasesSeen.includes('done')"));
    const auto phases = evaluate("window.legbench.phasesSeen").get<std::vector<std::string>>();
    std::string seen;
    for (const std::string& p : phases) seen += p + " ";
    std::ptrdiff_t previous = -1;
    for (const std::string& phase : phases) {
      const auto at = std::find(kPhaseOrder.begin(), kPhaseOrder.end(), phase) - kPhaseOrder.begin();
      EXPECT_LT(at, static_cast<std::ptrdiff_t>(kPhaseOrder.size())) << "unknown phase " << phase << " in " << seen;
      EXPECT_GT(at, previous) << "the phases are out of order: " << seen;
      previous = at;
    }
    EXPECT_GE(phases.size(), 3u) << "the page saw too few phases: " << seen;
    EXPECT_EQ(phases.back(), "done") << seen;
    std::printf("[ browser  ] phases the page showed: %s\n", seen.c_str());
  }

  // The verdict box says `verdict` and the checks table has a row per check of the summary.
  void expect_verdict(const FinishedRun& run, const std::string& verdict) {
    const std::string css_class = verdict == "PASS" ? "pass" : "fail";
    ASSERT_TRUE(eventually("document.querySelector('#verdict').textContent === " + js_string(shown_verdict(run.summary, verdict)) +
                           " && document.querySelector('#verdict').className === '" + css_class + "'"));
    const std::size_t checks = run.summary.value("verdict", json::object()).value("checks", json::array()).size();
    ASSERT_GT(checks, 0u) << "no checks in the summary: " << run.summary.dump().substr(0, 2000);
    EXPECT_TRUE(eventually("document.querySelectorAll('#checks tbody tr').length === " + std::to_string(checks)));
    // A check not judged is its own row style, with no number measured and "not judged" for its mark.
    const std::size_t not_judged = run.summary.value("verdict", json::object()).value("not_judged", std::size_t{0});
    EXPECT_TRUE(eventually("[...document.querySelectorAll('#checks tbody tr.not-judged')].filter((tr) => "
                           "tr.cells[1].textContent === '–' && tr.cells[3].textContent === 'not judged').length === " +
                           std::to_string(not_judged)));
    // Measured and limit with their unit (the AcceptanceCheck's `unit` on DDS): the following errors in deg.
    EXPECT_TRUE(eventually("[...document.querySelectorAll('#checks tbody td')].some((td) => td.textContent.endsWith(' deg'))"));
  }

  TestDirectory dir_{"legbench_browser_"};
  fs::path chromium_;
  fs::path out_;   // kept after the test: screenshots, logs
  fs::path runs_;
  int domain_ = 0;
  std::string url_;
  std::unique_ptr<ChildProcess> dashboard_;
  std::unique_ptr<DashboardPage> view_;  // before the processes in destruction
};

TEST_F(Browser, TheLivePageFollowsALockstepRun) {
  // Given the dashboard and a page connected to it, with no run on the domain yet
  ASSERT_NO_FATAL_FAILURE(start_dashboard(61));
  ASSERT_NO_FATAL_FAILURE(open_live_page());
  ASSERT_EQ(evaluate("window.legbench.runs.size"), 0) << "a run on the domain before the test's: " << state();

  // When a lockstep run starts after the page was opened, and ends
  std::future<FinishedRun> running = start_run("", "run");
  // (while it walks, a screenshot: not asserted, how much of a 6 s run a page sees is timing)
  while (running.wait_for(0s) != std::future_status::ready) {
    if (view_->page().wait_for("document.querySelector('#phase').textContent === 'gait' && "
                        "Number(document.querySelector('#chart-contact').dataset.points) > 100",
                        500ms)
            .met) {
      screenshot("dashboard-during-the-run.png");
      break;
    }
  }
  const FinishedRun run = running.get();
  ASSERT_EQ(run.cli.exit_code, 0) << run.describe();

  // Then the page has followed it: phases in order up to the verdict, plots, events, PASS with its checks
  ASSERT_NO_FATAL_FAILURE(expect_shown_to_its_verdict(run));
  EXPECT_TRUE(eventually(kAllChartsHavePoints));
  EXPECT_TRUE(eventually("document.querySelectorAll('#events li.event').length > 0"));
  ASSERT_NO_FATAL_FAILURE(expect_verdict(run, "PASS"));
  EXPECT_TRUE(eventually("document.querySelectorAll('#checks tbody tr.failed').length === 0"));
  EXPECT_EQ(evaluate("document.querySelector('#run-state').textContent"), "ended: " + shown_verdict(run.summary, "PASS"));
  EXPECT_EQ(evaluate("document.querySelector('#run-id').textContent"), run.run_id());
  // (drops are not asserted: a page on a loaded machine may lag, and the server is right to drop then)
  std::printf("[ browser  ] plot/status messages the server dropped for the page: %s\n",
              evaluate("window.legbench.drops").dump().c_str());
  EXPECT_TRUE(view_->page().exceptions().empty()) << "the page threw:\n" << view_->page().log_text();

  // and, once the daemon has written the run's folder, lists it among the past runs
  EXPECT_TRUE(eventually(listed_verdict(run.folder.filename().string()) + " === " + js_string(shown_verdict(run.summary, "PASS") + " good")));

  const fs::path shot = screenshot("dashboard-live.png");
  fs::copy_file(shot, build_dir() / "dashboard-live.png", fs::copy_options::overwrite_existing);
  std::printf("[ browser  ] copied to %s\n", (build_dir() / "dashboard-live.png").c_str());
}

TEST_F(Browser, APastRunShowsItsPlotsAndFiles) {
  // Given a finished lockstep run in the dashboard's runs folder
  ASSERT_NO_FATAL_FAILURE(start_dashboard(62));
  const FinishedRun run = lockstep_run("", "run");
  ASSERT_EQ(run.cli.exit_code, 0) << run.describe();
  ASSERT_FALSE(run.folder.empty()) << run.describe();
  const std::string folder = run.folder.filename().string();

  // When the page is opened on it
  ASSERT_NO_FATAL_FAILURE(open_page(url_ + "#past=" + folder));

  // Then it is listed as passed, its plots, verdict, events and files are shown
  ASSERT_TRUE(eventually("window.legbench.mode === 'past' && window.legbench.past !== null && "
                         "window.legbench.past.folder === " + js_string(folder)));
  EXPECT_TRUE(eventually(listed_verdict(folder) + " === " + js_string(shown_verdict(run.summary, "PASS") + " good") +
                         " && document.querySelector('#past-runs a.selected')"
                         ".dataset.folder === " + js_string(folder)));
  EXPECT_TRUE(eventually(kAllChartsHavePoints));
  ASSERT_NO_FATAL_FAILURE(expect_verdict(run, "PASS"));
  EXPECT_EQ(evaluate("document.querySelector('#run-state').textContent"), "finished");
  EXPECT_EQ(evaluate("document.querySelector('#phase').textContent"), "done");
  EXPECT_EQ(evaluate("document.querySelector('#run-id').textContent"), run.run_id());

  std::size_t logged_events = 0;
  {
    std::istringstream events(read_file(run.folder / "events.log"));
    for (std::string line; std::getline(events, line);) logged_events += line.empty() ? 0 : 1;
  }
  ASSERT_GT(logged_events, 0u);
  EXPECT_EQ(evaluate("document.querySelectorAll('#events li.event').length"), logged_events);

  std::vector<std::string> on_disk;
  for (const auto& entry : fs::directory_iterator(run.folder)) {
    if (entry.is_regular_file()) on_disk.push_back(entry.path().filename().string());
  }
  std::sort(on_disk.begin(), on_disk.end());
  ASSERT_TRUE(eventually("document.querySelectorAll('#files a').length > 0 && !document.querySelector('#files').hidden"));
  const auto shown_files = evaluate("[...document.querySelectorAll('#files a')].map((a) => a.textContent)").get<std::vector<std::string>>();
  EXPECT_EQ(shown_files, on_disk);
  EXPECT_EQ(std::count(shown_files.begin(), shown_files.end(), "report.md"), 1) << "no report.md among the files shown";
  // The report's link gives the report.
  const json report = evaluate(
      "(async () => { const a = [...document.querySelectorAll('#files a')].find((a) => a.textContent === 'report.md');"
      " const r = await fetch(a.href); return { status: r.status, type: r.headers.get('content-type'), text: await r.text() }; })()");
  EXPECT_EQ(report.value("status", 0), 200) << report.dump().substr(0, 500);
  EXPECT_EQ(report.value("text", ""), read_file(run.folder / "report.md"));
  EXPECT_TRUE(view_->page().exceptions().empty()) << "the page threw:\n" << view_->page().log_text();

  screenshot("dashboard-past.png");

  // and its HTML report, opened from the dashboard as a run's file (sandboxed: no script, an origin
  // of its own), shows its figures and verdict
  const std::size_t figures = run.summary.value("figures", json::array()).size();
  ASSERT_GT(figures, 0u) << "the run drew no figures (gnuplot?)";
  view_->page().navigate(url_ + "runs/" + folder + "/report.html");
  EXPECT_TRUE(eventually("document.images.length === " + std::to_string(figures) +
                         " && [...document.images].every((i) => i.complete && i.naturalWidth > 0)"));
  EXPECT_EQ(evaluate("document.querySelector('#verdict').textContent"), shown_verdict(run.summary, "PASS"));
  EXPECT_EQ(evaluate("String(window.origin)"), "null") << "the report has the dashboard's origin";
}

TEST_F(Browser, AFaultIsShownInRed) {
  // Given a page connected to the dashboard
  ASSERT_NO_FATAL_FAILURE(start_dashboard(63));
  ASSERT_NO_FATAL_FAILURE(open_live_page());

  // When a run's knee drive faults (over-current) while walking: a safe stop
  const FinishedRun run = lockstep_run("--fault knee:over-current@1.0", "run");
  ASSERT_EQ(run.cli.exit_code, 3) << run.describe();
  ASSERT_TRUE(run.summary.is_object()) << run.describe();

  // Then the page shows a fault event in red, and the run's failure
  ASSERT_TRUE(eventually("window.legbench.shown === " + js_string(run.run_id()) +
                         " && document.querySelectorAll('#events li.event.fault').length > 0"));
  const auto fault_colour =
      evaluate("getComputedStyle(document.querySelector('#events li.event.fault')).color").get<std::string>();
  EXPECT_TRUE(is_red(fault_colour)) << "the fault event: "
                                    << evaluate("document.querySelector('#events li.event.fault').textContent").dump();
  ASSERT_NO_FATAL_FAILURE(expect_verdict(run, "FAIL"));
  EXPECT_TRUE(is_red(evaluate("getComputedStyle(document.querySelector('#verdict')).backgroundColor").get<std::string>()));
  // The run's state says so too, in red, not only the verdict below.
  EXPECT_TRUE(eventually("document.querySelector('#run-state').textContent === " +
                         js_string("ended: " + shown_verdict(run.summary, "FAIL"))));
  EXPECT_TRUE(is_red(evaluate("getComputedStyle(document.querySelector('#run-state')).color").get<std::string>()));
  ASSERT_TRUE(eventually("document.querySelectorAll('#checks tbody tr.failed').length > 0"));
  EXPECT_TRUE(
      is_red(evaluate("getComputedStyle(document.querySelector('#checks tbody tr.failed td')).color").get<std::string>()));
  EXPECT_TRUE(eventually("window.legbench.phasesSeen[window.legbench.phasesSeen.length - 1] === 'done'"));
  // and, once its folder is written, the past runs list has it as stopped, in red
  const json stop = run.summary.value("stop", json());
  ASSERT_TRUE(stop.is_object()) << "the summary has no safe stop: " << run.summary.dump().substr(0, 2000);
  EXPECT_TRUE(eventually(listed_verdict(run.folder.filename().string()) + " === 'STOP " + stop.value("reason", "?") +
                         " bad'"));
  EXPECT_TRUE(view_->page().exceptions().empty()) << "the page threw:\n" << view_->page().log_text();

  screenshot("dashboard-fault.png");
}

TEST_F(Browser, ThePageSurvivesADaemonThatStopsAndANewRun) {
  // Given a page that has followed a run to its end, and whose daemon has gone
  ASSERT_NO_FATAL_FAILURE(start_dashboard(64));
  ASSERT_NO_FATAL_FAILURE(open_live_page());
  const FinishedRun first = lockstep_run("--cycles 2", "first-run");
  ASSERT_EQ(first.cli.exit_code, 0) << first.describe();
  ASSERT_NO_FATAL_FAILURE(expect_shown_to_its_verdict(first));
  ASSERT_TRUE(eventually("window.legbench.daemons === 0"));
  evaluate("window.legbenchTestMarker = 'the first load'");

  // When another run starts
  const FinishedRun second = lockstep_run("--cycles 2", "second-run");
  ASSERT_EQ(second.cli.exit_code, 0) << second.describe();
  ASSERT_NE(second.run_id(), first.run_id());

  // Then the same page (not reloaded) shows the new run from its start, and lists both
  ASSERT_NO_FATAL_FAILURE(expect_shown_to_its_verdict(second));
  EXPECT_EQ(evaluate("window.legbenchTestMarker"), "the first load") << "the page was reloaded";
  EXPECT_TRUE(evaluate("window.legbench.connected").get<bool>());
  EXPECT_EQ(evaluate("document.querySelector('#run-id').textContent"), second.run_id());
  ASSERT_NO_FATAL_FAILURE(expect_verdict(second, "PASS"));
  EXPECT_TRUE(eventually(kAllChartsHavePoints));
  EXPECT_EQ(evaluate("window.legbench.runs.get(" + js_string(first.run_id()) + ").state"), "ended");
  EXPECT_TRUE(eventually("document.querySelectorAll('#live-runs li').length === 2"));
  EXPECT_TRUE(view_->page().exceptions().empty()) << "the page threw:\n" << view_->page().log_text();

  screenshot("dashboard-second-run.png");
}

}  // namespace
}  // namespace legbench::test

namespace legbench::test {
namespace {

// report.html alone, copied away from its run folder and opened with the network off, draws every
// figure of the run and shows the verdict and the checks: it is self-contained.
TEST_F(Browser, TextFromARunFolderIsShownAsTextNeverAsMarkup) {
  // Given a run folder that someone else wrote: markup and quotes in its scenario, bench, run id,
  // check names, units and events (issue 13)
  const std::string folder = "20260101T000000Z-markup";
  const std::string scenario = R"(<img src=x onerror="window.injected='scenario'">'quoted")";
  const std::string bench = "<svg onload=\"window.injected='bench'\"></svg>";
  const std::string event = "<script>window.injected='event'</script> & \"quoted\" <b>bold</b>";
  const json summary = {
      {"run_id", "<i>run</i>"}, {"bench", bench}, {"scenario", {{"name", scenario}}}, {"cycles", 1},
      {"verdict", {{"passed", false},
                   {"checks", {{{"name", "<u onmouseover=\"window.injected='check'\">check</u>"}, {"measured", 1.5},
                                {"limit", 1.0}, {"passed", false}, {"unit", "<sup>N</sup>"}}}}}}};
  fs::create_directories(runs_ / folder);
  std::ofstream(runs_ / folder / "summary.json") << summary.dump();
  std::ofstream(runs_ / folder / "events.log") << "0.500000 fault drive.knee: " << event << "\n";
  ASSERT_NO_FATAL_FAILURE(start_dashboard(65));

  // When the page opens it as a past run
  ASSERT_NO_FATAL_FAILURE(open_page(url_ + "#past=" + folder));
  ASSERT_TRUE(eventually("window.legbench.mode === 'past' && window.legbench.past !== null"));

  // Then every one of those strings is the text of its place, and none became an element or ran
  const auto text_of = [](const std::string& selector) {
    return "document.querySelector(" + js_string(selector) + ").textContent";
  };
  EXPECT_TRUE(eventually(text_of("#scenario") + " === " + js_string(scenario)));
  EXPECT_TRUE(eventually(text_of("#bench") + " === " + js_string(bench)));
  EXPECT_TRUE(eventually(text_of("#run-id") + " === " + js_string("<i>run</i>")));
  EXPECT_TRUE(eventually(text_of("#events li") + ".includes(" + js_string("drive.knee: " + event) + ")"));
  EXPECT_TRUE(eventually(text_of("#checks tbody td") + ".startsWith('<u ')"));
  EXPECT_TRUE(eventually(text_of("#checks tbody tr") + ".includes('<sup>N</sup>')"));
  const json elements = evaluate(
      "[...document.querySelectorAll('#run-id *, #bench *, #scenario *, #events li *, #checks td *, img, script:not([src])')]"
      ".map((e) => e.outerHTML)");
  EXPECT_TRUE(elements.empty()) << "elements made of the run's text: " << elements.dump();
  EXPECT_TRUE(evaluate("window.injected === undefined").get<bool>()) << evaluate("String(window.injected)").dump();
  EXPECT_TRUE(view_->page().exceptions().empty()) << "the page threw:\n" << view_->page().log_text();
}

TEST_F(Browser, TheHtmlReportOpensOfflineAndShowsItsFigures) {
  const FinishedRun run = lockstep_run("--cycles 1", "run");
  ASSERT_EQ(run.cli.exit_code, 0) << run.describe();
  ASSERT_TRUE(fs::exists(run.folder / "report.html")) << run.describe();
  const std::string html = read_file(run.folder / "report.html");
  EXPECT_EQ(html.find("src=\"http"), std::string::npos) << "the report loads something from the network";
  const fs::path alone = dir_.dir() / "alone";
  fs::create_directories(alone);
  fs::copy_file(run.folder / "report.html", alone / "report.html");

  ASSERT_NO_FATAL_FAILURE(open_page("about:blank"));
  view_->page().command("Network.enable");
  view_->page().command("Network.emulateNetworkConditions",
                 {{"offline", true}, {"latency", 0}, {"downloadThroughput", -1}, {"uploadThroughput", -1}});
  view_->page().navigate("file://" + alone.string() + "/report.html");

  const std::size_t figures = run.summary.value("figures", json::array()).size();
  ASSERT_GT(figures, 0u) << "the run drew no figures (gnuplot?)";
  EXPECT_TRUE(eventually("document.images.length === " + std::to_string(figures) +
                         " && [...document.images].every((i) => i.complete && i.naturalWidth > 0)"));
  EXPECT_EQ(evaluate("document.querySelector('#verdict').textContent"), shown_verdict(run.summary, "PASS"));
  std::size_t passed = 0, not_judged = 0;
  for (const json& c : run.summary.value("verdict", json::object()).value("checks", json::array())) {
    passed += c.value("state", "") == "passed" ? 1 : 0;
    not_judged += c.value("state", "") == "not_judged" ? 1 : 0;
  }
  EXPECT_GT(passed, 0u);
  EXPECT_EQ(evaluate("document.querySelectorAll('#checks tr.passed').length"), passed);
  EXPECT_EQ(evaluate("document.querySelectorAll('#checks tr.not-judged').length"), not_judged);
  EXPECT_TRUE(view_->page().exceptions().empty()) << view_->page().log_text();
  screenshot("report-offline.png");
}

}  // namespace
}  // namespace legbench::test
