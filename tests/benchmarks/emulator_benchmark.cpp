// The cost of one SYNC cycle of the drive emulator (drivers/emulator/drive_emulator.h): three RPDO1
// frames latched, the SYNC (RPDOs applied, TPDO1 x 3 packed every cycle and TPDO2 x 3 every 5th, the
// physics' 2 ms period: three axes' loops at 10 kHz / 2 kHz on the Simbody leg stepped at 2 kHz, the
// actual values and state machines), and on_time; the drives in csp following a slow sine. Beside it,
// the physics' period alone, so the protocol's share shows.

#include <benchmark/benchmark.h>

#include <cmath>

#include <legbench/bench/config/drive_data.h>
#include <legbench/drivers/canopen/nmt.h>
#include <legbench/drivers/canopen/sync.h>
#include <legbench/drivers/cia402/controlword.h>
#include <legbench/drivers/cia402/default_pdos.h>
#include <legbench/drivers/emulator/drive_emulator.h>
#include <legbench/plant/hip_motion.h>

namespace {

using namespace legbench;
using emulator::DriveEmulator;
using emulator::FrameList;

// Three drives configured as the master would (default PDOs, csp, Operation enabled).
struct EnabledEmulator {
  EnabledEmulator() : emu(plant::LegParameters{}, config::default_drive_data(), hip, options()) {
    FrameList out;
    emu.start(std::chrono::nanoseconds::zero(), out);
    for (int i = 0; i < emulator::kAxisCount; ++i) {
      emulator::EmulatedDrive& d = emu.drive(i);
      for (const canopen::SdoWrite& w : cia402::default_pdos::pdo_configuration(d.node())) {
        (void)d.objects().write(w.object, w.data.span());
      }
      (void)d.objects().write_value(cia402::object::kModesOfOperation.address, 8);
    }
    out.clear();
    emu.on_frame(canopen::encode_nmt_all(canopen::NmtCommand::start_remote_node), {}, out);
    for (const std::uint16_t cw : {cia402::controlword::kShutdown, cia402::controlword::kSwitchOn,
                                   cia402::controlword::kEnableOperation}) {
      cycle(cw, 0.0);
    }
  }
  static emulator::EmulatorOptions options() {
    emulator::EmulatorOptions o;
    o.lockstep = true;
    o.start_q = plant::JointVector(0.3, 0.0, 0.0);
    return o;
  }
  std::size_t cycle(std::uint16_t controlword, double offset_increments) {
    out.clear();
    for (int i = 0; i < emulator::kAxisCount; ++i) {
      const auto target = static_cast<std::int32_t>(home[static_cast<std::size_t>(i)] + offset_increments);
      const auto payload = cia402::default_pdos::kRpdo1Mapping.pack({target, 0, controlword});
      emu.on_frame(canopen::CanFrame::data(0x201 + static_cast<std::uint32_t>(i), can::IdFormat::standard, payload->span()),
                   {}, out);
    }
    emu.on_frame(sync, {}, out);
    emu.on_time({}, out);
    return out.size();
  }
  plant::FixedHip hip;
  DriveEmulator emu;
  FrameList out;
  std::array<std::int64_t, emulator::kAxisCount> home{};
  const canopen::CanFrame sync = canopen::encode_sync();
};

void BM_EmulatorSyncCycle(benchmark::State& state) {
  EnabledEmulator e;
  for (int i = 0; i < emulator::kAxisCount; ++i) {
    e.home[static_cast<std::size_t>(i)] = e.emu.drive(i).objects().get(cia402::object::kPositionActualValue.address);
  }
  std::int64_t k = 0;
  std::size_t frames = 0;
  for (auto _ : state) {
    frames += e.cycle(cia402::controlword::kEnableOperation, 2000.0 * std::sin(0.002 * static_cast<double>(k++)));
  }
  benchmark::DoNotOptimize(frames);
  state.counters["frames_per_cycle"] = static_cast<double>(frames) / static_cast<double>(k);
  if (e.emu.drive(0).state() != cia402::State::operation_enabled) state.SkipWithError("the knee left Operation enabled");
}
BENCHMARK(BM_EmulatorSyncCycle)->Unit(benchmark::kMicrosecond);

void BM_DriveSetPhysicsPeriod(benchmark::State& state) {
  const plant::FixedHip hip;
  const emulator::AxisConfigs configs = emulator::make_axis_configs(config::default_drive_data(), plant::LegParameters{});
  emulator::DriveSetPhysics physics(plant::LegParameters{}, configs, hip);
  physics.reset(plant::JointVector(0.3, 0.0, 0.0), plant::JointVector::Zero());
  emulator::AxisCommands commands;
  for (int i = 0; i < emulator::kAxisCount; ++i) {
    commands[static_cast<std::size_t>(i)].enabled = true;
    commands[static_cast<std::size_t>(i)].set_points.mode = cia402::Mode::cyclic_sync_position;
    commands[static_cast<std::size_t>(i)].set_points.target_position = physics.feedback()[static_cast<std::size_t>(i)].position_actual;
  }
  std::int64_t k = 0;
  const std::int32_t home = commands[0].set_points.target_position;
  for (auto _ : state) {
    commands[0].set_points.target_position = home + static_cast<std::int32_t>(2000.0 * std::sin(0.002 * static_cast<double>(k++)));
    benchmark::DoNotOptimize(physics.step(commands));
  }
}
BENCHMARK(BM_DriveSetPhysicsPeriod)->Unit(benchmark::kMicrosecond);

}  // namespace
