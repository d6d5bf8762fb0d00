#pragma once
// SdoServer: the server side of one SDO channel (CiA 301 7.2.4) over an abstract object
// dictionary, as a pure state machine: on_frame(request, now) -> the response frame to send (or
// nothing), check_timeout(now) -> the abort frame when the client went silent in the middle of a
// segmented transfer. Used by the drive emulator; the master's side is SdoClient.
//
// Expedited and segmented, download and upload; no block transfer. Errors answered with an abort:
//   a malformed request (not 8 bytes, a remote frame), an unknown command specifier (block
//     transfer included), or a segment request with no segmented transfer running   05040001h
//   a wrong toggle bit                                                                05030000h
//   a segmented download longer than its indicated size 06070012h, shorter 06070013h
//   a segmented download larger than options.max_download_size                       05040005h
//   whatever the object access refuses with (06020000h no such object, 06010002h read only ...)
//   no request within the timeout during a segmented transfer                         05040000h
// An initiate request while a segmented transfer runs starts the new transfer: the client has
// given up the old one (its abort may have been lost), and CiA 301 lets a client start a transfer
// at any time.

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/drivers/canopen/object_dictionary.h>
#include <legbench/drivers/canopen/result.h>
#include <legbench/drivers/canopen/sdo.h>
#include <legbench/drivers/canopen/sdo_abort.h>

namespace legbench::canopen {

// What the server reads and writes: the device's object dictionary, however it is stored.
class SdoObjectAccess {
 public:
  virtual ~SdoObjectAccess() = default;

  // The value of an object for an upload, as it travels (little-endian). Or the abort code:
  // 06020000h no such object, 06090011h no such sub-index, 06010001h write only, ...
  virtual Result<std::vector<std::uint8_t>, AbortCode> read(ObjectAddress object) = 0;
  // Store a downloaded value. The access checks the length against the object's type (06070010h,
  // 06070012h, 06070013h), the range (06090030h..), and writability (06010002h). With an
  // expedited download that does not indicate its size, `data` is all 4 bytes of the frame.
  virtual Result<void, AbortCode> write(ObjectAddress object, std::span<const std::uint8_t> data) = 0;
  // Asked when a segmented download begins, so that a write to a missing or read-only object is
  // refused before the client sends every segment. `size`: the total, when the client indicated it.
  virtual Result<void, AbortCode> check_write(ObjectAddress /*object*/, std::optional<std::size_t> /*size*/) {
    return {};
  }
};

struct SdoServerOptions {
  // How long the client may take between the requests of a segmented transfer.
  std::chrono::nanoseconds timeout = std::chrono::milliseconds(1000);
  std::size_t max_download_size = 64 * 1024;
};

class SdoServer {
 public:
  // `objects` must outlive the server.
  SdoServer(NodeId node, SdoObjectAccess& objects, SdoServerOptions options = {});

  // Any frame from the bus; requests to this server (600h + node-id) get their response (580h +
  // node-id). Nothing for other frames and for an abort from the client.
  std::optional<CanFrame> on_frame(const CanFrame& frame, std::chrono::nanoseconds now);
  // The timeout abort (05040000h) once the client is late in a segmented transfer.
  std::optional<CanFrame> check_timeout(std::chrono::nanoseconds now);

  bool busy() const { return state_ != State::idle; }
  NodeId node() const { return node_; }
  std::uint32_t request_cob_id() const;   // 600h + node-id
  std::uint32_t response_cob_id() const;  // 580h + node-id
  std::optional<std::chrono::nanoseconds> deadline() const;
  // The abort this server sent last (for logs and tests); empty before the first.
  std::optional<AbortCode> last_abort() const { return last_abort_; }

 private:
  enum class State : std::uint8_t { idle, downloading, uploading };

  CanFrame on_request(const SdoRequest& request, std::chrono::nanoseconds now);
  CanFrame on_initiate_download(const SdoInitiateDownloadRequest& request, std::chrono::nanoseconds now);
  CanFrame on_download_segment(const SdoDownloadSegmentRequest& request, std::chrono::nanoseconds now);
  CanFrame on_initiate_upload(const SdoInitiateUploadRequest& request, std::chrono::nanoseconds now);
  CanFrame on_upload_segment(const SdoUploadSegmentRequest& request, std::chrono::nanoseconds now);
  CanFrame respond(const SdoResponse& response);
  CanFrame abort_transfer(ObjectAddress object, AbortCode code);

  NodeId node_;
  SdoObjectAccess& objects_;
  SdoServerOptions options_;
  State state_ = State::idle;
  ObjectAddress object_;
  std::vector<std::uint8_t> buffer_;             // download: received so far; upload: the object's value
  std::size_t offset_ = 0;                       // upload: bytes sent so far
  bool toggle_ = false;                          // the toggle the next segment request must carry
  std::optional<std::uint32_t> indicated_size_;  // download: the size the client indicated
  std::chrono::nanoseconds deadline_{};
  std::optional<AbortCode> last_abort_;
};

}  // namespace legbench::canopen
