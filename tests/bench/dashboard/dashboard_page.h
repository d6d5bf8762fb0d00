#pragma once
// The dashboard's page in headless Chromium, as the browser tests drive it: Chromium started on a fresh
// profile, the page attached over DevTools, and the two questions every test asks — what does the page
// show now (its state, for failure messages), and does an expression become true on it in time.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include <legbench/bench/commands/child_process.h>
#include "tests/support/headless_chromium.h"

namespace legbench::test {

class DashboardPage {
 public:
  // `state_expression`: JavaScript whose string value describes the page for a failure message.
  DashboardPage(std::filesystem::path chromium, std::filesystem::path out, const char* state_expression, Viewport viewport)
      : chromium_(std::move(chromium)), out_(std::move(out)), state_expression_(state_expression), viewport_(viewport) {}

  // Headless Chromium on a fresh profile in `profile`, attached, on `url`. A FAIL names Chromium's stderr.
  void open(const std::string& url, const std::filesystem::path& profile, std::chrono::milliseconds start_timeout);

  bool is_open() const { return page_ != nullptr; }
  DevToolsPage& page() { return *page_; }

  std::string state() const;
  // `expression` is true on the page within `timeout`; else what it was and what the page showed.
  ::testing::AssertionResult eventually(const std::string& expression, std::chrono::milliseconds timeout);
  nlohmann::json evaluate(const std::string& expression) { return page_->evaluate(expression); }
  // A screenshot into the test's output (and where, printed).
  std::filesystem::path screenshot(const std::string& name);

 private:
  std::filesystem::path chromium_;
  std::filesystem::path out_;
  const char* state_expression_;
  Viewport viewport_;
  std::unique_ptr<commands::ChildProcess> process_;
  std::unique_ptr<DevToolsPage> page_;  // before the process in destruction
};

}  // namespace legbench::test
