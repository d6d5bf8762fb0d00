#pragma once
// TestSlaves: small but real CANopen / CiA 402 slaves for the master's tests, built from the codecs
// (SdoServer over an in-test object dictionary, NMT, heartbeat, EMCY, the CiA 402 drive state
// machine), several nodes on one VirtualBus connection, served by one thread. An ideal drive: in csp
// the position actual value is the target position of the last RPDO1 (csv integrates the velocity,
// in increments per cycle); homing method 37 sets it to 30B0h. Time is the SYNC count: heartbeats go
//
// Fault injection (thread-safe): inject_fault (EMCY + Fault; persistent or cleared by a reset),
// silent (the node sends nothing), heartbeat_silent, refuse_mode (6061h keeps the old mode), late_tpdo1
// (TPDO1s one SYNC late).
// The SYNC path allocates nothing, so that the master's no-allocation test can run with it.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <legbench/drivers/can/virtual_bus.h>
#include <legbench/drivers/canopen/emcy.h>
#include <legbench/drivers/canopen/heartbeat.h>
#include <legbench/drivers/canopen/nmt.h>
#include <legbench/drivers/canopen/pdo.h>
#include <legbench/drivers/canopen/sdo_server.h>
#include <legbench/drivers/canopen/sync.h>
#include <legbench/drivers/cia402/default_pdos.h>
#include <legbench/drivers/cia402/homing.h>
#include <legbench/drivers/cia402/modes.h>
#include <legbench/drivers/cia402/objects.h>
#include <legbench/drivers/cia402/state_machine.h>

namespace legbench::master::test {

using canopen::AbortCode;
using canopen::ObjectAddress;
using canopen::Result;
using Bytes = std::vector<std::uint8_t>;

inline constexpr std::uint32_t kTestVendorId = 0x000000FB;  // maxon motor ag
inline constexpr std::uint32_t kTestProductCode = 0x63500000;

// The object dictionary of one test drive: every object the master writes or reads, with its size.
class TestDictionary : public canopen::SdoObjectAccess {
 public:
  TestDictionary() {
    namespace o = cia402::object;
    put({canopen::od::kDeviceType, 0}, canopen::to_le_bytes<std::uint32_t>(0x00020192), true);
    put({canopen::od::kIdentity, 1}, canopen::to_le_bytes<std::uint32_t>(kTestVendorId), true);
    put({canopen::od::kIdentity, 2}, canopen::to_le_bytes<std::uint32_t>(kTestProductCode), true);
    put({canopen::od::kProducerHeartbeatTime, 0}, canopen::to_le_bytes<std::uint16_t>(0));
    for (std::uint16_t n = 0; n < 4; ++n) {
      for (std::uint16_t base : {canopen::od::kRpdoCommunicationBase, canopen::od::kTpdoCommunicationBase}) {
        put({static_cast<std::uint16_t>(base + n), 1}, canopen::to_le_bytes<std::uint32_t>(0));
        put({static_cast<std::uint16_t>(base + n), 2}, canopen::to_le_bytes<std::uint8_t>(0));
      }
      for (std::uint16_t base : {canopen::od::kRpdoMappingBase, canopen::od::kTpdoMappingBase}) {
        put({static_cast<std::uint16_t>(base + n), 0}, canopen::to_le_bytes<std::uint8_t>(0));
        for (std::uint8_t sub = 1; sub <= 8; ++sub) {
          put({static_cast<std::uint16_t>(base + n), sub}, canopen::to_le_bytes<std::uint32_t>(0));
        }
      }
    }
    const cia402::ObjectEntry entries[] = {o::kModesOfOperation, o::kInterpolationTimePeriodValue,
                                           o::kInterpolationTimeIndex, o::kFollowingErrorWindow, o::kMaxTorque,
                                           o::kMaxMotorSpeed, o::kQuickStopOptionCode, o::kHomingMethod,
                                           cia402::epos4::kHomePosition, cia402::epos4::kMotorOutputCurrentLimit};
    for (const auto& entry : entries) put(entry.address, Bytes(cia402::size_in_bytes(entry.type), 0));
    put(o::kModesOfOperationDisplay.address, Bytes(1, 0), true);
  }

  Result<Bytes, AbortCode> read(ObjectAddress object) override {
    std::lock_guard lock(mutex_);
    const auto it = entries_.find(object);
    if (it == entries_.end()) return canopen::fail(AbortCode::object_does_not_exist);
    return it->second.value;
  }
  Result<void, AbortCode> write(ObjectAddress object, std::span<const std::uint8_t> data) override {
    std::lock_guard lock(mutex_);
    const auto it = entries_.find(object);
    if (it == entries_.end()) return canopen::fail(AbortCode::object_does_not_exist);
    if (it->second.read_only) return canopen::fail(AbortCode::write_of_read_only);
    if (data.size() != it->second.value.size()) return canopen::fail(AbortCode::length_mismatch);
    std::copy(data.begin(), data.end(), it->second.value.begin());
    if (on_write) on_write(object);
    return {};
  }

  // For the slave and the tests (any thread).
  template <canopen::CanopenInteger T>
  T value(ObjectAddress object) {
    std::lock_guard lock(mutex_);
    const auto& bytes = entries_.at(object).value;
    return canopen::from_le_bytes<T>(std::span<const std::uint8_t, sizeof(T)>(bytes.data(), sizeof(T)));
  }
  template <canopen::CanopenInteger T>
  void set(ObjectAddress object, T value) {
    std::lock_guard lock(mutex_);
    const auto bytes = canopen::to_le_bytes(value);
    entries_.at(object).value.assign(bytes.begin(), bytes.end());
  }
  std::function<void(ObjectAddress)> on_write;  // called with the lock held

 private:
  struct Entry {
    Bytes value;
    bool read_only = false;
  };
  template <std::size_t N>
  void put(ObjectAddress object, const std::array<std::uint8_t, N>& bytes, bool read_only = false) {
    entries_[object] = {Bytes(bytes.begin(), bytes.end()), read_only};
  }
  void put(ObjectAddress object, Bytes bytes, bool read_only = false) { entries_[object] = {std::move(bytes), read_only}; }

  std::mutex mutex_;
  std::map<ObjectAddress, Entry> entries_;
};

struct TestSlaveOptions {
  std::vector<std::uint8_t> nodes{1, 2, 3};
  std::chrono::nanoseconds sync_period = std::chrono::milliseconds(2);
  std::int32_t initial_position = 12345;
};

class TestSlaves {
 public:
  struct Node {
    explicit Node(std::uint8_t id)
        : node(*canopen::NodeId::from(id)), sdo(node, dictionary) {}
    canopen::NodeId node;
    TestDictionary dictionary;
    canopen::SdoServer sdo;
    canopen::NmtState nmt = canopen::NmtState::pre_operational;
    cia402::DriveStateMachine drive{};
    canopen::PdoMapping rpdo1 = cia402::default_pdos::kRpdo1Mapping;  // re-read when 1600h:00 is written
    std::atomic<bool> rpdo1_dirty{false};
    std::array<std::int64_t, canopen::kPdoMaxEntries> rpdo1_values{};
    bool rpdo1_received = false;
    std::int32_t position = 0;
    std::int16_t torque = 0;
    std::uint64_t syncs_since_start = 0;
    bool homing_done = false;
    std::uint16_t previous_controlword = 0;
    bool fault_present = false;
    // Fault injection and observation (test thread).
    std::atomic<std::uint16_t> inject_emcy{0};
    std::atomic<bool> inject_persistent{false};
    std::atomic<bool> silent{false};
    std::atomic<bool> heartbeat_silent{false};
    std::atomic<bool> refuse_mode{false};
    // The next late_tpdo1 TPDO1s each go out one SYNC late (a host that stalled the node's answers).
    std::atomic<int> late_tpdo1{0};
    std::optional<can::CanFrame> held_tpdo1{};
    std::atomic<std::uint32_t> rpdos_received{0};
    std::atomic<std::int32_t> last_target_position{0};
    std::atomic<std::int32_t> last_target_velocity{0};
    std::atomic<std::int16_t> last_target_torque{0};
    std::atomic<std::int16_t> last_torque_offset{0};
    std::atomic<std::uint16_t> last_controlword{0};
    std::atomic<std::int32_t> position_seen{0};
    std::atomic<bool> target_ever_differed{false};  // a target position other than the actual before enabled
  };

  TestSlaves(const std::string& socket_path, TestSlaveOptions options = {})
      : bus_(socket_path), options_(std::move(options)) {
    for (std::uint8_t id : options_.nodes) {
      auto node = std::make_unique<Node>(id);
      node->position = options_.initial_position;
      Node* raw = node.get();
      node->dictionary.on_write = [raw](ObjectAddress object) {
        if (object.index == canopen::od::kRpdoMappingBase && object.sub == 0) raw->rpdo1_dirty = true;
      };
      nodes_.push_back(std::move(node));
    }
    thread_ = std::thread([this] { run(); });
  }
  ~TestSlaves() {
    stop_ = true;
    thread_.join();
  }

  Node& node(std::uint8_t id) {
    for (auto& n : nodes_) {
      if (n->node.value() == id) return *n;
    }
    throw std::out_of_range("no test slave with that node-id");
  }
  std::uint64_t syncs() const { return syncs_; }

 private:
  void run() {
    while (!stop_) {
      can::CanFrame frame;
      if (!bus_.receive(frame, std::chrono::milliseconds(5)).ok()) continue;
      handle(frame);
    }
  }

  void send(Node& node, const can::CanFrame& frame) {
    if (node.silent) return;
    for (int attempt = 0; attempt < 1000 && bus_.send(frame).status == can::SendStatus::would_block; ++attempt) {
      std::this_thread::yield();
    }
  }

  void handle(const can::CanFrame& frame) {
    if (frame.is_error()) return;
    const canopen::CobIdInfo info = canopen::classify(frame);
    if (info.function == canopen::CobFunction::nmt) {
      const auto request = canopen::decode_nmt(frame);
      if (!request) return;
      for (auto& node : nodes_) {
        if (request->addresses(node->node)) on_nmt(*node, request->command);
      }
      return;
    }
    if (info.function == canopen::CobFunction::sync) {
      ++syncs_;
      for (auto& node : nodes_) on_sync(*node);
      return;
    }
    for (auto& node : nodes_) {
      if (node->node.value() != info.node) continue;
      if (info.function == canopen::CobFunction::sdo_rx) {
        if (node->silent) return;
        const auto now = std::chrono::nanoseconds(syncs_ * options_.sync_period.count());
        if (auto answer = node->sdo.on_frame(frame, now)) {
          after_sdo(*node);
          send(*node, *answer);
        }
      } else if (info.function == canopen::CobFunction::rpdo1 && node->nmt == canopen::NmtState::operational) {
        const auto values = node->rpdo1.unpack(frame);
        if (!values) return;
        std::copy(values->span().begin(), values->span().end(), node->rpdo1_values.begin());
        node->rpdo1_received = true;
        ++node->rpdos_received;
      }
    }
  }

  // 6061h follows 6060h (unless refused); a new RPDO1 mapping is taken when its count is written.
  void after_sdo(Node& node) {
    if (!node.refuse_mode) {
      node.dictionary.set(cia402::object::kModesOfOperationDisplay.address,
                          node.dictionary.value<std::int8_t>(cia402::object::kModesOfOperation.address));
    }
    if (node.rpdo1_dirty.exchange(false)) {
      const auto count = node.dictionary.value<std::uint8_t>({canopen::od::kRpdoMappingBase, 0});
      std::vector<canopen::PdoEntry> entries;
      for (std::uint8_t sub = 1; sub <= count; ++sub) {
        const auto raw = canopen::PdoMappingEntry::from_u32(node.dictionary.value<std::uint32_t>({canopen::od::kRpdoMappingBase, sub}));
        entries.push_back({raw.object, type_of(raw)});
      }
      if (auto mapping = canopen::PdoMapping::from_entries(entries)) node.rpdo1 = *mapping;
    }
  }

  static canopen::PdoValueType type_of(const canopen::PdoMappingEntry& entry) {
    namespace o = cia402::object;
    if (entry.object == o::kControlword.address || entry.object == o::kMaxTorque.address) return canopen::PdoValueType::u16;
    switch (entry.bit_length) {
      case 8: return canopen::PdoValueType::i8;
      case 16: return canopen::PdoValueType::i16;
      default: return canopen::PdoValueType::i32;
    }
  }

  void on_nmt(Node& node, canopen::NmtCommand command) {
    const canopen::NmtState next = canopen::apply(command, node.nmt);
    if (next == canopen::NmtState::boot_up) {
      send(node, canopen::encode_boot_up(node.node));
      node.nmt = canopen::after_boot_up();
    } else {
      node.nmt = next;
    }
    if (command == canopen::NmtCommand::start_remote_node) node.syncs_since_start = 0;
  }

  std::int64_t rpdo(const Node& node, const cia402::ObjectEntry& entry, std::int64_t fallback) const {
    const auto entries = node.rpdo1.entries();
    for (std::size_t i = 0; i < entries.size(); ++i) {
      if (entries[i].object == entry.address) return node.rpdo1_values[i];
    }
    return fallback;
  }

  void on_sync(Node& node) {
    namespace o = cia402::object;
    namespace sw = cia402::statusword;
    const std::uint16_t heartbeat_ms = node.dictionary.value<std::uint16_t>({canopen::od::kProducerHeartbeatTime, 0});
    const auto every = static_cast<std::uint64_t>(std::chrono::milliseconds(heartbeat_ms) / options_.sync_period);
    if (every > 0 && syncs_ % every == 0 && !node.heartbeat_silent) send(node, canopen::encode_heartbeat(node.node, node.nmt));
    if (node.nmt != canopen::NmtState::operational) return;
    ++node.syncs_since_start;

    if (const std::uint16_t code = node.inject_emcy.exchange(0); code != 0) {
      node.fault_present = true;
      send(node, canopen::encode_emcy({.node = node.node, .error_code = code,
                                       .error_register = canopen::kErrorRegisterGeneric}));
    }
    const auto controlword = static_cast<std::uint16_t>(rpdo(node, o::kControlword, 0));
    const cia402::State before = node.drive.state;
    cia402::DriveEvents events;
    events.fault = node.fault_present;
    node.drive.step(node.rpdo1_received ? controlword : node.drive.last_controlword, events);
    if (before == cia402::State::fault_reaction_active && !node.inject_persistent) node.fault_present = false;
    if (node.drive.state == cia402::State::not_ready_to_switch_on) node.drive.step(0, events);  // initialised

    const auto mode = node.dictionary.value<std::int8_t>(o::kModesOfOperationDisplay.address);
    const bool enabled = node.drive.state == cia402::State::operation_enabled;
    if (node.rpdo1_received) {
      const auto target = static_cast<std::int32_t>(rpdo(node, o::kTargetPosition, node.position));
      node.last_target_position = target;
      node.last_target_velocity = static_cast<std::int32_t>(rpdo(node, o::kTargetVelocity, 0));
      node.last_target_torque = static_cast<std::int16_t>(rpdo(node, o::kTargetTorque, 0));
      node.last_torque_offset = static_cast<std::int16_t>(rpdo(node, o::kTorqueOffset, 0));
      node.last_controlword = controlword;
      if (!enabled && node.drive.state != cia402::State::operation_enabled && target != node.position &&
          mode == static_cast<std::int8_t>(cia402::Mode::cyclic_sync_position)) {
        node.target_ever_differed = true;
      }
      if (enabled && mode == static_cast<std::int8_t>(cia402::Mode::cyclic_sync_position)) node.position = target;
      if (enabled && mode == static_cast<std::int8_t>(cia402::Mode::cyclic_sync_velocity)) {
        node.position += node.last_target_velocity;
      }
      node.torque = node.last_torque_offset;
      if (mode == static_cast<std::int8_t>(cia402::Mode::cyclic_sync_torque)) node.torque = node.last_target_torque;
      const bool start_edge = (controlword & cia402::controlword::kHomingOperationStartBit) != 0 &&
                              (node.previous_controlword & cia402::controlword::kHomingOperationStartBit) == 0;
      if (enabled && mode == static_cast<std::int8_t>(cia402::Mode::homing) && start_edge) {
        node.position = node.dictionary.value<std::int32_t>(cia402::epos4::kHomePosition.address);
        node.homing_done = true;
      }
      node.previous_controlword = controlword;
    }
    node.position_seen = node.position;
    std::uint16_t other = sw::kVoltageEnabledBit | sw::kRemoteBit;
    if (mode == static_cast<std::int8_t>(cia402::Mode::homing) && node.homing_done) {
      other |= sw::kHomingAttainedBit | sw::kTargetReachedBit;
    }
    const auto statusword = node.drive.statusword(other);
    const auto tpdo1 = cia402::default_pdos::kTpdo1Mapping.pack({node.position, node.torque, statusword});
    const can::CanFrame tpdo1_frame =
        can::CanFrame::data(canopen::kCobIdTpdo1Base + node.node.value(), can::IdFormat::standard, tpdo1->span());
    if (node.late_tpdo1 > 0) {
      // A late answer: held back, it goes out after the next SYNC, before that SYNC's own.
      --node.late_tpdo1;
      if (node.held_tpdo1) send(node, *node.held_tpdo1);
      node.held_tpdo1 = tpdo1_frame;
    } else {
      if (node.held_tpdo1) send(node, *std::exchange(node.held_tpdo1, std::nullopt));
      send(node, tpdo1_frame);
    }
    if (node.syncs_since_start % cia402::default_pdos::kTpdo2EveryNthSync == 0) {
      const auto tpdo2 = cia402::default_pdos::kTpdo2Mapping.pack(
          {static_cast<std::int64_t>(node.position / 2), static_cast<std::int64_t>(node.syncs_since_start)});
      send(node, can::CanFrame::data(canopen::kCobIdTpdo2Base + node.node.value(), can::IdFormat::standard, tpdo2->span()));
    }
  }

  can::VirtualBus bus_;
  TestSlaveOptions options_;
  std::vector<std::unique_ptr<Node>> nodes_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> syncs_{0};
  std::thread thread_;
};

}  // namespace legbench::master::test
