#pragma once
// EmulatedBench: what an emulated bench puts on its bus — the three emulated drives (drivers/emulator)
// moving the scenario's plant (the leg, its hip motion, the ground), with the bench's node-ids, drive
// data and SYNC period, and the hip-motion robot on BenchConfig::hip_node, which follows the scenario
// clock the daemon sends it (drivers/hip/hip_time_pdo.h) and holds the scenario's pose at tau = 0 until
// the first one. An EmulatorRunner runs it on a thread of its own.
//
// One piece for both emulated benches, so that they are the same bench: the embedded one (EmbeddedBench,
// in the daemon's process) and `legbench emulate` (a process of its own, on any bus). What differs between
// them is given here: where the leg stands at power-on (the embedded leg in the scenario's start pose, an
// external one in the home pose; docs/run.md, "Home pose"), the contact feed (in-process only) and the logs.

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <legbench/bench/config/bench_config.h>
#include <legbench/bench/config/scenario.h>
#include <legbench/bench/run/bench_loop.h>
#include <legbench/drivers/can/bus.h>
#include <legbench/drivers/emulator/drive_emulator.h>
#include <legbench/drivers/emulator/emulator_runner.h>
#include <legbench/drivers/emulator/fault_spec.h>
#include <legbench/plant/hip_motion.h>
#include <legbench/plant/warped_motion.h>

namespace legbench::bench {

struct EmulatedBenchOptions {
  bool lockstep = false;
  std::vector<emulator::FaultSpec> faults;
  plant::JointVector start_q = plant::JointVector::Zero();  // the leg's pose at power-on, rad
  // After every SYNC: the plant's contact forces and the hip robot's position, for the daemon to record
  // (only a daemon that hosts the bench can read them). Null: none.
  ContactFeed* contact = nullptr;
  std::function<void(const emulator::EmulatorEvent&)> on_event;  // on the runner's thread
  std::function<void(std::string_view)> on_message;              // on the runner's thread
};

class EmulatedBench {
 public:
  // The drives on `leg` (the scenario's parameters, or a leg made to differ from the daemon's model);
  // `scenario` null: no scenario, a fixed hip and no ground. Nothing touches a bus yet. Throws
  // std::invalid_argument from the parts (a fault spec naming a node that is not emulated names itself).
  EmulatedBench(const config::Scenario* scenario, const plant::LegParameters& leg, const config::BenchConfig& bench,
                EmulatedBenchOptions options);
  ~EmulatedBench();  // stop()
  EmulatedBench(const EmulatedBench&) = delete;
  EmulatedBench& operator=(const EmulatedBench&) = delete;

  // Opens the bus (can::BusError) and starts the runner: the drives boot. Once.
  void start(const std::string& bus_url);
  // Stops the runner and closes the bus (idempotent).
  void stop();

  const emulator::DriveEmulator& emulator() const { return *emulator_; }
  // Null before start().
  const emulator::EmulatorRunner* runner() const { return runner_.get(); }

 private:
  EmulatedBenchOptions options_;
  int realtime_priority_ = 0;  // the runner's SCHED_FIFO priority in real time (0: none)
  std::unique_ptr<plant::HipMotionSource> hip_source_;
  std::unique_ptr<plant::WarpedHipMotion> hip_;
  std::unique_ptr<emulator::DriveEmulator> emulator_;
  std::unique_ptr<can::Bus> bus_;
  std::unique_ptr<emulator::EmulatorRunner> runner_;
};

}  // namespace legbench::bench
