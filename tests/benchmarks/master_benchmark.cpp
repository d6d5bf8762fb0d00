// The CANopen master's costs per cycle: encoding and decoding every PDO of three drives (RPDO1 x 3,
// TPDO1 x 3, TPDO2 x 3: a cycle in which TPDO2 is due), the master's own cycle work with no frames
// pending (service() + RPDO packing and sending to the virtual hub), the CiA 402 drive update of
// three drives, and a whole lockstep cycle against three test slaves over the hub (round trip).

#include <benchmark/benchmark.h>
#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <legbench/drivers/can/virtual_bus.h>
#include <legbench/drivers/can/virtual_hub.h>
#include <legbench/drivers/cia402/default_pdos.h>
#include <legbench/drivers/master/canopen_master.h>
#include <legbench/drivers/master/drive_control.h>
#include "tests/drivers/master/test_slaves.h"

namespace {

using namespace std::chrono_literals;
using legbench::can::CanFrame;
using legbench::can::IdFormat;
namespace canopen = legbench::canopen;
namespace cia402 = legbench::cia402;
namespace master = legbench::master;
namespace dp = legbench::cia402::default_pdos;

void BM_MasterPdoEncodeDecodeThreeDrives(benchmark::State& state) {
  std::array<CanFrame, 3> tpdo1;
  std::array<CanFrame, 3> tpdo2;
  for (std::uint32_t n = 0; n < 3; ++n) {
    tpdo1[n] = CanFrame::data(0x181 + n, IdFormat::standard, dp::kTpdo1Mapping.pack({123456 + n, -250, 0x1637})->span());
    tpdo2[n] = CanFrame::data(0x281 + n, IdFormat::standard, dp::kTpdo2Mapping.pack({-3000, 1500})->span());
  }
  std::array<std::int64_t, 3> rpdo{100000, 321, 0x000F};
  std::int64_t sink = 0;
  for (auto _ : state) {
    for (std::uint32_t n = 0; n < 3; ++n) {
      rpdo[0] += 1;
      const auto payload = dp::kRpdo1Mapping.pack(rpdo);
      const CanFrame out = CanFrame::data(0x201 + n, IdFormat::standard, payload->span());
      benchmark::DoNotOptimize(out);
      const auto v1 = dp::kTpdo1Mapping.unpack(tpdo1[n]);
      const auto v2 = dp::kTpdo2Mapping.unpack(tpdo2[n]);
      sink += (*v1)[0] + (*v2)[1];
    }
  }
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(state.iterations() * 9);  // PDOs
}
BENCHMARK(BM_MasterPdoEncodeDecodeThreeDrives);

// A hub, the master and three test slaves, brought up to Operation enabled.
class Rig {
 public:
  static legbench::can::VirtualHubOptions hub_options() {
    legbench::can::VirtualHubOptions options;
    options.socket_path = "/tmp/lb-bench-master-" + std::to_string(::getpid()) + ".sock";
    options.pacing = false;
    return options;
  }
  Rig() : hub_(hub_options()) {
    hub_.start();
    bus_ = std::make_unique<legbench::can::VirtualBus>(hub_.socket_path());
    master::MasterConfig config;
    for (std::uint8_t id : {1, 2, 3}) config.nodes.push_back({.node = *canopen::NodeId::from(id)});
    master_ = std::make_unique<master::CanopenMaster>(*bus_, clock_, config);
    slaves_ = std::make_unique<master::test::TestSlaves>(hub_.socket_path());
    while (hub_.stats().clients < 2) std::this_thread::sleep_for(1ms);
    master_->reset_communication_all();
    for (int i = 0; i < 5000 && !all_booted(); ++i) {
      master_->service();
      pollfd fd{bus_->poll_fd(), POLLIN, 0};
      ::poll(&fd, 1, 1);
    }
    (void)master_->configure_all();
    for (int i = 0; i < 1000 && !master_->all_configured(); ++i) master_->lockstep_cycle();
    master_->start_all();
    const cia402::DriveUnits units{.increments_per_motor_turn = 4096, .total_ratio = 100, .rated_torque_Nm = 0.12};
    for (std::uint8_t id : {1, 2, 3}) {
      drives_.push_back(std::make_unique<master::Cia402Drive>(*master_, *canopen::NodeId::from(id),
                                                              master::DriveConfig{.units = units}));
      drives_.back()->enable();
    }
    for (int k = 0; k < 50; ++k) cycle(k);
    ok_ = master_->all_configured() && drives_[2]->enabled();
  }
  bool all_booted() const {
    for (std::uint8_t id : {1, 2, 3}) {
      if (master_->status(*canopen::NodeId::from(id)).setup != master::NodeSetup::booted) return false;
    }
    return true;
  }
  void update_drives(int k) {
    for (auto& d : drives_) {
      d->update();
      d->set_position(0.1 * std::sin(k * 0.01), 0.5);
    }
  }
  void cycle(int k) {
    update_drives(k);
    master_->lockstep_cycle();
  }
  bool ok() const { return ok_; }
  master::CanopenMaster& master() { return *master_; }

 private:
  legbench::can::VirtualHub hub_;
  std::unique_ptr<legbench::can::VirtualBus> bus_;
  master::LockstepBusClock clock_;
  std::unique_ptr<master::CanopenMaster> master_;
  std::unique_ptr<master::test::TestSlaves> slaves_;
  std::vector<std::unique_ptr<master::Cia402Drive>> drives_;
  bool ok_ = false;
};

void BM_MasterServiceAndRpdosNoFramesPending(benchmark::State& state) {
  Rig rig;
  if (!rig.ok()) {
    state.SkipWithError("bring-up failed");
    return;
  }
  for (auto _ : state) {
    rig.master().service();     // nothing waiting: one non-blocking receive, timers, SDO queues
    rig.master().send_rpdos();  // pack and send three RPDO1
  }
}
BENCHMARK(BM_MasterServiceAndRpdosNoFramesPending);

void BM_MasterDriveUpdateThreeDrives(benchmark::State& state) {
  Rig rig;
  if (!rig.ok()) {
    state.SkipWithError("bring-up failed");
    return;
  }
  int k = 0;
  for (auto _ : state) rig.update_drives(++k);
}
BENCHMARK(BM_MasterDriveUpdateThreeDrives);

void BM_MasterLockstepCycleThreeSlaves(benchmark::State& state) {
  Rig rig;
  if (!rig.ok()) {
    state.SkipWithError("bring-up failed");
    return;
  }
  int k = 0;
  for (auto _ : state) rig.cycle(++k);
}
BENCHMARK(BM_MasterLockstepCycleThreeSlaves)->UseRealTime();

}  // namespace
