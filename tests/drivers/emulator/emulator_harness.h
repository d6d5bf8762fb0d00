#pragma once
// A master's side of the wire for the emulator tests, by frames only: SDO through a real
// canopen::SdoClient, NMT, SYNC and RPDOs encoded with the codecs, every frame the emulator answers kept
// in `sent` (in order). The node is either one EmulatedDrive or a DriveEmulator of three; time is virtual
// and advanced by the test.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <variant>
#include <vector>

#include <legbench/bench/config/drive_data.h>
#include <legbench/bench/config/drive_data_units.h>
#include <legbench/drivers/canopen/emcy.h>
#include <legbench/drivers/canopen/nmt.h>
#include <legbench/drivers/canopen/pdo.h>
#include <legbench/drivers/canopen/sdo_client.h>
#include <legbench/drivers/canopen/sync.h>
#include <legbench/drivers/cia402/default_pdos.h>
#include <legbench/drivers/emulator/drive_emulator.h>
#include <legbench/drivers/emulator/emulated_drive.h>

namespace legbench::emulator::test {

using canopen::AbortCode;
using canopen::CanFrame;
using canopen::NodeId;
using canopen::ObjectAddress;
using std::chrono::nanoseconds;
using namespace std::chrono_literals;

// What an SDO transfer ended with: the uploaded bytes (empty for a download), or the abort code.
struct SdoOutcome {
  bool ok = false;
  std::vector<std::uint8_t> data;
  AbortCode abort = AbortCode::general_error;
};

class Wire {
 public:
  // deliver: hands one frame to the node(s) at `now` and collects their answers.
  using Deliver = std::function<void(const CanFrame&, nanoseconds, FrameList&)>;
  using Tick = std::function<void(nanoseconds, FrameList&)>;
  Wire(Deliver deliver, Tick tick) : deliver_(std::move(deliver)), tick_(std::move(tick)) {}

  nanoseconds now{0};
  std::vector<CanFrame> sent;  // everything the node(s) answered, in order

  void send(const CanFrame& frame) {
    FrameList out;
    deliver_(frame, now, out);
    collect(out);
  }
  void advance(nanoseconds dt) {
    now += dt;
    FrameList out;
    tick_(now, out);
    collect(out);
  }
  std::vector<CanFrame> take() { return std::exchange(sent, {}); }

  SdoOutcome download(NodeId node, ObjectAddress object, std::span<const std::uint8_t> data) {
    canopen::SdoClient client(node);
    auto first = client.start_download(object, data, now);
    return run(client, *first);
  }
  template <canopen::CanopenInteger T>
  SdoOutcome write(NodeId node, ObjectAddress object, T value) {
    const auto bytes = canopen::to_le_bytes(value);
    return download(node, object, bytes);
  }
  SdoOutcome upload(NodeId node, ObjectAddress object) {
    canopen::SdoClient client(node);
    auto first = client.start_upload(object, now);
    return run(client, *first);
  }
  template <canopen::CanopenInteger T>
  T read(NodeId node, ObjectAddress object) {
    const SdoOutcome outcome = upload(node, object);
    EXPECT_TRUE(outcome.ok) << "upload of " << object << " aborted: " << canopen::describe(outcome.abort);
    if (!outcome.ok || outcome.data.size() != sizeof(T)) return T{};
    return canopen::from_le_bytes<T>(std::span<const std::uint8_t, sizeof(T)>(outcome.data.data(), sizeof(T)));
  }

  // The CiA 301 procedure for legbench's PDOs, every write through the SDO client; all must succeed.
  void configure_default_pdos(NodeId node) {
    for (const canopen::SdoWrite& w : cia402::default_pdos::pdo_configuration(node)) {
      const SdoOutcome outcome = download(node, w.object, w.data.span());
      ASSERT_TRUE(outcome.ok) << w << " aborted: " << canopen::describe(outcome.abort);
    }
  }
  void nmt(canopen::NmtCommand command, NodeId node) { send(canopen::encode_nmt(command, node)); }
  void nmt_all(canopen::NmtCommand command) { send(canopen::encode_nmt_all(command)); }
  void sync() { send(canopen::encode_sync()); }
  // RPDO1 of the default mapping: target position, torque offset, controlword.
  void rpdo1(NodeId node, std::int32_t target, std::int16_t torque_offset, std::uint16_t controlword) {
    const auto payload = cia402::default_pdos::kRpdo1Mapping.pack({target, torque_offset, controlword});
    send(CanFrame::data(canopen::kCobIdRpdo1Base + node.value(), can::IdFormat::standard, payload->span()));
  }

  // Frames of `sent` on one identifier.
  std::vector<CanFrame> on_id(std::uint32_t id) const {
    std::vector<CanFrame> frames;
    for (const CanFrame& f : sent) {
      if (f.id() == id) frames.push_back(f);
    }
    return frames;
  }
  std::vector<canopen::EmcyMessage> emcys(NodeId node) const {
    std::vector<canopen::EmcyMessage> messages;
    for (const CanFrame& f : on_id(canopen::kCobIdEmcyBase + node.value())) {
      if (auto m = canopen::decode_emcy(f)) messages.push_back(*m);
    }
    return messages;
  }

 private:
  void collect(const FrameList& out) {
    for (const CanFrame& f : out.frames()) sent.push_back(f);
  }
  SdoOutcome run(canopen::SdoClient& client, CanFrame request) {
    for (int guard = 0; guard < 10000; ++guard) {
      FrameList out;
      deliver_(request, now, out);
      collect(out);  // SDO responses too, and whatever else the request caused (an EMCY)
      std::optional<CanFrame> next;
      for (const CanFrame& f : out.frames()) {
        const canopen::SdoClientEvent event = client.on_frame(f, now);
        if (const auto* s = std::get_if<canopen::SdoSend>(&event)) next = s->frame;
        if (const auto* c = std::get_if<canopen::SdoCompleted>(&event)) return {true, c->data, {}};
        if (const auto* a = std::get_if<canopen::SdoAborted>(&event)) return {false, {}, a->code};
      }
      if (!next) return {false, {}, AbortCode::protocol_timed_out};  // no answer at all
      request = *next;
    }
    return {false, {}, AbortCode::general_error};
  }

  Deliver deliver_;
  Tick tick_;
};

// One EmulatedDrive without physics, on a Wire.
struct SingleDrive {
  explicit SingleDrive(NodeId node = 5)
      : drive(EmulatedDriveConfig{.node = node,
                                  .units = config::drive_units(config::default_drive_data()[0]),
                                  .rated_current_mA = 4260,
                                  .max_motor_speed = 8000,
                                  .following_error = {},
                                  .interpolation_period = std::chrono::milliseconds(2)},
              nullptr),
        wire([this](const CanFrame& f, nanoseconds now, FrameList& out) {
               if (drive.is_sync(f)) {
                 (void)drive.sync_begin(now, out);
                 drive.sync_end(AxisFeedback{}, now, out);
               } else {
                 drive.on_frame(f, now, out);
               }
             },
             [this](nanoseconds now, FrameList& out) { drive.on_time(now, out); }) {
    FrameList out;
    drive.start(wire.now, out);
    for (const CanFrame& f : out.frames()) wire.sent.push_back(f);
  }
  EmulatedDrive drive;
  Wire wire;
};

inline EmulatorOptions lockstep_options() {
  EmulatorOptions options;
  options.lockstep = true;
  return options;
}

// The three drives on the default leg (fixed hip, no ground), on a Wire.
struct ThreeDrives {
  // hip_source: another hip motion than the fixed one (referenced; it must outlive this).
  explicit ThreeDrives(EmulatorOptions options = lockstep_options(),
                       plant::JointVector start_q = plant::JointVector(0.3, 0.0, 0.0),
                       const plant::HipMotionSource* hip_source = nullptr)
      : emulator(plant::LegParameters{}, config::default_drive_data(), hip_source != nullptr ? *hip_source : hip,
                 with_start(std::move(options), start_q)),
        wire([this](const CanFrame& f, nanoseconds now, FrameList& out) { emulator.on_frame(f, now, out); },
             [this](nanoseconds now, FrameList& out) { emulator.on_time(now, out); }) {
    FrameList out;
    emulator.start(wire.now, out);
    for (const CanFrame& f : out.frames()) wire.sent.push_back(f);
  }
  static EmulatorOptions with_start(EmulatorOptions options, const plant::JointVector& q) {
    options.start_q = q;
    return options;
  }

  // Default PDOs on every node, operational, and each drive walked to Operation enabled in csp with its
  // target at its actual position (RPDO1 per SYNC). Returns with the drives enabled.
  void bring_up(cia402::Mode mode = cia402::Mode::cyclic_sync_position) {
    for (int i = 0; i < kAxisCount; ++i) {
      const NodeId node = emulator.options().nodes[static_cast<std::size_t>(i)];
      wire.configure_default_pdos(node);
      ASSERT_TRUE(wire.write(node, cia402::object::kModesOfOperation.address, static_cast<std::int8_t>(mode)).ok);
    }
    wire.nmt_all(canopen::NmtCommand::start_remote_node);
    for (const std::uint16_t cw : {cia402::controlword::kShutdown, cia402::controlword::kSwitchOn,
                                   cia402::controlword::kEnableOperation}) {
      cycle(cw);
    }
    for (int i = 0; i < kAxisCount; ++i) ASSERT_EQ(emulator.drive(i).state(), cia402::State::operation_enabled);
  }
  // One cycle: RPDO1 to each drive holding its position (or `targets`), then SYNC.
  void cycle(std::uint16_t controlword, std::optional<std::array<std::int32_t, kAxisCount>> targets = std::nullopt) {
    for (int i = 0; i < kAxisCount; ++i) {
      const NodeId node = emulator.options().nodes[static_cast<std::size_t>(i)];
      const std::int32_t target = targets ? (*targets)[static_cast<std::size_t>(i)]
                                          : static_cast<std::int32_t>(emulator.drive(i).objects().get(
                                                cia402::object::kPositionActualValue.address));
      wire.rpdo1(node, target, 0, controlword);
    }
    wire.sync();
    wire.now = emulator.virtual_time();
    wire.advance(nanoseconds::zero());  // on_time after the batch, as the runner does
  }

  plant::FixedHip hip;
  DriveEmulator emulator;
  Wire wire;
};

}  // namespace legbench::emulator::test
