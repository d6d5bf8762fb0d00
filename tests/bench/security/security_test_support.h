#pragma once
// What the DDS Security tests share: a lab made by the real `legbench security init` in the test's
// folder, a domain the governance covers, and secured_dds_peer (one role's participant) as a process.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "tests/support/run_command.h"

namespace legbench::test {

// 201..230: the process tests' range (background_process.h) without 231 and 232, which DDS Security
// cannot cover (Cyclone's access control reads domain ids up to 230).
inline std::uint32_t security_test_domain() {
  static std::atomic<std::uint32_t> counter{0};
  return 201 + (static_cast<std::uint32_t>(::getpid()) * 7 + counter.fetch_add(1)) % 30;
}

// `legbench security init DIR/lab --bench test`: the lab's folder (a test failure if it was not made).
inline std::filesystem::path make_lab(const std::filesystem::path& dir) {
  const std::filesystem::path lab = dir / "lab";
  const CliRun init = run_legbench("security init " + shell_quote(lab.string()) + " --bench test --days 2", dir);
  EXPECT_EQ(init.exit_code, 0) << init.out << init.err;
  return lab;
}

// The command line of secured_dds_peer as `role` of `lab` (empty role: a plain participant), with the
// shipped loopback config as any user's tool would have it.
inline std::string peer_command(std::uint32_t domain, const std::filesystem::path& lab, const std::string& role,
                                const std::string& args) {
  const std::string config = std::string("file://") + LEGBENCH_SOURCE_DIR + "/bench/telemetry/cyclonedds-loopback.xml";
  std::string command = "env CYCLONEDDS_URI=" + shell_quote(config) + " " + shell_quote(LEGBENCH_SECURED_DDS_PEER) +
                        " --domain " + std::to_string(domain);
  if (!role.empty()) command += " --security " + shell_quote(lab.string()) + " --role " + role;
  return command + " " + args;
}

}  // namespace legbench::test
