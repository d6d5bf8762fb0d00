#include <legbench/bench/run/emulated_bench.h>

#include <chrono>
#include <optional>
#include <utility>

#include <legbench/drivers/can/bus_url.h>
#include <legbench/drivers/canopen/emcy.h>
#include <legbench/bench/run/bring_up.h>
#include <legbench/plant/hip_trajectory.h>

namespace legbench::bench {

EmulatedBench::EmulatedBench(const config::Scenario* scenario, const plant::LegParameters& leg,
                             const config::BenchConfig& bench, EmulatedBenchOptions options)
    : options_(std::move(options)) {
  if (scenario != nullptr) {
    hip_source_ = std::make_unique<plant::HipTrajectory>(scenario->hip_motion());
  } else {
    hip_source_ = std::make_unique<plant::FixedHip>();
  }
  // The hip robot takes its scenario time from the daemon: before the gait the hip holds still, as the
  // daemon's own model of it does, and the load rides on the leg only when the scenario says.
  hip_ = std::make_unique<plant::WarpedHipMotion>(*hip_source_);
  // The robot stands lifted with the weight off and the belt still before the daemon's first word, as
  // a real bench is left between runs (docs/bring-up.md); the daemon's plan is the same, from the pose
  // it homes the drives at, which is where this leg stands.
  std::optional<BringUpPlan> bring_up;
  if (scenario != nullptr) {
    bring_up = plan_bring_up(*scenario, bench, options_.start_q);
    hip_->set_offset(0.0, to_offset(lifted_set_point(*bring_up)));
  }
  // In real time the emulated drives stand for hardware, which never lags behind a loaded host: just
  // below the loop's priority (when the bench asks for one and may have it).
  if (!options_.lockstep && bench.realtime.priority > 1) realtime_priority_ = bench.realtime.priority - 1;

  emulator::EmulatorOptions emulated;
  for (int j = 0; j < plant::kJointCount; ++j) emulated.nodes[j] = *canopen::NodeId::from(static_cast<unsigned>(bench.nodes[j]));
  emulated.faults = options_.faults;
  emulated.lockstep = options_.lockstep;
  if (scenario != nullptr) {
    emulated.physics.simulation = scenario->simulation_options();
    emulated.physics.simulation.treadmill_speed_mps = lifted_set_point(*bring_up).belt_mps;  // the daemon sets it
  }
  const std::chrono::nanoseconds period = std::chrono::milliseconds(bench.sync_period_ms);
  emulated.physics.timing.period = period;
  emulated.start_q = options_.start_q;
  emulated.hip_clock_node = canopen::NodeId::from(static_cast<unsigned>(bench.hip_node));
  emulated.hip_clock = hip_.get();
  if (ContactFeed* contact = options_.contact) {
    emulated.on_step = [contact, period](const plant::PlantState& state, std::chrono::nanoseconds time) {
      telemetry::ContactSample sample;
      // The step ran on the SYNC at `time` and reached the state of the next SYNC, which the drives
      // report then: that is the time the sample describes (bus time: SYNCs x period, in both modes).
      sample.run_time_ns = (time + period).count();
      for (int i = 0; i < 3; ++i) {
        sample.heel_force_N[i] = state.contact.heel_N[i];
        sample.toe_force_N[i] = state.contact.toe_N[i];
      }
      // The emulated hip robot's encoder: where the hip is (in loaded mode the axis's slider, not y_m).
      sample.hip_measured = true;
      sample.hip_position_m = {state.hip.position_m.x(), state.hip.position_m.y()};
      contact->try_push(sample);  // full: the daemon is behind; telemetry of contact is best effort
    };
  }
  emulator_ = std::make_unique<emulator::DriveEmulator>(leg, bench.drives, *hip_, std::move(emulated));
}

EmulatedBench::~EmulatedBench() { stop(); }

void EmulatedBench::start(const std::string& bus_url) {
  if (bus_) return;
  bus_ = can::open_bus(bus_url);
  emulator::RunnerOptions runner;
  // A position sensor error of an emulated drive is its plant that failed: what failed is said once,
  // which the drives' EMCY cannot carry.
  runner.on_event = [this, reported = false](const emulator::EmulatorEvent& event) mutable {
    const bool diverged = event.source == emulator::EmulatorEvent::Source::drive &&
                          event.drive.kind == emulator::DriveEvent::Kind::fault &&
                          event.drive.code == canopen::emcy_code::kPositionSensor;
    if (diverged && !reported && options_.on_message) {
      reported = true;
      options_.on_message("the plant diverged, every drive trips with 7320h: " + emulator_->physics().divergence());
    }
    if (options_.on_event) options_.on_event(event);
  };
  runner.on_message = options_.on_message;
  if (realtime_priority_ > 0) runner.realtime_priority = realtime_priority_;
  runner_ = std::make_unique<emulator::EmulatorRunner>(*emulator_, *bus_, std::move(runner));
}

void EmulatedBench::stop() {
  if (runner_) runner_->stop();
  bus_.reset();
}

}  // namespace legbench::bench
