// The daemon against foreign nodes: the bench loop in-process, as `legbench run` sets it up (the embedded
// emulator on a virtual bus, lockstep, the master, the drives, the recorder), and a second client on the
// same hub that plays another master or a node with a duplicate id. It listens to every frame and, some
// 100 SYNCs into the gait, sends real CANopen frames: an SDO write of 6040h, a replayed heartbeat, a
// spoofed boot-up, duplicate TPDOs, NMT, SYNC, an RPDO. Each must end in a safe stop at once (within a
// few cycles of the frame, counted in SYNCs: lockstep, no wall time), with a reason that names the
// cause, Quick stop then Disable voltage on every drive, and no drive left in Operation enabled.

#include <algorithm>
#include <cmath>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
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
#include <legbench/drivers/can/bus_url.h>
#include <legbench/drivers/can/virtual_bus.h>
#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/drivers/canopen/nmt.h>
#include <legbench/drivers/cia402/controlword.h>
#include <legbench/drivers/emulator/fault_spec.h>
#include <legbench/drivers/master/bus_clock.h>
#include <legbench/drivers/master/canopen_master.h>
#include <legbench/drivers/master/drive_control.h>
#include "tests/support/test_directory.h"

namespace legbench::bench {
namespace {

namespace fs = std::filesystem;
namespace cw = cia402::controlword;
using can::CanFrame;
using can::IdFormat;

constexpr std::uint64_t kSyncsIntoTheGait = 100;
// The frame reaches the master in the SYNC period it was sent in or the next; what it made a drive do
// shows in the TPDO1 of the SYNC after that, read at the start of the cycle after. "At once" is within these.
constexpr std::uint64_t kAtOnceCycles = 4;

CanFrame frame(std::uint32_t id, std::vector<std::uint8_t> data) {
  return CanFrame::data(id, IdFormat::standard, std::span<const std::uint8_t>(data.data(), data.size()));
}

// Tells the other client when the gait started (the loop's thread).
class GaitStart final : public PhaseObserver {
 public:
  void entered(RunPhase phase, std::uint64_t cycle) noexcept override {
    if (phase == RunPhase::gait) cycle_.store(cycle);
  }
  std::optional<std::uint64_t> cycle() const {
    const std::uint64_t c = cycle_.load();
    return c == kNone ? std::nullopt : std::optional<std::uint64_t>(c);
  }

 private:
  static constexpr std::uint64_t kNone = ~std::uint64_t{0};
  std::atomic<std::uint64_t> cycle_{kNone};
};

// The other client: records every frame (in the order the hub delivered them) and, at the SYNC
// kSyncsIntoTheGait after the gait's first, sends its frames.
class OtherClient {
 public:
  OtherClient(const fs::path& socket, const GaitStart& gait, std::vector<CanFrame> to_send)
      : listener_(socket.string()), sender_(socket.string()), gait_(gait), to_send_(std::move(to_send)),
        thread_([this] { run(); }) {}
  ~OtherClient() { stop(); }
  // After the run: reads on until the bus has been quiet for a moment, so that the last frames the
  // daemon sent are in (the hub forwards them on its own thread).
  void stop() {
    done_.store(true);
    if (thread_.joinable()) thread_.join();
    CanFrame f;
    while (listener_.receive(f, std::chrono::milliseconds(200)).ok()) {
      const std::lock_guard lock(mutex_);
      frames_.push_back(f);
    }
  }
  std::vector<CanFrame> frames() {
    const std::lock_guard lock(mutex_);
    return frames_;
  }
  std::optional<std::uint64_t> sent_at_sync() const {
    const std::uint64_t s = sent_at_.load();
    return s == 0 ? std::nullopt : std::optional<std::uint64_t>(s);
  }

 private:
  void run() {
    std::uint64_t syncs = 0;
    while (!done_.load()) {
      CanFrame f;
      if (!listener_.receive(f, std::chrono::milliseconds(5)).ok()) continue;
      {
        const std::lock_guard lock(mutex_);
        frames_.push_back(f);
      }
      if (f.is_error() || f.id() != canopen::kCobIdSync) continue;
      ++syncs;
      // SYNC number n (1-based) is the one cycle n-1 sent.
      const auto gait = gait_.cycle();
      if (sent_at_.load() == 0 && gait && syncs >= *gait + kSyncsIntoTheGait) {
        for (const CanFrame& out : to_send_) {
          while (sender_.send(out).status == can::SendStatus::would_block) std::this_thread::yield();
        }
        sent_at_.store(syncs);
      }
    }
  }

  can::VirtualBus listener_;
  can::VirtualBus sender_;
  const GaitStart& gait_;
  std::vector<CanFrame> to_send_;
  std::mutex mutex_;
  std::vector<CanFrame> frames_;
  std::atomic<bool> done_{false};
  std::atomic<std::uint64_t> sent_at_{0};
  std::thread thread_;
};

struct DaemonRun {
  LoopOutcome outcome;
  std::vector<CanFrame> frames;                // every frame, as the other client heard them
  // The SYNCs the hub had carried when it carried the other client's first frame: in bus order, not
  // when the other client's listener (which may lag the loop by a few SYNCs on a loaded machine) heard.
  std::optional<std::uint64_t> sent_at_sync;
  std::string events;                          // events.log
  std::array<std::optional<cia402::State>, plant::kJointCount> final_states{};
};

// SYNCs before `sent` in bus order, looking from the `heard_at`-th SYNC on (the frame went out after
// the other client had heard that many).
std::optional<std::uint64_t> syncs_before(const std::vector<CanFrame>& frames, const CanFrame& sent, std::uint64_t heard_at) {
  std::uint64_t syncs = 0;
  for (const CanFrame& f : frames) {
    if (syncs >= heard_at && can::same_frame(f, sent)) return syncs;
    if (!f.is_error() && f.id() == canopen::kCobIdSync) ++syncs;
  }
  return std::nullopt;
}

DaemonRun run_daemon(std::vector<CanFrame> to_send, std::vector<emulator::FaultSpec> faults = {}) {
  const std::optional<CanFrame> first_sent = to_send.empty() ? std::nullopt : std::optional<CanFrame>(to_send.front());
  const config::Scenario scenario =
      config::load_scenario(fs::path(LEGBENCH_SOURCE_DIR) / "scenarios/acceptance_gait.yaml");
  const config::BenchConfig bench = config::default_bench_config();
  const test::TestDirectory dir("legbench_foreign_");
  ContactFeed contact(1024);
  EmbeddedBench embedded(scenario, scenario.parameters, bench, /*lockstep=*/true, faults, &contact);
  GaitStart gait;
  OtherClient other(embedded.socket_path(), gait, std::move(to_send));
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
  LoopParts parts{master, {drives[0].get(), drives[1].get(), drives[2].get()}, loop_clock, *bus, recorder, nullptr,
                  &contact, &gait};
  LoopSettings settings;
  settings.scenario = &scenario;
  settings.bench = &bench;
  settings.gait_cycles = 1;
  settings.home_angles_rad = embedded_home_angles(scenario);
  BenchLoop loop(parts, settings);
  DaemonRun run;
  run.outcome = loop.run();
  recorder.finish();
  other.stop();
  embedded.stop();
  run.frames = other.frames();
  if (const auto heard_at = other.sent_at_sync(); heard_at && first_sent) {
    // A foreign SYNC cannot be told from the daemon's own in the bus order: the listener's count.
    run.sent_at_sync = first_sent->id() == canopen::kCobIdSync ? heard_at : syncs_before(run.frames, *first_sent, *heard_at);
  }
  run.events = test::read_file(dir.dir() / "events.log");
  for (int j = 0; j < plant::kJointCount; ++j) run.final_states[j] = drives[j]->state();
  return run;
}

// The controlwords of one drive's RPDO1s in bus order (6040h is RPDO1's last two bytes in every mode).
std::vector<std::uint16_t> controlwords(const std::vector<CanFrame>& frames, unsigned node) {
  std::vector<std::uint16_t> out;
  for (const CanFrame& f : frames) {
    if (f.is_error() || f.id() != canopen::kCobIdRpdo1Base + node || f.length() < 2) continue;
    const auto p = f.payload();
    out.push_back(static_cast<std::uint16_t>(p[p.size() - 2] | p[p.size() - 1] << 8));
  }
  return out;
}

// The safe stop of safe_stop.h as the bus carried it: after the last Enable operation every drive got
// Quick stop, then Disable voltage (0x0000) to the end; never 0x0007 (the walk down that a drive last
// heard in Operation enabled would get).
void expect_safe_stop_on_the_bus(const DaemonRun& run) {
  for (unsigned node = 1; node <= plant::kJointCount; ++node) {
    const std::vector<std::uint16_t> words = controlwords(run.frames, node);
    ASSERT_FALSE(words.empty()) << "no RPDO1 of node " << node;
    const auto quick = std::find(words.begin(), words.end(), cw::kQuickStop);
    ASSERT_NE(quick, words.end()) << "node " << node << " was never sent Quick stop";
    ASSERT_NE(quick + 1, words.end()) << "node " << node << ": nothing after the Quick stop";
    for (auto it = quick + 1; it != words.end(); ++it) {
      EXPECT_EQ(*it, cw::kDisableVoltage) << "node " << node << " after the Quick stop, RPDO1 #" << (it - words.begin());
    }
  }
}

// events.log's "RUN_TIME_S fault supervisor: TEXT" line, written in the finding's cycle (cycle x period).
std::optional<std::uint64_t> supervisor_finding_cycle(const std::string& events) {
  const double period_s = static_cast<double>(config::default_bench_config().sync_period_ms) * 1e-3;
  std::size_t start = 0;
  while (start < events.size()) {
    const std::size_t end = std::min(events.find('\n', start), events.size());
    const std::string line = events.substr(start, end - start);
    if (line.find(" fault supervisor: ") != std::string::npos) {
      return static_cast<std::uint64_t>(std::llround(std::stod(line.substr(0, line.find(' '))) / period_s));
    }
    start = end + 1;
  }
  return std::nullopt;
}

// `unheard`: a joint whose drive the daemon no longer hears (its last known state is from before).
void expect_stopped_at_once(const DaemonRun& run, StopReason reason, const std::string& text, int unheard = -1) {
  ASSERT_TRUE(run.sent_at_sync.has_value()) << "the other client never sent (the run did not reach the gait)";
  ASSERT_TRUE(run.outcome.stop.has_value()) << "no safe stop; completed=" << run.outcome.completed << "\n"
                                            << run.events;
  const Finding& f = *run.outcome.stop;
  EXPECT_EQ(f.reason, reason) << describe(f);
  EXPECT_EQ(describe(f), text);
  const std::optional<std::uint64_t> finding_cycle = supervisor_finding_cycle(run.events);
  ASSERT_TRUE(finding_cycle.has_value()) << "no supervisor finding in events.log:\n" << run.events;
  EXPECT_LE(*finding_cycle, *run.sent_at_sync + kAtOnceCycles)
      << "the stop came " << (*finding_cycle - *run.sent_at_sync) << " cycles after the frame";
  expect_safe_stop_on_the_bus(run);
  for (int j = 0; j < plant::kJointCount; ++j) {
    if (j == unheard) continue;
    EXPECT_NE(run.final_states[j], cia402::State::operation_enabled) << plant::kJointNames[j] << " left enabled";
  }
}

TEST(ForeignNode, ASecondMastersSdoWriteOf6040hIsASafeStopNamingTheDriveAndIsLogged) {
  // 601h: expedited download of 2 bytes (2Bh) to 6040h:00, value 0x0000.
  const DaemonRun run = run_daemon({frame(0x601, {0x2B, 0x40, 0x60, 0x00, 0x00, 0x00, 0x00, 0x00})});
  expect_stopped_at_once(run, StopReason::drive_left_enabled,
                         "knee drive left Operation enabled (now Switch on disabled) without the master asking: "
                         "another master on the bus?");
  EXPECT_NE(run.events.find("foreign-sdo-request: SDO request 0x601 (write 0x6040:00) to node 1"), std::string::npos)
      << run.events;
}

TEST(ForeignNode, AReplayedPreOperationalHeartbeatIsASafeStopNamingTheState) {
  const DaemonRun run = run_daemon({frame(0x701, {0x7F})});
  expect_stopped_at_once(run, StopReason::unexpected_nmt_state, "unexpected NMT state (pre-operational) from knee (node 1)");
}

TEST(ForeignNode, ASpoofedBootUpIsASafeStop) {
  const DaemonRun run = run_daemon({frame(0x702, {0x00})});
  expect_stopped_at_once(run, StopReason::unexpected_boot_up, "unexpected boot-up of ankle_pf (node 2)");
}

TEST(ForeignNode, TwoHeartbeatsOfOneNodeInOnePeriodAreADuplicateNodeId) {
  const DaemonRun run = run_daemon({frame(0x701, {0x05}), frame(0x701, {0x05})});
  expect_stopped_at_once(run, StopReason::duplicate_node,
                         "duplicate node id 1 on the bus (knee): two heartbeats within half its producer time");
}

TEST(ForeignNode, TwoTpdo1AfterOneSyncAreADuplicateNodeId) {
  // An 8-byte TPDO1 (6064h, 6077h, 6041h Operation enabled): well formed, only one too many.
  const DaemonRun run = run_daemon({frame(0x183, {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x37, 0x02})});
  expect_stopped_at_once(run, StopReason::duplicate_node, "duplicate node id 3 on the bus (ankle_ie): two TPDO1 after one SYNC");
}

TEST(ForeignNode, ATpdoOfAnotherLengthIsASafeStop) {
  const DaemonRun run = run_daemon({frame(0x181, {0x00, 0x00, 0x00, 0x00, 0x37, 0x02})});
  expect_stopped_at_once(run, StopReason::tpdo_length,
                         "knee (node 1) sent a TPDO1 of 6 bytes, 8 mapped: not the drive this daemon configured (a "
                         "duplicate node id?)");
}

TEST(ForeignNode, AnNmtCommandFromAnotherMasterIsASafeStopAndTheDriveIsStillDisabled) {
  // Enter pre-operational, node 1: the knee then takes no RPDO, so the safe stop's Disable voltage must
  // reach it by SDO.
  const DaemonRun run = run_daemon({frame(canopen::kCobIdNmt, {0x80, 0x01})});
  expect_stopped_at_once(run, StopReason::foreign_master,
                         "another master on the bus: an NMT command (enter pre-operational, node 1) that this daemon "
                         "did not send",
                         /*unheard=*/0);  // pre-operational: no TPDO1 tells its state, the SDO answer below does
  bool written = false, answered = false;
  for (const CanFrame& f : run.frames) {
    if (f.is_error() || f.length() < 4) continue;
    const auto p = f.payload();
    if (f.id() == 0x601 && p[0] == 0x2B && p[1] == 0x40 && p[2] == 0x60 && p[3] == 0x00 && p[4] == 0 && p[5] == 0) {
      written = true;
    }
    if (written && f.id() == 0x581 && p[0] == 0x60 && p[1] == 0x40 && p[2] == 0x60) answered = true;
  }
  EXPECT_TRUE(written) << "the daemon did not write 6040h := 0 to the knee by SDO";
  EXPECT_TRUE(answered) << "the knee did not confirm the write";
}

TEST(ForeignNode, ASyncFromAnotherMasterIsASafeStop) {
  const DaemonRun run = run_daemon({frame(canopen::kCobIdSync, {})});
  expect_stopped_at_once(run, StopReason::foreign_master,
                         "another master on the bus: a SYNC (080h) that this daemon did not send");
}

TEST(ForeignNode, AnRpdoFromAnotherMasterIsASafeStop) {
  const DaemonRun run = run_daemon({frame(0x202, {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x0F, 0x00})});
  expect_stopped_at_once(run, StopReason::foreign_master,
                         "another master on the bus: an RPDO (202h) to ankle_pf (node 2) that this daemon did not send");
}

TEST(ForeignNode, AHeartbeatWithTheDaemonsOwnNodeIdIsADuplicateNodeId) {
  const DaemonRun run = run_daemon({frame(0x77F, {0x05})});
  expect_stopped_at_once(run, StopReason::duplicate_node,
                         "duplicate node id 127 on the bus: a heartbeat with this daemon's own node-id");
}

TEST(ForeignNode, AnEmcyFromAnUnknownNodeIsLoggedAndTheRunGoesOn) {
  const DaemonRun run = run_daemon({frame(0x0A5, {0x00, 0x10, 0x01, 0, 0, 0, 0, 0})});  // node 37: 1000h generic
  ASSERT_TRUE(run.sent_at_sync.has_value());
  EXPECT_TRUE(run.outcome.completed) << (run.outcome.stop ? describe(*run.outcome.stop) : run.outcome.setup_error);
  EXPECT_NE(run.events.find("unknown-node-emcy: EMCY 0x1000"), std::string::npos) << run.events;
  EXPECT_NE(run.events.find("from node 37, which this master does not run"), std::string::npos) << run.events;
}

// A drive that falls silent in Operation enabled: the master still believes it enabled, and the walk
// down from there would send it Disable operation (0x0007) for ever. The safe stop sends 0x0000.
TEST(ForeignNode, ASilentDriveIsSentDisableVoltageAfterTheQuickStop) {
  const DaemonRun run = run_daemon({}, {emulator::parse_fault_spec("knee:silent@1.0")});
  ASSERT_TRUE(run.outcome.stop.has_value());
  EXPECT_EQ(run.outcome.stop->reason, StopReason::tpdo_missing) << describe(*run.outcome.stop);
  expect_safe_stop_on_the_bus(run);  // before the fix: 0x0007 (Disable operation) after the Quick stop
}

}  // namespace
}  // namespace legbench::bench
