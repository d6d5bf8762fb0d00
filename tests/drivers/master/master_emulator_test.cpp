// Integration: the master and three Cia402Drives against the drive emulator (drivers/emulator: three
// EPOS4-like CiA 402 nodes on one Simbody leg, EmulatorRunner on its own VirtualBus), lockstep over a
// VirtualHub with pacing off. Boot, identity, PDO configuration, enabling, a CSP sine per joint with
// Newton-Euler torque feed-forward (the following error is printed), CSV and CST, a clean disable;
// every injected fault -> its EMCY at the master and the drive in Fault; determinism of two runs.

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <legbench/bench/config/drive_data.h>
#include <legbench/bench/config/drive_data_units.h>
#include <legbench/drivers/emulator/drive_emulator.h>
#include <legbench/drivers/emulator/emulated_drive.h>
#include <legbench/drivers/emulator/emulator_runner.h>
#include "master_test_support.h"
#include <legbench/plant/newton_euler.h>

namespace legbench::master {
namespace {

using namespace std::chrono_literals;
using cia402::Mode;
using cia402::State;
using test::EventLog;

constexpr int kJoints = 3;
const plant::JointVector kStartQ(0.3, 0.0, 0.0);  // knee bent a little: gravity loads it

struct EmulatorBench {
  explicit EmulatorBench(Mode mode = Mode::cyclic_sync_position, std::vector<std::string> faults = {})
      : hub(test::unpaced_hub("emu")),
        master_bus((hub.start(), hub.socket_path())),
        emulator_bus(hub.socket_path()),
        emulator(plant::LegParameters{}, config::default_drive_data(), hip, emulator_options(faults)),
        master(master_bus, clock, master_config(mode)),
        runner(emulator, emulator_bus, runner_options()) {
    for (int j = 0; j < kJoints; ++j) {
      DriveConfig config{.units = config::drive_units(config::default_drive_data()[static_cast<std::size_t>(j)]),
                         .mode = mode};
      drives.push_back(std::make_unique<Cia402Drive>(master, node(j), config));
    }
  }

  static emulator::RunnerOptions runner_options() {
    emulator::RunnerOptions options;
    options.use_control_channel = false;  // faults come from EmulatorOptions::faults, on virtual time
    return options;
  }
  static emulator::EmulatorOptions emulator_options(const std::vector<std::string>& faults) {
    emulator::EmulatorOptions options;
    options.lockstep = true;
    options.start_q = kStartQ;
    for (const auto& spec : faults) options.faults.push_back(emulator::parse_fault_spec(spec));
    return options;
  }
  static MasterConfig master_config(Mode mode) {
    MasterConfig config;
    config.lockstep_guard = 500ms;
    for (int j = 0; j < kJoints; ++j) {
      NodeConfig n{.node = node(j)};
      n.expected_vendor_id = emulator::kMaxonVendorId;
      n.expected_product_code = emulator::kEmulatedProductCode;
      n.pdos = cyclic_pdos_for(mode);
      n.pdos.rpdo1_event_timer_ms = 20;                 // rpdo-timeout: 10 SYNCs without RPDO1
      n.master_heartbeat_consumer_time = 300ms;         // heartbeat-loss: the drive watches the master
      config.nodes.push_back(n);
    }
    return config;
  }
  static canopen::NodeId node(int joint) { return *canopen::NodeId::from(static_cast<unsigned>(joint + 1)); }

  EventLog& events() {
    log.drain(master.events());
    return log;
  }
  void update() {
    for (auto& d : drives) d->update();
  }
  bool cycle_until(const std::function<bool()>& condition, int max_cycles, const std::function<void(int)>& set = {}) {
    for (int i = 0; i < max_cycles; ++i) {
      update();
      if (set) set(i);
      master.lockstep_cycle();
      events();
      update();
      if (condition()) return true;
    }
    return false;
  }
  bool all(const std::function<bool(const Cia402Drive&)>& f) const {
    for (const auto& d : drives) {
      if (!f(*d)) return false;
    }
    return true;
  }

  // Reset, boot-ups, identity + PDOs, drive profile + mode, start, enable.
  void bring_up() {
    while (hub.stats().clients < 2) std::this_thread::sleep_for(1ms);
    master.reset_communication_all();
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    for (;;) {
      master.service();
      events();
      bool booted = true;
      for (int j = 0; j < kJoints; ++j) booted = booted && master.status(node(j)).setup == NodeSetup::booted;
      if (booted) break;
      ASSERT_LT(std::chrono::steady_clock::now(), deadline) << events().dump();
      pollfd fd{master_bus.poll_fd(), POLLIN, 0};
      ::poll(&fd, 1, 10);
    }
    ASSERT_TRUE(master.configure_all());
    for (auto& d : drives) d->configure();
    ASSERT_TRUE(cycle_until([&] { return master.all_configured() && all([](const auto& d) { return d.configured(); }); },
                            50))
        << events().dump();
    master.start_all();
    for (auto& d : drives) d->enable();
    ASSERT_TRUE(cycle_until([&] { return all([](const auto& d) { return d.enabled(); }); }, 20)) << events().dump();
  }

  can::VirtualHub hub;
  can::VirtualBus master_bus;
  can::VirtualBus emulator_bus;
  plant::FixedHip hip;
  emulator::DriveEmulator emulator;
  LockstepBusClock clock;
  CanopenMaster master;
  emulator::EmulatorRunner runner;
  std::vector<std::unique_ptr<Cia402Drive>> drives;
  EventLog log;
};

// The CSP set-point at time t: a 1 Hz sinusoid from the start pose, q = q0 + A (1 - cos wt), which
// starts at rest (no velocity step for the drive to chase), and its derivatives for the feed-forward.
struct SinePoint {
  plant::JointVector q, qd, qdd;
};
SinePoint sine(double t) {
  const plant::JointVector amplitude(0.25, 0.15, 0.08);
  const double w = 2.0 * std::numbers::pi * 1.0;
  SinePoint p;
  p.q = kStartQ + amplitude * (1.0 - std::cos(w * t));
  p.qd = amplitude * (w * std::sin(w * t));
  p.qdd = amplitude * (w * w * std::cos(w * t));
  return p;
}

TEST(MasterEmulator, BootsIdentifiesConfiguresAndEnables) {
  EmulatorBench bench;
  bench.bring_up();
  for (int j = 0; j < kJoints; ++j) {
    const NodeStatus& status = bench.master.status(EmulatorBench::node(j));
    EXPECT_EQ(status.device_type, kCia402DeviceType);
    EXPECT_EQ(status.vendor_id, emulator::kMaxonVendorId);
    EXPECT_EQ(status.product_code, emulator::kEmulatedProductCode);
    EXPECT_NEAR(bench.drives[static_cast<std::size_t>(j)]->position_rad(), kStartQ[j], 1e-3)
        << "the drive units read the emulator's pose";
  }
  EXPECT_TRUE(bench.events().of(EventKind::sdo_abort).empty()) << bench.events().dump();
  EXPECT_EQ(bench.master.stats().lockstep_waits_timed_out, 0u);
}

// Tracks the sinusoid for `cycles` and measures, per joint, the largest |q(k) - q_cmd(k - d)| after
// the first 50 cycles, for each delay d = 1..kMaxDelay SYNCs: d = 1 is the error against the set-point
// of the previous SYNC (TPDO1 carries the state AT a SYNC); the smallest over d separates a pure
// pipeline delay (the drive interpolates between set-points) from the error of the loops themselves.
constexpr int kMaxDelay = 6;
struct Tracking {
  std::array<double, kJoints> previous_sync{};  // d = 1
  std::array<double, kJoints> best{};           // min over d
  std::array<int, kJoints> best_delay{};
};
Tracking track(EmulatorBench& bench, int cycles, bool feed_forward) {
  const plant::LegModel& model = bench.emulator.physics().model();
  std::array<std::array<double, kJoints>, kMaxDelay + 1> worst{};
  std::vector<plant::JointVector> commands;
  for (int k = 0; k < cycles; ++k) {
    const SinePoint p = sine(k * 0.002);
    const plant::JointVector tau =
        feed_forward ? plant::newton_euler_torques(model, p.q, p.qd, p.qdd) : plant::JointVector::Zero();
    bench.update();
    for (int j = 0; j < kJoints; ++j) bench.drives[static_cast<std::size_t>(j)]->set_position(p.q[j], tau[j]);
    bench.master.lockstep_cycle();
    bench.update();
    commands.push_back(p.q);
    if (k <= 50) continue;
    for (int d = 1; d <= kMaxDelay; ++d) {
      const plant::JointVector& command = commands[static_cast<std::size_t>(k - d)];
      for (int j = 0; j < kJoints; ++j) {
        const double error = std::abs(bench.drives[static_cast<std::size_t>(j)]->position_rad() - command[j]);
        auto& w = worst[static_cast<std::size_t>(d)][static_cast<std::size_t>(j)];
        w = std::max(w, error);
      }
    }
  }
  Tracking t;
  for (int j = 0; j < kJoints; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    t.previous_sync[jj] = worst[1][jj];
    t.best[jj] = worst[1][jj];
    t.best_delay[jj] = 1;
    for (int d = 2; d <= kMaxDelay; ++d) {
      if (worst[static_cast<std::size_t>(d)][jj] < t.best[jj]) {
        t.best[jj] = worst[static_cast<std::size_t>(d)][jj];
        t.best_delay[jj] = d;
      }
    }
  }
  return t;
}

TEST(MasterEmulator, TracksACspSinePerJointWithTorqueFeedForwardAndDisablesCleanly) {
  Tracking without;
  {
    EmulatorBench plain;
    plain.bring_up();
    without = track(plain, 1000, false);
  }
  EmulatorBench bench;
  bench.bring_up();
  const Tracking with = track(bench, 1000, true);  // 2 s at 2 ms
  for (int j = 0; j < kJoints; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    std::printf("[ measured ] CSP 1 Hz, joint %d: max |q - q_cmd(previous SYNC)| %.5f rad with NE feed-forward, "
                "%.5f without; after the best delay: %.5f rad (%d SYNCs) with, %.5f rad (%d SYNCs) without\n",
                j, with.previous_sync[jj], without.previous_sync[jj], with.best[jj], with.best_delay[jj],
                without.best[jj], without.best_delay[jj]);
    EXPECT_LT(with.previous_sync[jj], 0.02) << "joint " << j;
  }
  // 1 % slack: with this emulator both are at the encoder resolution and differ in rounding only.
  EXPECT_LE(with.best[0], without.best[0] * 1.01) << "the feed-forward does not make the gravity-loaded knee worse";
  // The feed-forward reached the drive: 60B2h holds what the last RPDO1 carried (read with the runner
  // stopped, since the emulator is not ours to touch while it runs).
  bench.runner.stop();
  const std::int64_t sent = bench.master.rpdo1_values(EmulatorBench::node(0))[cia402::default_pdos::rpdo1::kTorqueOffset];
  EXPECT_NE(sent, 0);
  EXPECT_EQ(bench.emulator.drive(0).objects().get(cia402::object::kTorqueOffset.address), sent);
}

TEST(MasterEmulator, DisablesCleanlyAfterTracking) {
  EmulatorBench bench;
  bench.bring_up();
  (void)track(bench, 200, true);
  EXPECT_FALSE(bench.events().has(EventKind::drive_fault)) << bench.events().dump();
  EXPECT_FALSE(bench.events().has(EventKind::missing_tpdo)) << bench.events().dump();
  // Clean disable: 5, 6, 7 down the ladder.
  for (auto& d : bench.drives) d->disable();
  ASSERT_TRUE(bench.cycle_until([&] { return bench.all([](const auto& d) { return d.state() == State::switch_on_disabled; }); }, 10));
  EXPECT_FALSE(bench.events().has(EventKind::emcy)) << bench.events().dump();
}

TEST(MasterEmulator, CsvAndCstModes) {
  {
    EmulatorBench bench(Mode::cyclic_sync_velocity);
    bench.bring_up();
    const double start = bench.drives[0]->position_rad();
    // 0.5 rad/s on the knee for 0.4 s, the others held at zero velocity.
    ASSERT_FALSE(bench.cycle_until([] { return false; }, 200, [&](int) {
      bench.drives[0]->set_velocity(0.5);
      bench.drives[1]->set_velocity(0.0);
      bench.drives[2]->set_velocity(0.0);
    }));
    const double moved = bench.drives[0]->position_rad() - start;
    std::printf("[ measured ] CSV knee 0.5 rad/s for 0.4 s: moved %.4f rad, velocity %.4f rad/s\n", moved,
                bench.drives[0]->velocity_radps());
    EXPECT_NEAR(moved, 0.2, 0.03);
    EXPECT_NEAR(bench.drives[0]->velocity_radps(), 0.5, 0.1);
    EXPECT_FALSE(bench.events().has(EventKind::drive_fault)) << bench.events().dump();
  }
  {
    EmulatorBench bench(Mode::cyclic_sync_torque);
    bench.bring_up();
    const plant::LegModel& model = bench.emulator.physics().model();
    // Gravity compensation from the model at the measured pose: the leg should stay near where it is.
    ASSERT_FALSE(bench.cycle_until([] { return false; }, 150, [&](int) {
      plant::JointVector q;
      for (int j = 0; j < kJoints; ++j) q[j] = bench.drives[static_cast<std::size_t>(j)]->position_rad();
      const plant::JointVector tau = plant::newton_euler_torques(model, q, plant::JointVector::Zero(), plant::JointVector::Zero());
      for (int j = 0; j < kJoints; ++j) bench.drives[static_cast<std::size_t>(j)]->set_torque(tau[j]);
    }));
    std::printf("[ measured ] CST gravity compensation for 0.3 s: knee %.4f rad (from %.4f), torque actual %.3f N m\n",
                bench.drives[0]->position_rad(), kStartQ[0], bench.drives[0]->torque_Nm());
    EXPECT_NEAR(bench.drives[0]->position_rad(), kStartQ[0], 0.1);
    EXPECT_GT(std::abs(bench.drives[0]->torque_Nm()), 0.01) << "the drive applies torque";
    EXPECT_FALSE(bench.events().has(EventKind::drive_fault)) << bench.events().dump();
  }
}

TEST(MasterEmulator, HomesByMethod37AndHoldsTheNewPosition) {
  EmulatorBench bench;
  bench.bring_up();
  Cia402Drive& ankle = *bench.drives[1];
  const double before = ankle.position_rad();
  ankle.home_by_method_37(0.1);
  ASSERT_TRUE(bench.cycle_until([&] { return ankle.homing_phase() == HomingPhase::done; }, 60)) << bench.events().dump();
  EXPECT_TRUE(bench.events().has(EventKind::homing_done, 2));
  EXPECT_NEAR(ankle.position_rad(), 0.1, 2e-3) << "from " << before;
  // Back in csp, holding the homed position: no jump, no fault.
  ASSERT_FALSE(bench.cycle_until([&] { return ankle.in_fault(); }, 50, [&](int) { ankle.set_position(0.1); }));
  EXPECT_NEAR(ankle.position_rad(), 0.1, 2e-3);
  EXPECT_TRUE(ankle.enabled());
}

struct FaultCase {
  const char* spec;
  int joint;
  std::uint16_t emcy;
};

class MasterEmulatorFault : public ::testing::TestWithParam<FaultCase> {};

TEST_P(MasterEmulatorFault, TheRightEmcyAtTheMasterAndTheDriveInFault) {
  const FaultCase c = GetParam();
  EmulatorBench bench(Mode::cyclic_sync_position, {c.spec});
  bench.bring_up();
  const auto j = static_cast<std::size_t>(c.joint);
  const plant::LegModel& model = bench.emulator.physics().model();
  const bool fault = bench.cycle_until([&] { return bench.drives[j]->state() == State::fault; }, 1500, [&](int k) {
    const SinePoint p = sine(k * 0.002);
    const plant::JointVector tau = plant::newton_euler_torques(model, p.q, p.qd, p.qdd);
    for (int i = 0; i < kJoints; ++i) bench.drives[static_cast<std::size_t>(i)]->set_position(p.q[i], tau[i]);
  });
  ASSERT_TRUE(fault) << c.spec << "\n" << bench.events().dump();
  const auto node = static_cast<std::uint8_t>(c.joint + 1);
  const auto emcys = bench.events().of(EventKind::emcy, node);
  ASSERT_FALSE(emcys.empty()) << bench.events().dump();
  EXPECT_EQ(emcys.front().code, c.emcy) << emcys.front().text();
  const auto faults = bench.events().of(EventKind::drive_fault, node);
  ASSERT_FALSE(faults.empty());
  EXPECT_EQ(faults.front().code, c.emcy) << faults.front().text();
  for (int i = 0; i < kJoints; ++i) {
    if (i != c.joint) {
      EXPECT_FALSE(bench.events().has(EventKind::drive_fault, static_cast<std::uint8_t>(i + 1)));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Faults, MasterEmulatorFault,
    ::testing::Values(FaultCase{"knee:following-error@0.2", 0, 0x8611}, FaultCase{"2:heartbeat-loss@0.2", 1, 0x8130},
                      FaultCase{"3:rpdo-timeout@0.2", 2, 0x8250}, FaultCase{"1:over-current@0.2", 0, 0x2310},
                      FaultCase{"ankle_pf:over-temperature@0.2", 1, 0x4210}, FaultCase{"3:bus-off=50@0.2", 2, 0x81FD}),
    [](const auto& info) {
      std::string name = info.param.spec;
      for (char& ch : name) {
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      }
      return name;
    });

TEST(MasterEmulator, SilentDriveIsReportedMissingAndDoesNotHangTheRun) {
  EmulatorBench bench(Mode::cyclic_sync_position, {"2:silent@0.2"});
  bench.bring_up();
  int timed_out = 0;
  for (int k = 0; k < 400; ++k) {
    bench.update();
    timed_out += bench.master.lockstep_cycle() ? 0 : 1;
  }
  EXPECT_EQ(timed_out, 1);
  EXPECT_TRUE(bench.master.status(EmulatorBench::node(1)).missing);
  EXPECT_TRUE(bench.events().has(EventKind::missing_tpdo, 2));
  EXPECT_TRUE(bench.events().has(EventKind::heartbeat_lost, 2)) << bench.events().dump();
  EXPECT_FALSE(bench.events().has(EventKind::missing_tpdo, 1));
  EXPECT_FALSE(bench.events().has(EventKind::missing_tpdo, 3));
}

std::vector<std::int64_t> emulator_run() {
  EmulatorBench bench;
  bench.bring_up();
  const plant::LegModel& model = bench.emulator.physics().model();
  std::vector<std::int64_t> values;
  for (int k = 0; k < 300; ++k) {
    const SinePoint p = sine(k * 0.002);
    const plant::JointVector tau = plant::newton_euler_torques(model, p.q, p.qd, p.qdd);
    bench.update();
    for (int j = 0; j < kJoints; ++j) bench.drives[static_cast<std::size_t>(j)]->set_position(p.q[j], tau[j]);
    bench.master.lockstep_cycle();
    bench.update();
    for (const auto& d : bench.drives) {
      values.push_back(d->position_raw());
      values.push_back(d->torque_raw());
      values.push_back(d->statusword());
      if (k >= 10) values.push_back(d->velocity_raw());
      if (k >= 10) values.push_back(d->current_raw_mA());
    }
  }
  return values;
}

TEST(MasterEmulator, TwoLockstepRunsGiveIdenticalActualValues) {
  const auto a = emulator_run();
  const auto b = emulator_run();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_TRUE(a == b);
}

}  // namespace
}  // namespace legbench::master
