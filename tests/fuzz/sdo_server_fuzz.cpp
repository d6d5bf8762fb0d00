// The SDO server (drivers/canopen/sdo_server.h) of an emulated drive fed any sequence of frames and
// time steps: over the drive's real object store (drivers/emulator/object_store.h) with objects of
// every type and access, it answers each request to it with exactly one response, never throws,
// and a response is always a well-formed SDO response from its own COB-ID.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>

#include <legbench/drivers/can/can_frame.h>
#include <legbench/drivers/canopen/sdo.h>
#include <legbench/drivers/canopen/sdo_server.h>
#include <legbench/drivers/emulator/object_store.h>
#include "tests/fuzz/fuzz_input.h"

namespace co = legbench::canopen;
namespace em = legbench::emulator;
using legbench::can::CanFrame;

namespace {

// A dictionary like a drive's: the types, accesses and a range check the emulator uses.
em::ObjectStore make_objects() {
  em::ObjectStore s;
  s.add({0x1000, 0}, em::ObjectType::unsigned32, em::Access::constant, 0x00020192);
  s.add({0x1001, 0}, em::ObjectType::unsigned8, em::Access::ro, 0);
  s.add({0x1017, 0}, em::ObjectType::unsigned16, em::Access::rw, 0);
  s.add_string({0x1008, 0}, em::Access::constant, "EPOS4 emulated, fuzzed over SDO");
  s.add({0x6040, 0}, em::ObjectType::unsigned16, em::Access::wo, 0);
  s.add({0x6060, 0}, em::ObjectType::integer8, em::Access::rw, 8, em::Mappable::rpdo, em::Range{-1, 10});
  s.add({0x607A, 0}, em::ObjectType::integer32, em::Access::rw, 0, em::Mappable::rpdo);
  s.add({0x6071, 0}, em::ObjectType::integer16, em::Access::rw, 0, em::Mappable::rpdo, em::Range{-1000, 1000});
  s.set_hook(0x1017, [](co::ObjectAddress, std::int64_t value) -> co::Result<void, co::AbortCode> {
    if (value == 1) return co::fail(co::AbortCode::value_too_high);
    return {};
  });
  s.freeze_defaults();
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  legbench::fuzz::FuzzInput in(data, size);
  const co::NodeId node = co::NodeId::from(in.u8() % co::kMaxNodeId + 1).value();
  em::ObjectStore objects = make_objects();
  co::SdoServerOptions options;
  options.max_download_size = 1 + in.u8();
  co::SdoServer server(node, objects, options);
  std::chrono::nanoseconds now{0};
  while (!in.empty()) {
    now += std::chrono::microseconds(in.u16());
    std::optional<CanFrame> response = server.check_timeout(now);
    if (!response) {
      const auto frame = CanFrame::try_decode(std::as_bytes(in.bytes(legbench::can::kClassicWireSize)));
      if (!frame) continue;
      response = server.on_frame(*frame, now);
    }
    if (response && !co::decode_sdo_response(node, *response)) std::abort();
  }
  return 0;
}
