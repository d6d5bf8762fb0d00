// The dashboard's bench panel and operator actions in a real headless Chromium (issue 15): a real
// `legbench serve` on its embedded emulator (a DDS domain of its own, its run folders in the test's
// folder), a real `legbench dashboard`, the page driven and read over the DevTools protocol. What is
// asserted is what the page shows once it has had the time to show it: every wait has a bound, and
// nothing is timed. Screenshots, the page's log and the programs' output stay in
// <build>/browser-tests/<test>/ (printed).

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include <legbench/bench/commands/child_process.h>
#include "tests/support/background_process.h"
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

constexpr auto kPageTimeout = 60s;    // for the page to show what it has been sent
constexpr auto kStartTimeout = 120s;  // for the service, the dashboard and Chromium to be up (a loaded machine)
constexpr auto kRunTimeout = 240s;    // a lockstep run of one cycle, from the page to its verdict
constexpr int kWidth = 1400, kHeight = 1300;

fs::path build_dir() { return fs::path(LEGBENCH_CLI).parent_path().parent_path(); }
std::string js_string(const std::string& text) { return json(text).dump(); }
std::string cli() { return shell_quote(LEGBENCH_CLI); }
std::string scenario(const std::string& name) { return shell_quote(std::string(LEGBENCH_SOURCE_DIR) + "/scenarios/" + name); }

// What the page shows of the benches, for failure messages.
constexpr const char* kPageState = R"JS((() => {
  const s = window.legbench;
  return JSON.stringify({
    url: location.href,
    operator: s ? s.operator : null, lastRequest: s ? s.lastRequest : null, actionError: s ? s.actionError : null,
    shown: s ? s.shown : null,
    benches: s && s.benches ? [...s.benches.values()].map((b) => ({ bench: b.bench, state: b.state, queue: b.queue,
      drives: b.drives.map((d) => d.joint + ' ' + d.nmt + ' ' + d.cia402) })) : null,
    requests: s && s.requests ? [...s.requests.values()] : null,
    panel: [...document.querySelectorAll('#benches section.bench')].map((e) => e.innerText),
    runForm: !!document.querySelector('#run-form'),
    verdict: document.querySelector('#verdict') ? document.querySelector('#verdict').textContent : null,
    body: document.body ? document.body.innerText.slice(0, 1500) : null,
  }, null, 1);
})())JS";

// A POST from the page itself, as its buttons send it; its status and answer.
std::string page_post(const std::string& route, const json& body, const std::string& operator_token) {
  return "(async () => { const r = await fetch('api/" + route + "' + location.search, { method: 'POST', headers: "
         "{ 'Content-Type': 'application/json', 'X-Legbench-Operator': " + js_string(operator_token) +
         " }, body: " + js_string(body.dump()) + " }); return { status: r.status, answer: await r.json() }; })()";
}

class BenchBrowser : public ::testing::Test {
 protected:
  void SetUp() override {
    chromium_ = commands::find_on_path("chromium");
    if (chromium_.empty()) chromium_ = commands::find_on_path("chromium-browser");
    if (chromium_.empty()) GTEST_SKIP() << "no chromium on PATH: the browser tests need it (./legbench test installs it)";
    out_ = build_dir() / "browser-tests" / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(out_);
    fs::create_directories(out_);
    domain_ = process_test_domain();
    service_runs_ = dir_.dir() / "service-runs";
    std::printf("[ browser  ] output of this test: %s (DDS domain %u)\n", out_.c_str(), domain_);
  }

  void TearDown() override {
    if (HasFailure() && view_ && view_->is_open()) {
      std::printf("[ browser  ] the page at the end:\n%s\nits log:\n%s\nthe dashboard's stderr:\n%s\n", state().c_str(),
                  view_->page().log_text().c_str(), read_file(out_ / "dashboard.err").c_str());
      try {
        view_->page().save_screenshot(out_ / "failure.png");
      } catch (const std::exception&) {  // the page is gone: its log above says why
      }
    }
    if (view_ && view_->is_open()) view_->page().close_browser();
    if (service_) {
      service_->terminate();
      service_->wait_for_exit(60000ms);
    }
  }

  // `legbench serve` on the embedded emulator, ready once its drives are watched.
  void start_service() {
    service_ = std::make_unique<BackgroundProcess>(cli() + " serve --domain " + std::to_string(domain_) + " --out " +
                                                       shell_quote(service_runs_.string()),
                                                   out_, "serve");
    ASSERT_TRUE(service_->wait_for_output("bench idle", kStartTimeout)) << service_->err();
  }

  void start_dashboard(const std::vector<std::string>& extra) {
    const fs::path port_file = dir_.dir() / "dashboard.port";
    std::vector<std::string> argv{LEGBENCH_CLI, "dashboard", "--domain", std::to_string(domain_), "--port", "0",
                                  "--port-file", port_file.string(), "--runs", service_runs_.string()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    dashboard_ = std::make_unique<ChildProcess>(argv, out_ / "dashboard.out", out_ / "dashboard.err");
    const auto bound = std::chrono::steady_clock::now() + kStartTimeout;
    std::string port;
    while ((port = read_file(port_file)).empty()) {
      ASSERT_LT(std::chrono::steady_clock::now(), bound) << "no port file; stderr:\n" << read_file(out_ / "dashboard.err");
      std::this_thread::sleep_for(50ms);
    }
    url_ = "http://127.0.0.1:" + std::to_string(std::stoi(port)) + "/";
  }

  void open_page(const std::string& url) {
    view_ = std::make_unique<DashboardPage>(chromium_, out_, kPageState, Viewport{kWidth, kHeight});
    ASSERT_NO_FATAL_FAILURE(view_->open(url, dir_.dir() / "chromium-profile", kStartTimeout));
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

  void screenshot(const std::string& name) { view_->screenshot(name); }

  TestDirectory dir_{"legbench_bench_browser_"};
  fs::path chromium_;
  fs::path out_;
  fs::path service_runs_;
  std::uint32_t domain_ = 0;
  std::string url_;
  std::unique_ptr<BackgroundProcess> service_;
  std::unique_ptr<ChildProcess> dashboard_;
  std::unique_ptr<DashboardPage> view_;  // before the processes in destruction
};

// Three drives, each pre-operational, in the panel of the one bench on the domain.
constexpr const char* kThreeDrivesPreOperational =
    "(() => { const rows = [...document.querySelectorAll('#benches section.bench tr.drive')];"
    " return rows.length === 3 && rows.every((r) => r.querySelector('.nmt').textContent === 'pre-operational'); })()";

TEST_F(BenchBrowser, ThePanelShowsTheBenchItsDrivesAndItsQueueAndStaysReadOnly) {
  // Given a bench service and a dashboard started without an operator token
  ASSERT_NO_FATAL_FAILURE(start_service());
  ASSERT_NO_FATAL_FAILURE(start_dashboard({}));
  ASSERT_NO_FATAL_FAILURE(open_page(url_));

  // Then the page shows the idle bench, its three drives pre-operational and its empty queue
  ASSERT_TRUE(eventually("document.querySelectorAll('#benches section.bench').length === 1"));
  EXPECT_TRUE(eventually(kThreeDrivesPreOperational));
  EXPECT_TRUE(eventually("document.querySelector('#benches .bench-state').textContent === 'idle'"));
  EXPECT_TRUE(eventually("document.querySelector('#benches .queue').textContent === 'queue: empty'"));
  const json joints = evaluate("[...document.querySelectorAll('#benches tr.drive')].map((r) => r.dataset.joint)");
  EXPECT_EQ(joints, json({"knee", "ankle_pf", "ankle_ie"}));
  screenshot("bench-panel-idle.png");

  // and, read-only: no Run form, no buttons, and an action sent anyway is refused
  EXPECT_EQ(evaluate("document.querySelector('#run-form') === null && document.querySelectorAll('#content button').length"), 0);
  const json refused = evaluate(page_post("run", {{"scenario", "acceptance_gait.yaml"}, {"lockstep", true}}, "a guess"));
  EXPECT_EQ(refused.value("status", 0), 403) << refused.dump();
  EXPECT_NE(refused["answer"].value("error", "").find("read-only"), std::string::npos) << refused.dump();

  // When a long run is going and another request waits behind it
  const std::string to_service = " --domain " + std::to_string(domain_) + " --timeout 60";
  BackgroundProcess running(cli() + " submit " + scenario("acceptance_gait.yaml") + " --cycles 200 --requester ci-long" + to_service,
                            out_, "running");
  ASSERT_TRUE(running.wait_for_output("started", kStartTimeout)) << running.err();
  BackgroundProcess queued(cli() + " submit " + scenario("acceptance_gait.yaml") + " --lockstep --cycles 1 --requester ci-queued" +
                               to_service,
                           out_, "queued");
  ASSERT_TRUE(queued.wait_for_output("queue position 1", kStartTimeout)) << queued.err();

  // Then the panel says what runs and shows who waits, with the scenario
  EXPECT_TRUE(eventually("document.querySelector('#benches .bench-state').textContent.startsWith('running ')"));
  EXPECT_TRUE(eventually("[...document.querySelectorAll('#benches ol.queue li')].some((li) => "
                         "li.textContent.includes('ci-queued') && li.textContent.includes('acceptance_gait'))"));
  screenshot("bench-panel-running.png");
  EXPECT_TRUE(view_->page().exceptions().empty()) << view_->page().log_text();

  queued.terminate();  // Ctrl-C: cancels its request
  EXPECT_TRUE(queued.wait_for_exit(60000ms).has_value()) << queued.err();
  running.terminate();  // a safe stop
  EXPECT_TRUE(running.wait_for_exit(120000ms).has_value()) << running.err();
  EXPECT_TRUE(eventually("document.querySelector('#benches .queue').textContent === 'queue: empty'", 120s));
}

TEST_F(BenchBrowser, AnOperatorStartsALockstepRunFromThePageSeesItsVerdictAndCancelsAnother) {
  // Given a bench service, a dashboard with a read token and an operator token, and the operator's link
  ASSERT_NO_FATAL_FAILURE(start_service());
  ASSERT_NO_FATAL_FAILURE(start_dashboard({"--token", "look", "--operator-token", "act"}));
  ASSERT_NO_FATAL_FAILURE(open_page(url_ + "?token=look#operator=act"));

  // Then the page has the Run form with the bench's scenarios, and the token is out of its address
  ASSERT_TRUE(eventually("window.legbench.operator === 'ready' && document.querySelector('#run-form') !== null"));
  EXPECT_TRUE(eventually("[...document.querySelectorAll('#run-scenario option')].some((o) => o.value === 'acceptance_gait.yaml')"));
  EXPECT_EQ(evaluate("location.hash"), "");
  ASSERT_TRUE(eventually(kThreeDrivesPreOperational));

  // and a path for a scenario is refused, whatever the page sends
  for (const std::string& name : std::vector<std::string>{"../scenarios/acceptance_gait.yaml",
                                                          std::string(LEGBENCH_SOURCE_DIR) + "/scenarios/acceptance_gait.yaml"}) {
    const json refused = evaluate(page_post("run", {{"scenario", name}, {"lockstep", true}}, "act"));
    EXPECT_EQ(refused.value("status", 0), 400) << name << ": " << refused.dump();
    EXPECT_NE(refused["answer"].value("error", "").find("not a path"), std::string::npos) << refused.dump();
  }

  // When the operator starts a lockstep run of one cycle from the form
  ASSERT_TRUE(evaluate("(() => { document.querySelector('#run-scenario').value = 'acceptance_gait.yaml';"
                       " document.querySelector('#run-lockstep').checked = true;"
                       " document.querySelector('#run-cycles').value = '1';"
                       " document.querySelector('#run-submit').click(); return true; })()")
                  .get<bool>());

  // Then the service accepts it, runs it, and the page shows its replies to the verdict
  ASSERT_TRUE(eventually("window.legbench.lastRequest !== null"));
  const std::string request = evaluate("window.legbench.lastRequest").get<std::string>();
  const std::string row = "document.querySelector('#requests li[data-request=' + JSON.stringify(" + js_string(request) + ") + ']')";
  ASSERT_TRUE(eventually("window.legbench.requests.get(" + js_string(request) + ").kind === 'finished'", kRunTimeout));
  const json reply = evaluate("window.legbench.requests.get(" + js_string(request) + ")");
  EXPECT_EQ(reply.value("verdict", "").substr(0, 4), "PASS") << reply.dump();
  EXPECT_TRUE(eventually(row + ".querySelector('.reply').textContent.startsWith('finished: PASS')"));

  // and the run happened on the bench: its folder under the service's --out, its summary naming the run
  const std::string run_id = reply.value("run", "");
  ASSERT_FALSE(run_id.empty()) << reply.dump();
  bool found = false;
  for (const auto& entry : fs::directory_iterator(service_runs_)) {
    const json summary = json::parse(read_file(entry.path() / "summary.json"), nullptr, false);
    if (!summary.is_discarded() && summary.value("run_id", "") == run_id) {
      found = true;
      EXPECT_EQ(summary.value("mode", ""), "lockstep");
    }
  }
  EXPECT_TRUE(found) << "no run folder of " << run_id << " in " << service_runs_;
  // and the page followed the run live, as any run, to its verdict
  EXPECT_TRUE(eventually("window.legbench.shown === " + js_string(run_id) +
                         " && document.querySelector('#verdict').className === 'pass'"));
  screenshot("operator-run.png");

  // Arming is not on this service yet: the page's Arm is answered so
  const json arm = evaluate(page_post("arm", {{"request", request}}, "act"));
  EXPECT_EQ(arm.value("status", 0), 501) << arm.dump();
  EXPECT_EQ(arm["answer"].value("error", ""), "arming is not available on this bench");

  // When the operator starts a long real-time run from the form and cancels it with its button
  ASSERT_TRUE(evaluate("(() => { document.querySelector('#run-lockstep').checked = false;"
                       " document.querySelector('#run-cycles').value = '200';"
                       " document.querySelector('#run-submit').click(); return true; })()")
                  .get<bool>());
  ASSERT_TRUE(eventually("window.legbench.lastRequest !== " + js_string(request)));
  const std::string long_request = evaluate("window.legbench.lastRequest").get<std::string>();
  const std::string long_reply = "window.legbench.requests.get(" + js_string(long_request) + ")";
  ASSERT_TRUE(eventually(long_reply + ".kind === 'started'", kRunTimeout));
  ASSERT_TRUE(eventually("document.querySelector('#requests li[data-request=' + JSON.stringify(" + js_string(long_request) +
                         ") + '] button.cancel-button') !== null"));
  evaluate("document.querySelector('#requests li[data-request=' + JSON.stringify(" + js_string(long_request) +
           ") + '] button.cancel-button').click()");

  // Then the run ends in a safe stop (exit code 3, as its `legbench submit` would), not a verdict
  ASSERT_TRUE(eventually(long_reply + ".kind === 'finished'", kRunTimeout));
  const json stopped = evaluate(long_reply);
  EXPECT_EQ(stopped.value("exit_code", 0), 3) << stopped.dump();
  EXPECT_NE(stopped.value("verdict", "").substr(0, 4), "PASS") << stopped.dump();
  EXPECT_TRUE(view_->page().exceptions().empty()) << view_->page().log_text();
}

}  // namespace
}  // namespace legbench::test
