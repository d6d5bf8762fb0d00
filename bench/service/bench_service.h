#pragma once
// BenchService: `legbench serve` — the bench as a long-running service. It owns the bus (the embedded
// emulator and its hub when the bench has no bus of its own), watches the drives between runs
// (drive_watch.h), publishes BenchStatus, and takes RunRequests over DDS: one run at a time, first come
// first served, each through the same run engine as `legbench run` (bench/engine/run_engine.h).
// After a run that ended in a safe stop it recovers the drives before the next, or refuses requests
// until a person has (docs/service.md). SIGINT/SIGTERM: the running run ends in a safe stop, queued
// requests are refused ("service stopping"), run() returns 0.

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include <legbench/bench/config/bench_config.h>
#include <legbench/bench/telemetry/security_identity.h>

namespace legbench::service {

struct ServiceOptions {
  config::BenchConfig bench;          // the bus applied, the bench named
  int domain = 0;
  std::string out = "runs";
  bool insecure = false;              // a real bus without DDS Security: said in every BenchStatus
  std::optional<telemetry::SecurityIdentity> security;  // the service's identity (and its runs')
  std::string idle_scenario;          // embedded bench: the scenario whose leg stands there between runs
  // sd_notify(3) messages ("READY=1", "STATUS=...", "WATCHDOG=1"); empty: none.
  std::function<void(std::string_view)> notify;
  std::chrono::microseconds watchdog_interval{0};  // 0: no WATCHDOG=1
  std::chrono::milliseconds status_period{1000};
  // Operator arm (a real bench): a requested run waits until an operator arms it on the bench host
  // through the arm socket (arm_socket.h); an arm not used within arm_lifetime lapses.
  bool require_arm = false;
  std::string arm_socket;
  std::string arm_group;
  std::chrono::seconds arm_lifetime{60};
};

// Runs until `stop_fd` (a signalfd, or any fd that becomes readable) is readable; returns the exit code.
int run_bench_service(const ServiceOptions& options, int stop_fd);

}  // namespace legbench::service
