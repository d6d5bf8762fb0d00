#pragma once
// The bench of the master's tests: a VirtualHub (pacing off), the master's VirtualBus, a lockstep
// clock, TestSlaves on their own connection, and helpers that run the master until something holds
// (bounded by a cycle count or a generous wall-time limit: a failing test ends, a passing one never
// waits on the wall clock for its result).

#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <legbench/drivers/can/virtual_bus.h>
#include <legbench/drivers/can/virtual_hub.h>
#include <legbench/drivers/master/canopen_master.h>
#include <legbench/drivers/master/drive_control.h>
#include "test_slaves.h"

namespace legbench::master::test {

using namespace std::chrono_literals;

inline std::string unique_socket_path(const std::string& tag) {
  static std::atomic<int> counter{0};
  return "/tmp/lb-master-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".sock";
}

inline can::VirtualHubOptions unpaced_hub(const std::string& tag) {
  can::VirtualHubOptions options;
  options.socket_path = unique_socket_path(tag);
  options.pacing = false;  // lockstep / CI: as fast as the hub can move frames
  return options;
}

inline cia402::DriveUnits test_units() {
  return {.increments_per_motor_turn = 4096.0, .total_ratio = 100.0, .rated_torque_Nm = 0.12, .velocity_unit_rpm = 1.0};
}

inline MasterConfig test_config(std::vector<std::uint8_t> nodes = {1, 2, 3}) {
  MasterConfig config;
  for (std::uint8_t id : nodes) {
    NodeConfig node{.node = *canopen::NodeId::from(id)};
    node.expected_vendor_id = kTestVendorId;
    node.expected_product_code = kTestProductCode;
    config.nodes.push_back(node);
  }
  return config;
}

// Events of a kind (and node, 0 = any) taken from the queue so far; the rest are kept in `seen`.
class EventLog {
 public:
  void drain(EventQueue& queue) {
    MasterEvent event;
    while (queue.pop(event)) all.push_back(event);
  }
  std::vector<MasterEvent> of(EventKind kind, std::uint8_t node = 0) const {
    std::vector<MasterEvent> out;
    for (const auto& e : all) {
      if (e.kind == kind && (node == 0 || e.node == node)) out.push_back(e);
    }
    return out;
  }
  bool has(EventKind kind, std::uint8_t node = 0) const { return !of(kind, node).empty(); }
  std::string dump() const {
    std::ostringstream out;
    for (const auto& e : all) out << e << '\n';
    return out.str();
  }
  std::vector<MasterEvent> all;
};

class MasterBench {
 public:
  // `master_bus`: what the master sends through, given its connection to the hub (a test's wrapper that
  // refuses some frames, as a full transmit queue does); none: the connection itself.
  using BusWrapper = std::function<std::unique_ptr<can::Bus>(can::Bus&)>;
  explicit MasterBench(MasterConfig config = test_config(), TestSlaveOptions slaves = {}, bool with_slaves = true,
                       const BusWrapper& master_bus = {})
      : hub_(unpaced_hub("hub")) {
    hub_.start();
    bus_ = std::make_unique<can::VirtualBus>(hub_.socket_path());
    if (master_bus) wrapped_bus_ = master_bus(*bus_);
    master_ = std::make_unique<CanopenMaster>(wrapped_bus_ ? *wrapped_bus_ : *bus_, clock_, std::move(config));
    if (with_slaves) slaves_ = std::make_unique<TestSlaves>(hub_.socket_path(), std::move(slaves));
    wait_for_clients(with_slaves ? 2 : 1);
  }

  // The hub accepts connections on its own thread: a frame sent before it took a client in is not
  // delivered to that client. Setup only; nothing asserts how long it takes.
  void wait_for_clients(std::size_t count) {
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (hub_.stats().clients < count && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(1ms);
    }
    ASSERT_GE(hub_.stats().clients, count);
  }

  CanopenMaster& master() { return *master_; }
  TestSlaves& slaves() { return *slaves_; }
  LockstepBusClock& clock() { return clock_; }
  can::VirtualHub& hub() { return hub_; }
  EventLog& log() {
    log_.drain(master_->events());
    return log_;
  }

  // service() until `condition` holds, waiting on the bus between rounds; no SYNC (nothing advances
  // virtual time). False after the wall-time limit.
  bool serve_until(const std::function<bool()>& condition, std::chrono::milliseconds limit = 5000ms) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    for (;;) {
      master_->service();
      log();
      if (condition()) return true;
      if (std::chrono::steady_clock::now() > deadline) return false;
      pollfd fd{bus_->poll_fd(), POLLIN, 0};
      ::poll(&fd, 1, 10);
    }
  }

  // Lockstep cycles (each followed by `each`, e.g. the drives' update) until `condition` holds.
  bool cycle_until(const std::function<bool()>& condition, int max_cycles = 2000,
                   const std::function<void()>& each = {}) {
    for (int i = 0; i < max_cycles; ++i) {
      if (each) each();
      master_->lockstep_cycle();
      log();
      if (condition()) return true;
    }
    return false;
  }

  // Reset communication, wait for every boot-up, configure every node, start them all.
  void bring_up() {
    master_->reset_communication_all();
    ASSERT_TRUE(serve_until([this] {
      for (const auto& node : master_->nodes()) {
        if (master_->status(node.node).setup != NodeSetup::booted) return false;
      }
      return true;
    })) << log().dump();
    ASSERT_TRUE(master_->configure_all());
    ASSERT_TRUE(cycle_until([this] { return master_->all_configured(); })) << log().dump();
    master_->start_all();
  }

 private:
  can::VirtualHub hub_;
  std::unique_ptr<can::VirtualBus> bus_;
  std::unique_ptr<can::Bus> wrapped_bus_;
  LockstepBusClock clock_;
  std::unique_ptr<CanopenMaster> master_;
  std::unique_ptr<TestSlaves> slaves_;
  EventLog log_;
};

}  // namespace legbench::master::test
