#pragma once
// SDO frames, CiA 301 7.2.4.3: the messages of expedited and segmented download (client writes an
// object of the server) and upload (client reads), and abort. Block transfer is outside legbench's
// scope (the drives' objects are at most a few bytes; only the device name is segmented): its
// command specifiers decode as DecodeError::unknown_command, which both ends answer with abort
// 05040001h, as CiA 301 allows a server without block transfer to do.
//
// Every SDO frame has 8 data bytes. Byte 0 is the command byte, its bits 7..5 the command specifier
// (ccs from the client, scs from the server). The client sends on 600h + node-id, the server answers
// on 580h + node-id (sdo_client.h, sdo_server.h).
//
//   initiate download request   ccs=1 | n(3..2) | e(1) | s(0), index(2) sub(1), data or size(4)
//   initiate download response  scs=3,                       index(2) sub(1), reserved(4)
//   download segment request    ccs=0 | t(4) | n(3..1) | c(0), data(7)
//   download segment response   scs=1 | t(4),                reserved(7)
//   initiate upload request     ccs=2,                       index(2) sub(1), reserved(4)
//   initiate upload response    scs=2 | n(3..2) | e(1) | s(0), index(2) sub(1), data or size(4)
//   upload segment request      ccs=3 | t(4),                reserved(7)
//   upload segment response     scs=0 | t(4) | n(3..1) | c(0), data(7)
//   abort transfer              cs=4,                        index(2) sub(1), abort code(4)
//
// e: expedited (the data is in this frame); s: size indicated; n: bytes at the end that carry no
// data (valid when e and s are set, or in a segment); t: the toggle bit, 0 in the first segment and
// alternating; c: no more segments. Reserved bits and bytes are sent as 0 and ignored on receipt.

#include <cstdint>
#include <optional>
#include <span>
#include <variant>

#include <legbench/drivers/canopen/bounded_bytes.h>
#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/drivers/canopen/decode_error.h>
#include <legbench/drivers/canopen/object_dictionary.h>
#include <legbench/drivers/canopen/result.h>
#include <legbench/drivers/canopen/sdo_abort.h>

namespace legbench::canopen {

inline constexpr std::size_t kSdoLength = 8;            // every SDO frame
inline constexpr std::size_t kSdoExpeditedMaxSize = 4;  // data bytes in an initiate frame
inline constexpr std::size_t kSdoSegmentMaxSize = 7;    // data bytes in a segment

// Command byte fields (byte 0).
inline constexpr unsigned kSdoCommandShift = 5;                // command specifier: bits 7..5
inline constexpr std::uint8_t kSdoToggleBit = 1u << 4;         // t
inline constexpr std::uint8_t kSdoSizeIndicatedBit = 1u << 0;  // s (initiate)
inline constexpr std::uint8_t kSdoExpeditedBit = 1u << 1;      // e (initiate)
inline constexpr unsigned kSdoInitiateUnusedShift = 2;         // n (initiate): bits 3..2
inline constexpr std::uint8_t kSdoInitiateUnusedMask = 0x3;    //   0..3 bytes without data
inline constexpr std::uint8_t kSdoLastSegmentBit = 1u << 0;    // c (segment)
inline constexpr unsigned kSdoSegmentUnusedShift = 1;          // n (segment): bits 3..1
inline constexpr std::uint8_t kSdoSegmentUnusedMask = 0x7;     //   0..7 bytes without data

// Byte positions.
inline constexpr std::size_t kSdoCommandByte = 0;
inline constexpr std::size_t kSdoIndexByte = 1;  // index, little-endian, bytes 1-2
inline constexpr std::size_t kSdoSubIndexByte = 3;
inline constexpr std::size_t kSdoDataByte = 4;  // initiate: data or size; abort: abort code
inline constexpr std::size_t kSdoSegmentDataByte = 1;

// Client command specifiers (ccs), CiA 301 7.2.4.3.
enum class SdoClientCommand : std::uint8_t {
  download_segment = 0,
  initiate_download = 1,
  initiate_upload = 2,
  upload_segment = 3,
  abort = 4,
  block_upload = 5,    // refused by design (abort 05040001h), see the top of this file
  block_download = 6,  // refused by design (abort 05040001h)
};

// Server command specifiers (scs), CiA 301 7.2.4.3.
enum class SdoServerCommand : std::uint8_t {
  upload_segment = 0,
  download_segment = 1,
  initiate_upload = 2,
  initiate_download = 3,
  abort = 4,
  block_download = 5,  // refused by design (abort 05040001h)
  block_upload = 6,    // refused by design (abort 05040001h)
};

using SdoExpeditedData = BoundedBytes<kSdoExpeditedMaxSize>;
using SdoSegmentData = BoundedBytes<kSdoSegmentMaxSize>;

// The data part of an initiate download request or initiate upload response.
struct SdoExpedited {
  SdoExpeditedData data;       // 1..4 bytes; all 4 when the size is not indicated
  bool size_indicated = true;  // false: "unspecified number of bytes" (e=1, s=0)
  friend bool operator==(const SdoExpedited&, const SdoExpedited&) = default;
};
struct SdoSegmented {
  std::optional<std::uint32_t> size;  // total bytes to follow, when indicated (e=0, s=1)
  friend bool operator==(const SdoSegmented&, const SdoSegmented&) = default;
};
using SdoInitiatePayload = std::variant<SdoExpedited, SdoSegmented>;

// Client to server.
struct SdoInitiateDownloadRequest {
  ObjectAddress object;
  SdoInitiatePayload payload;
  friend bool operator==(const SdoInitiateDownloadRequest&, const SdoInitiateDownloadRequest&) = default;
};
struct SdoDownloadSegmentRequest {
  bool toggle = false;
  SdoSegmentData data;
  bool last = false;
  friend bool operator==(const SdoDownloadSegmentRequest&, const SdoDownloadSegmentRequest&) = default;
};
struct SdoInitiateUploadRequest {
  ObjectAddress object;
  friend bool operator==(const SdoInitiateUploadRequest&, const SdoInitiateUploadRequest&) = default;
};
struct SdoUploadSegmentRequest {
  bool toggle = false;
  friend bool operator==(const SdoUploadSegmentRequest&, const SdoUploadSegmentRequest&) = default;
};

// Server to client.
struct SdoInitiateDownloadResponse {
  ObjectAddress object;
  friend bool operator==(const SdoInitiateDownloadResponse&, const SdoInitiateDownloadResponse&) = default;
};
struct SdoDownloadSegmentResponse {
  bool toggle = false;
  friend bool operator==(const SdoDownloadSegmentResponse&, const SdoDownloadSegmentResponse&) = default;
};
struct SdoInitiateUploadResponse {
  ObjectAddress object;
  SdoInitiatePayload payload;
  friend bool operator==(const SdoInitiateUploadResponse&, const SdoInitiateUploadResponse&) = default;
};
struct SdoUploadSegmentResponse {
  bool toggle = false;
  SdoSegmentData data;
  bool last = false;
  friend bool operator==(const SdoUploadSegmentResponse&, const SdoUploadSegmentResponse&) = default;
};

// Either direction (CiA 301 7.2.4.3.17).
struct SdoAbort {
  ObjectAddress object;
  AbortCode code = AbortCode::general_error;
  friend bool operator==(const SdoAbort&, const SdoAbort&) = default;
};

using SdoRequest = std::variant<SdoInitiateDownloadRequest, SdoDownloadSegmentRequest, SdoInitiateUploadRequest,
                                SdoUploadSegmentRequest, SdoAbort>;
using SdoResponse = std::variant<SdoInitiateDownloadResponse, SdoDownloadSegmentResponse, SdoInitiateUploadResponse,
                                 SdoUploadSegmentResponse, SdoAbort>;

// The 8 data bytes of a message. std::invalid_argument for an expedited payload of 0 bytes (n can
// only say 1..4); one without its size indicated is padded with zeros to 4 bytes.
std::array<std::uint8_t, kSdoLength> encode_sdo(const SdoRequest& request);
std::array<std::uint8_t, kSdoLength> encode_sdo(const SdoResponse& response);

// Frames: requests go to 600h + server node-id, responses come from 580h + server node-id.
CanFrame encode_sdo_request(NodeId server, const SdoRequest& request);
CanFrame encode_sdo_response(NodeId server, const SdoResponse& response);

// From the 8 data bytes. wrong_length for any other length; unknown_command for command
// specifiers 5, 6 (block transfer) and 7.
Result<SdoRequest, DecodeError> decode_sdo_request(std::span<const std::uint8_t> payload);
Result<SdoResponse, DecodeError> decode_sdo_response(std::span<const std::uint8_t> payload);
// From frames: also wrong_frame_kind (not a classic 11-bit data frame) and wrong_cob_id.
Result<SdoRequest, DecodeError> decode_sdo_request(NodeId server, const CanFrame& frame);
Result<SdoResponse, DecodeError> decode_sdo_response(NodeId server, const CanFrame& frame);

// The multiplexer (bytes 1-3) of any SDO payload of at least 4 bytes, e.g. to address the abort of
// a frame that did not decode.
std::optional<ObjectAddress> sdo_multiplexer(std::span<const std::uint8_t> payload);

}  // namespace legbench::canopen
