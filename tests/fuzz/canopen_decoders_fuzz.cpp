// The CANopen decoders (drivers/canopen: NMT, heartbeat, node guarding, SYNC, EMCY, SDO, PDO) fed
// every frame that can arrive from a bus: the input is a sequence of virtual-bus packets (16-byte
// struct can_frame), each decoded as the hub would and handed to every decoder. Decoders answer
// with a Result, never an exception; what decodes re-encodes to a frame that decodes the same.
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <span>
#include <vector>

#include <legbench/drivers/can/can_frame.h>
#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/drivers/canopen/emcy.h>
#include <legbench/drivers/canopen/heartbeat.h>
#include <legbench/drivers/canopen/nmt.h>
#include <legbench/drivers/canopen/pdo.h>
#include <legbench/drivers/canopen/sdo.h>
#include <legbench/drivers/canopen/sync.h>
#include "tests/fuzz/fuzz_input.h"

namespace co = legbench::canopen;
using legbench::can::CanFrame;

namespace {

template <typename Message, typename Error, typename Encode, typename Decode>
void check_round_trip(const co::Result<Message, Error>& decoded, Encode encode, Decode decode) {
  if (!decoded) return;
  const CanFrame frame = encode(*decoded);
  if (decode(frame) != decoded) std::abort();
}

// A PDO mapping of up to 8 entries from the input (as a master would read it from 1A00h..), when valid.
std::optional<co::PdoMapping> mapping_from(legbench::fuzz::FuzzInput& in) {
  std::vector<co::PdoEntry> entries(in.u8() % (co::kPdoMaxEntries + 2));
  for (co::PdoEntry& entry : entries) entry = {{in.u16(), in.u8()}, static_cast<co::PdoValueType>(in.u8() % 6)};
  const auto mapping = co::PdoMapping::from_entries(entries);
  if (!mapping) return std::nullopt;
  return *mapping;
}

void decode_all(const CanFrame& frame, co::NodeId node, std::uint32_t sync_cob_id,
                const std::optional<co::PdoMapping>& mapping, co::HeartbeatConsumer& consumer,
                std::chrono::nanoseconds now) {
  (void)co::classify(frame);
  check_round_trip(co::decode_nmt(frame), [](const co::NmtRequest& r) { return co::encode(r); },
                   [](const CanFrame& f) { return co::decode_nmt(f); });
  check_round_trip(co::decode_heartbeat(frame),
                   [](const co::Heartbeat& h) { return co::encode_heartbeat(h.node, h.state); },
                   [](const CanFrame& f) { return co::decode_heartbeat(f); });
  check_round_trip(co::decode_guard_request(frame), [](co::NodeId n) { return co::encode_guard_request(n); },
                   [](const CanFrame& f) { return co::decode_guard_request(f); });
  check_round_trip(co::decode_guard_response(frame),
                   [](const co::GuardResponse& g) { return co::encode_guard_response(g); },
                   [](const CanFrame& f) { return co::decode_guard_response(f); });
  check_round_trip(co::decode_sync(frame, sync_cob_id),
                   [&](const co::Sync& s) { return co::encode_sync(s.counter, sync_cob_id); },
                   [&](const CanFrame& f) { return co::decode_sync(f, sync_cob_id); });
  check_round_trip(co::decode_emcy(frame), [](const co::EmcyMessage& m) { return co::encode_emcy(m); },
                   [](const CanFrame& f) { return co::decode_emcy(f); });
  if (const auto emcy = co::decode_emcy(frame)) {
    (void)co::describe(*emcy);
    (void)co::emcy_code_name(emcy->error_code);
  }
  check_round_trip(co::decode_sdo_request(node, frame),
                   [&](const co::SdoRequest& r) { return co::encode_sdo_request(node, r); },
                   [&](const CanFrame& f) { return co::decode_sdo_request(node, f); });
  check_round_trip(co::decode_sdo_response(node, frame),
                   [&](const co::SdoResponse& r) { return co::encode_sdo_response(node, r); },
                   [&](const CanFrame& f) { return co::decode_sdo_response(node, f); });
  (void)co::sdo_multiplexer(frame.payload());
  if (mapping) {
    if (const auto values = mapping->unpack(frame)) {
      // What unpacked packs again into the same bytes (the mapped part of the payload).
      const auto packed = mapping->pack(values->span());
      if (!packed) std::abort();
      const auto mapped = frame.payload().first(mapping->byte_length());
      if (!std::ranges::equal(packed->span(), mapped)) std::abort();
    }
  }
  (void)consumer.feed(frame, now);
  (void)consumer.check(now);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  legbench::fuzz::FuzzInput in(data, size);
  const co::NodeId node = co::NodeId::from(in.u8() % co::kMaxNodeId + 1).value();
  const std::uint32_t sync_cob_id = in.u16() & legbench::can::kStandardIdMask;
  const std::optional<co::PdoMapping> mapping = mapping_from(in);
  co::HeartbeatConsumer consumer(node, std::chrono::milliseconds(in.u8()));
  std::chrono::nanoseconds now{0};
  while (!in.empty()) {
    now += std::chrono::microseconds(in.u16());
    const auto packet = in.bytes(legbench::can::kClassicWireSize);
    const auto frame = CanFrame::try_decode(std::as_bytes(packet));
    if (frame) decode_all(*frame, node, sync_cob_id, mapping, consumer, now);
  }
  return 0;
}
