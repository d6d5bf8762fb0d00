// DashboardPage: see dashboard_page.h.

#include "tests/bench/dashboard/dashboard_page.h"

#include <cstdio>

#include "tests/support/test_directory.h"

namespace legbench::test {

namespace {
std::string tail_of(const std::filesystem::path& file, std::size_t lines) {
  const std::string text = read_file(file);
  std::size_t at = text.size();
  for (std::size_t n = 0; n <= lines && at != std::string::npos && at > 0; ++n) at = text.rfind('\n', at - 1);
  return at == std::string::npos || at == 0 ? text : text.substr(at + 1);
}
}  // namespace

void DashboardPage::open(const std::string& url, const std::filesystem::path& profile, std::chrono::milliseconds start_timeout) {
  process_ = std::make_unique<commands::ChildProcess>(
      headless_chromium_argv({.chromium = chromium_, .user_data_dir = profile, .width = viewport_.width, .height = viewport_.height}),
      out_ / "chromium.out", out_ / "chromium.err");
  try {
    page_ = std::make_unique<DevToolsPage>(profile, viewport_, start_timeout);
    page_->navigate(url);
  } catch (const std::exception& error) {
    FAIL() << error.what() << "\nChromium's stderr:\n" << tail_of(out_ / "chromium.err", 30);
  }
}

std::string DashboardPage::state() const {
  try {
    return page_->evaluate(state_expression_).get<std::string>();
  } catch (const std::exception& error) {
    return std::string("(the page's state cannot be read: ") + error.what() + ")";
  }
}

::testing::AssertionResult DashboardPage::eventually(const std::string& expression, std::chrono::milliseconds timeout) {
  const DevToolsPage::Wait wait = page_->wait_for(expression, timeout);
  if (wait.met) return ::testing::AssertionSuccess();
  auto failure = ::testing::AssertionFailure();
  failure << "after " << wait.waited_s << " s the page still did not show\n  " << expression << "\n(last value "
          << wait.last.dump() << ")";
  if (!wait.last_error.empty()) failure << "\n(it threw: " << wait.last_error << ")";
  return failure << "\nThe page:\n" << state();
}

std::filesystem::path DashboardPage::screenshot(const std::string& name) {
  const std::filesystem::path path = out_ / name;
  page_->save_screenshot(path);
  std::printf("[ browser  ] screenshot: %s\n", path.c_str());
  return path;
}

}  // namespace legbench::test
