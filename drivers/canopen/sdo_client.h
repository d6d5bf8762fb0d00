#pragma once
// SdoClient: the client side of one SDO channel (CiA 301 7.2.4), the master reading and writing
// one server's object dictionary, as a pure state machine. It sends nothing and keeps no time:
//   start_download / start_upload  -> the first request frame to send
//   on_frame(frame, now)           -> SdoSend (the next request), SdoCompleted (with the uploaded
//                                     bytes), SdoAborted, or SdoIgnored
//   check_timeout(now)             -> SdoAborted with code 05040000h and the abort frame to send,
//                                     when the server has not answered within the timeout
// One transfer at a time, expedited for 1..4 bytes and segmented otherwise (no block transfer).
//
// Errors are reported, never thrown, for anything that comes from the bus. The client aborts
// (sending the abort frame it hands back) on:
//   a malformed frame on the server's COB-ID (not 8 bytes, a remote frame) or an unknown or
//     unexpected command specifier                       05040001h
//   a wrong toggle bit                                   05030000h
//   a response for another index / sub-index             06040043h (as CANopenNode does; CiA 301
//                                                        names no code for it)
//   an upload longer than the size the server indicated 06070012h, shorter 06070013h
//   an upload larger than options.max_upload_size        05040005h

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <variant>
#include <vector>

#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/drivers/canopen/object_dictionary.h>
#include <legbench/drivers/canopen/result.h>
#include <legbench/drivers/canopen/sdo.h>
#include <legbench/drivers/canopen/sdo_abort.h>

namespace legbench::canopen {

struct SdoClientOptions {
  // How long the server may take for each response. Maxon recommends 500 ms or more for EPOS4
  // (storing parameters takes a while).
  std::chrono::nanoseconds timeout = std::chrono::milliseconds(500);
  std::size_t max_upload_size = 64 * 1024;
};

enum class AbortOrigin : std::uint8_t {
  server,  // the server sent an abort frame
  client,  // this client aborted (protocol error, timeout, cancel): send SdoAborted::frame
};

struct SdoSend {  // the next request of the running transfer: send it
  CanFrame frame;
};
struct SdoCompleted {  // the transfer is done
  ObjectAddress object;
  std::vector<std::uint8_t> data;  // upload: the object's bytes; download: empty
};
struct SdoAborted {  // the transfer ended with an abort
  ObjectAddress object;
  AbortCode code = AbortCode::general_error;
  AbortOrigin origin = AbortOrigin::server;
  std::optional<CanFrame> frame;  // origin client: the abort frame to send to the server
};
struct SdoIgnored {};  // not for this transfer: another COB-ID, another kind of frame, or no transfer

using SdoClientEvent = std::variant<SdoIgnored, SdoSend, SdoCompleted, SdoAborted>;

enum class SdoClientError : std::uint8_t {
  busy,            // a transfer is running; wait for it, or cancel() it
  data_too_large,  // more than 2^32 - 1 bytes cannot be indicated
};

class SdoClient {
 public:
  explicit SdoClient(NodeId server, SdoClientOptions options = {});

  // Write `data` to the server's object (copied; the span need not outlive the call).
  Result<CanFrame, SdoClientError> start_download(ObjectAddress object, std::span<const std::uint8_t> data,
                                                  std::chrono::nanoseconds now);
  // Read the server's object.
  Result<CanFrame, SdoClientError> start_upload(ObjectAddress object, std::chrono::nanoseconds now);

  // Any frame from the bus.
  SdoClientEvent on_frame(const CanFrame& frame, std::chrono::nanoseconds now);
  // The timeout abort once the server is late (now later than the deadline); nothing otherwise.
  std::optional<SdoAborted> check_timeout(std::chrono::nanoseconds now);
  // Abandon the running transfer: the abort frame to send (nothing when idle).
  std::optional<CanFrame> cancel(AbortCode code = AbortCode::general_error);
  // Hand a completed upload's bytes (SdoCompleted::data, moved) back once they are read: the next
  // transfer reuses their storage, so that polling an object on a cyclic path (a temperature while the
  // leg moves) allocates nothing. Optional: without it the client allocates per upload.
  void recycle(std::vector<std::uint8_t>&& buffer);

  bool busy() const { return state_ != State::idle; }
  NodeId server() const { return server_; }
  std::uint32_t request_cob_id() const;   // 600h + node-id
  std::uint32_t response_cob_id() const;  // 580h + node-id
  std::optional<std::chrono::nanoseconds> deadline() const;
  const SdoClientOptions& options() const { return options_; }

 private:
  enum class State : std::uint8_t { idle, download_initiate, download_segment, upload_initiate, upload_segment };

  SdoClientEvent on_response(const SdoResponse& response, std::chrono::nanoseconds now);
  SdoClientEvent on_download_initiate(const SdoInitiateDownloadResponse& response, std::chrono::nanoseconds now);
  SdoClientEvent on_download_segment(const SdoDownloadSegmentResponse& response, std::chrono::nanoseconds now);
  SdoClientEvent on_upload_initiate(const SdoInitiateUploadResponse& response, std::chrono::nanoseconds now);
  SdoClientEvent on_upload_segment(const SdoUploadSegmentResponse& response, std::chrono::nanoseconds now);
  SdoClientEvent send(const SdoRequest& request, std::chrono::nanoseconds now);
  CanFrame next_download_segment();
  SdoAborted abort_transfer(AbortCode code);  // by this client: to idle, with the frame to send
  SdoCompleted complete();

  NodeId server_;
  SdoClientOptions options_;
  State state_ = State::idle;
  ObjectAddress object_;
  std::vector<std::uint8_t> buffer_;  // download: the data to send; upload: the data received
  std::size_t offset_ = 0;            // download: bytes sent so far
  bool toggle_ = false;               // toggle of the segment request in flight
  bool expedited_ = false;            // download: the data went in the initiate request
  bool last_segment_sent_ = false;
  std::optional<std::uint32_t> indicated_size_;  // upload: size the server indicated
  std::chrono::nanoseconds deadline_{};
};

}  // namespace legbench::canopen
