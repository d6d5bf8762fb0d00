// The whole bench loop allocates nothing on its thread while the gait runs: a lockstep run of the
// acceptance gait in-process (the daemon's parts: the embedded emulator on a virtual bus, the master and
// drives set up as `legbench run` sets them up, the recorder, a telemetry queue that a consumer thread
// drains), with a phase observer that opens a one-thread allocation window
// (tests/support/allocation_counter.h) when the loop enters the gait and closes it when the loop
// enters rest. In every control mode (csp, csv, cst).
//
// The window: it opens at the end of enter(gait) (the rest of that cycle: its exchange, telemetry and
// row, are inside) and closes at the end of enter(rest), so the phase change into rest is inside it:
// the append to the vector of phase spans (reserved in the BenchLoop constructor for every phase) and
// the phase's event. The emulator's and the writers' threads allocate as they please; they are not
// counted. Positive control: on the same thread, inside the same callback, an allocation is seen. (A
// std::string made in the gait phase's step, tried by hand, fails the test with 2 allocations.)

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <legbench/bench/config/bench_config.h>
#include <legbench/bench/config/scenario.h>
#include <legbench/bench/timing/lockstep_clock.h>
#include <legbench/bench/run/bench_loop.h>
#include <legbench/bench/run/drive_setup.h>
#include <legbench/bench/run/embedded_bench.h>
#include <legbench/bench/run/phase_observer.h>
#include <legbench/bench/run/run_recorder.h>
#include <legbench/bench/telemetry/telemetry_queue.h>
#include <legbench/drivers/can/bus_url.h>
#include <legbench/drivers/master/bus_clock.h>
#include <legbench/drivers/master/canopen_master.h>
#include <legbench/drivers/master/drive_control.h>
#include "tests/support/allocation_counter.h"
#include "tests/support/test_directory.h"

namespace legbench::bench {
namespace {

namespace fs = std::filesystem;

// Opens the window entering the gait, closes it entering rest; then the positive control.
class GaitAllocationWindow final : public PhaseObserver {
 public:
  void entered(RunPhase phase, std::uint64_t cycle) noexcept override {
    if (phase == RunPhase::gait) {
      gait_cycle = cycle;
      opened = true;
      test::start_counting_this_thread();
    } else if (phase == RunPhase::rest && opened) {
      was_counting = test::counting_this_thread();
      allocations = test::stop_counting_this_thread();
      rest_cycle = cycle;
      closed = true;
      // Positive control: the same thread, the same place in the loop, one allocation made on purpose.
      test::start_counting_this_thread();
      ::operator delete(::operator new(32));  // a call of the function itself: never elided
      control_allocations = test::stop_counting_this_thread();
    }
  }

  bool opened = false;
  bool closed = false;
  bool was_counting = false;
  std::uint64_t gait_cycle = 0;
  std::uint64_t rest_cycle = 0;
  std::uint64_t allocations = 0;
  std::uint64_t control_allocations = 0;
};

// The DDS writer's part: a consumer that drains the telemetry queue as the loop fills it.
class TelemetryDrain {
 public:
  explicit TelemetryDrain(telemetry::TelemetryQueue& queue)
      : thread_([this, &queue] {
          telemetry::LoopSample sample;
          while (!done_.load()) {
            while (queue.try_pop(sample)) ++drained_;
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
          }
          while (queue.try_pop(sample)) ++drained_;
        }) {}
  ~TelemetryDrain() { stop(); }
  std::uint64_t stop() {
    done_.store(true);
    if (thread_.joinable()) thread_.join();
    return drained_;
  }

 private:
  std::atomic<bool> done_{false};
  std::uint64_t drained_ = 0;
  std::thread thread_;
};

struct ModeCase {
  config::ControlMode mode;
};

class BenchLoopAllocation : public ::testing::TestWithParam<ModeCase> {};

TEST_P(BenchLoopAllocation, NoHeapAllocationOnTheLoopThreadDuringTheGait) {
  config::Scenario scenario = config::load_scenario(fs::path(LEGBENCH_SOURCE_DIR) / "scenarios/acceptance_gait.yaml");
  scenario.control.modes.fill(GetParam().mode);
  const config::BenchConfig bench = config::default_bench_config();
  const test::TestDirectory dir("legbench_loop_alloc_");

  ContactFeed contact(1024);
  EmbeddedBench embedded(scenario, scenario.parameters, bench, /*lockstep=*/true, {}, &contact);
  const std::unique_ptr<can::Bus> bus = can::open_bus(embedded.bus_url());
  master::LockstepBusClock bus_clock;
  timing::LockstepClock loop_clock(std::chrono::milliseconds(bench.sync_period_ms));
  master::CanopenMaster master(*bus, bus_clock, master_config(bench, scenario.control, /*lockstep=*/true));
  std::vector<std::unique_ptr<master::Cia402Drive>> drives;
  for (int j = 0; j < plant::kJointCount; ++j) {
    drives.push_back(std::make_unique<master::Cia402Drive>(
        master, *canopen::NodeId::from(static_cast<unsigned>(bench.nodes[j])), drive_config(bench, scenario.control, j)));
  }
  RunRecorder recorder(dir.dir());
  telemetry::TelemetryQueue queue;
  TelemetryDrain drain(queue);
  GaitAllocationWindow window;

  LoopParts parts{master, {drives[0].get(), drives[1].get(), drives[2].get()}, loop_clock, *bus, recorder, &queue,
                  &contact, &window};
  LoopSettings settings;
  settings.scenario = &scenario;
  settings.bench = &bench;
  settings.gait_cycles = 1;
  settings.home_angles_rad = embedded_home_angles(scenario);
  BenchLoop loop(parts, settings);
  const LoopOutcome outcome = loop.run();
  recorder.finish();
  const std::uint64_t drained = drain.stop();
  embedded.stop();

  // The run went through its gait as a daemon's would.
  ASSERT_TRUE(outcome.completed) << outcome.setup_error
                                 << (outcome.stop ? " stop: " + describe(*outcome.stop) : std::string());
  ASSERT_TRUE(window.opened);
  ASSERT_TRUE(window.closed);
  EXPECT_TRUE(window.was_counting) << "the window was open through the gait";
  const std::uint64_t window_cycles = window.rest_cycle - window.gait_cycle;
  const auto gait_cycle_loop_cycles =
      static_cast<std::uint64_t>(scenario.cycle_s / (static_cast<double>(bench.sync_period_ms) * 1e-3));
  EXPECT_GE(window_cycles, gait_cycle_loop_cycles) << "at least one whole gait cycle in the window";
  EXPECT_EQ(window_cycles, outcome.planned_gait_cycles);
  EXPECT_GT(drained, window_cycles) << "the telemetry went through the queue";
  EXPECT_EQ(recorder.lost(), 0u);

  std::printf("[ measured ] %s: %llu loop cycles of gait (cycles %llu..%llu), %llu allocations on the loop thread\n",
              std::string(config::to_string(GetParam().mode)).c_str(), static_cast<unsigned long long>(window_cycles),
              static_cast<unsigned long long>(window.gait_cycle), static_cast<unsigned long long>(window.rest_cycle),
              static_cast<unsigned long long>(window.allocations));
  EXPECT_EQ(window.allocations, 0u) << "the loop allocated during the gait";
  EXPECT_EQ(window.control_allocations, 1u) << "the window would have seen an allocation";
}

INSTANTIATE_TEST_SUITE_P(EveryControlMode, BenchLoopAllocation,
                         ::testing::Values(ModeCase{config::ControlMode::csp}, ModeCase{config::ControlMode::csv},
                                           ModeCase{config::ControlMode::cst}),
                         [](const ::testing::TestParamInfo<ModeCase>& info) {
                           return std::string(config::to_string(info.param.mode));
                         });

}  // namespace
}  // namespace legbench::bench
