#pragma once
// For the DDS tests: a domain id and a run id no other test process uses at the same time, so that
// parallel ctest runs (each test is its own process) keep apart. Domains 1..200 (0 is the bench's
// default, and Cyclone's port mapping allows up to 232), derived from the pid and a counter.

#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <string>

namespace legbench::telemetry::test {

inline std::uint32_t unique_domain() {
  static std::atomic<std::uint32_t> counter{0};
  const auto pid = static_cast<std::uint32_t>(::getpid());
  return 1 + (pid * 7 + counter.fetch_add(1)) % 200;
}

inline std::string unique_run_id(const std::string& tag) {
  static std::atomic<std::uint32_t> counter{0};
  return "test-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));
}

}  // namespace legbench::telemetry::test
