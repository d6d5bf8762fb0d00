// The SDO client (drivers/canopen/sdo_client.h), the master's side, fed any sequence of frames and
// time steps while it uploads and downloads: it never throws, every request it hands back is a
// well-formed SDO request to its server, an abort it makes itself carries the frame to send, and an
// upload's data never exceeds options.max_upload_size.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <variant>
#include <vector>

#include <legbench/drivers/can/can_frame.h>
#include <legbench/drivers/canopen/sdo.h>
#include <legbench/drivers/canopen/sdo_client.h>
#include "tests/fuzz/fuzz_input.h"

namespace co = legbench::canopen;
using legbench::can::CanFrame;

namespace {

void check_request(co::NodeId server, const CanFrame& frame) {
  if (!co::decode_sdo_request(server, frame)) std::abort();
}

// Starts the transfer the input asks for: an upload, or a download of 1..255 bytes.
void start(co::SdoClient& client, legbench::fuzz::FuzzInput& in, std::chrono::nanoseconds now) {
  const co::ObjectAddress object{in.u16(), in.u8()};
  const std::uint8_t choice = in.u8();
  if (choice & 1u) {
    const auto request = client.start_upload(object, now);
    if (!request) std::abort();  // the client is idle here
    check_request(client.server(), *request);
  } else {
    std::vector<std::uint8_t> data(1 + choice / 2);
    for (std::uint8_t& byte : data) byte = in.u8();
    const auto request = client.start_download(object, data, now);
    if (!request) std::abort();
    check_request(client.server(), *request);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  legbench::fuzz::FuzzInput in(data, size);
  const co::NodeId server = co::NodeId::from(in.u8() % co::kMaxNodeId + 1).value();
  co::SdoClientOptions options;
  options.max_upload_size = 1 + in.u8();
  co::SdoClient client(server, options);
  std::chrono::nanoseconds now{0};
  start(client, in, now);
  while (!in.empty()) {
    now += std::chrono::microseconds(in.u16() * 16);
    if (const auto timeout = client.check_timeout(now)) {
      if (timeout->origin != co::AbortOrigin::client || !timeout->frame) std::abort();
      check_request(server, *timeout->frame);
    } else {
      const auto frame = CanFrame::try_decode(std::as_bytes(in.bytes(legbench::can::kClassicWireSize)));
      if (!frame) continue;
      const co::SdoClientEvent event = client.on_frame(*frame, now);
      if (const auto* send = std::get_if<co::SdoSend>(&event)) check_request(server, send->frame);
      if (const auto* done = std::get_if<co::SdoCompleted>(&event)) {
        if (done->data.size() > options.max_upload_size) std::abort();
      }
      if (const auto* aborted = std::get_if<co::SdoAborted>(&event)) {
        if (aborted->origin == co::AbortOrigin::client) {
          if (!aborted->frame) std::abort();
          check_request(server, *aborted->frame);
        }
      }
    }
    if (!client.busy()) start(client, in, now);
  }
  return 0;
}
