#include <legbench/drivers/canopen/sdo.h>

#include <stdexcept>

namespace legbench::canopen {

namespace {

using Bytes = std::array<std::uint8_t, kSdoLength>;

constexpr std::uint8_t command_bits(std::uint8_t specifier) {
  return static_cast<std::uint8_t>(specifier << kSdoCommandShift);
}
constexpr std::uint8_t command_bits(SdoClientCommand command) {
  return command_bits(static_cast<std::uint8_t>(command));
}
constexpr std::uint8_t command_bits(SdoServerCommand command) {
  return command_bits(static_cast<std::uint8_t>(command));
}
constexpr std::uint8_t specifier_of(std::uint8_t command_byte) {
  return static_cast<std::uint8_t>(command_byte >> kSdoCommandShift);
}
constexpr std::uint8_t toggle_bits(bool toggle) { return toggle ? kSdoToggleBit : 0; }

void put_multiplexer(Bytes& bytes, ObjectAddress object) {
  const auto index = to_le_bytes(object.index);
  bytes[kSdoIndexByte] = index[0];
  bytes[kSdoIndexByte + 1] = index[1];
  bytes[kSdoSubIndexByte] = object.sub;
}

void put_u32(Bytes& bytes, std::uint32_t value) {
  const auto le = to_le_bytes(value);
  for (std::size_t i = 0; i < le.size(); ++i) bytes[kSdoDataByte + i] = le[i];
}

ObjectAddress multiplexer_of(std::span<const std::uint8_t> payload) {
  return {from_le_bytes<std::uint16_t>(payload.subspan(kSdoIndexByte).first<2>()), payload[kSdoSubIndexByte]};
}

std::uint32_t u32_of(std::span<const std::uint8_t> payload) {
  return from_le_bytes<std::uint32_t>(payload.subspan(kSdoDataByte).first<4>());
}

// Initiate download request / initiate upload response: same layout, different specifier.
Bytes encode_initiate(std::uint8_t command, ObjectAddress object, const SdoInitiatePayload& payload) {
  Bytes bytes{};
  put_multiplexer(bytes, object);
  if (const auto* expedited = std::get_if<SdoExpedited>(&payload)) {
    const std::size_t size = expedited->data.size();
    if (size == 0) throw std::invalid_argument("SDO: an expedited transfer carries 1..4 bytes, not 0");
    command |= kSdoExpeditedBit;
    if (expedited->size_indicated) {
      command |= kSdoSizeIndicatedBit;
      command |= static_cast<std::uint8_t>((kSdoExpeditedMaxSize - size) << kSdoInitiateUnusedShift);
    }
    for (std::size_t i = 0; i < size; ++i) bytes[kSdoDataByte + i] = expedited->data[i];
  } else {
    const auto& segmented = std::get<SdoSegmented>(payload);
    if (segmented.size) {
      command |= kSdoSizeIndicatedBit;
      put_u32(bytes, *segmented.size);
    }
  }
  bytes[kSdoCommandByte] = command;
  return bytes;
}

SdoInitiatePayload decode_initiate(std::span<const std::uint8_t> payload) {
  const std::uint8_t command = payload[kSdoCommandByte];
  const bool size_indicated = (command & kSdoSizeIndicatedBit) != 0;
  if ((command & kSdoExpeditedBit) == 0) {
    return SdoSegmented{size_indicated ? std::optional<std::uint32_t>(u32_of(payload)) : std::nullopt};
  }
  std::size_t size = kSdoExpeditedMaxSize;
  if (size_indicated) size -= (command >> kSdoInitiateUnusedShift) & kSdoInitiateUnusedMask;
  return SdoExpedited{SdoExpeditedData(payload.subspan(kSdoDataByte, size)), size_indicated};
}

Bytes encode_segment(std::uint8_t command, bool toggle, const SdoSegmentData& data, bool last) {
  Bytes bytes{};
  bytes[kSdoCommandByte] = static_cast<std::uint8_t>(command | toggle_bits(toggle) |
                                                     ((kSdoSegmentMaxSize - data.size()) << kSdoSegmentUnusedShift) |
                                                     (last ? kSdoLastSegmentBit : 0));
  for (std::size_t i = 0; i < data.size(); ++i) bytes[kSdoSegmentDataByte + i] = data[i];
  return bytes;
}

struct Segment {
  bool toggle;
  SdoSegmentData data;
  bool last;
};

Segment decode_segment(std::span<const std::uint8_t> payload) {
  const std::uint8_t command = payload[kSdoCommandByte];
  const std::size_t unused = (command >> kSdoSegmentUnusedShift) & kSdoSegmentUnusedMask;
  return {(command & kSdoToggleBit) != 0,
          SdoSegmentData(payload.subspan(kSdoSegmentDataByte, kSdoSegmentMaxSize - unused)),
          (command & kSdoLastSegmentBit) != 0};
}

Bytes encode_toggle_only(std::uint8_t command, bool toggle) {
  Bytes bytes{};
  bytes[kSdoCommandByte] = static_cast<std::uint8_t>(command | toggle_bits(toggle));
  return bytes;
}

Bytes encode_multiplexer_only(std::uint8_t command, ObjectAddress object) {
  Bytes bytes{};
  bytes[kSdoCommandByte] = command;
  put_multiplexer(bytes, object);
  return bytes;
}

Bytes encode_abort(const SdoAbort& abort) {
  Bytes bytes = encode_multiplexer_only(command_bits(SdoClientCommand::abort), abort.object);
  put_u32(bytes, value_of(abort.code));
  return bytes;
}

}  // namespace

std::array<std::uint8_t, kSdoLength> encode_sdo(const SdoRequest& request) {
  struct Encoder {
    Bytes operator()(const SdoInitiateDownloadRequest& m) const {
      return encode_initiate(command_bits(SdoClientCommand::initiate_download), m.object, m.payload);
    }
    Bytes operator()(const SdoDownloadSegmentRequest& m) const {
      return encode_segment(command_bits(SdoClientCommand::download_segment), m.toggle, m.data, m.last);
    }
    Bytes operator()(const SdoInitiateUploadRequest& m) const {
      return encode_multiplexer_only(command_bits(SdoClientCommand::initiate_upload), m.object);
    }
    Bytes operator()(const SdoUploadSegmentRequest& m) const {
      return encode_toggle_only(command_bits(SdoClientCommand::upload_segment), m.toggle);
    }
    Bytes operator()(const SdoAbort& m) const { return encode_abort(m); }
  };
  return std::visit(Encoder{}, request);
}

std::array<std::uint8_t, kSdoLength> encode_sdo(const SdoResponse& response) {
  struct Encoder {
    Bytes operator()(const SdoInitiateDownloadResponse& m) const {
      return encode_multiplexer_only(command_bits(SdoServerCommand::initiate_download), m.object);
    }
    Bytes operator()(const SdoDownloadSegmentResponse& m) const {
      return encode_toggle_only(command_bits(SdoServerCommand::download_segment), m.toggle);
    }
    Bytes operator()(const SdoInitiateUploadResponse& m) const {
      return encode_initiate(command_bits(SdoServerCommand::initiate_upload), m.object, m.payload);
    }
    Bytes operator()(const SdoUploadSegmentResponse& m) const {
      return encode_segment(command_bits(SdoServerCommand::upload_segment), m.toggle, m.data, m.last);
    }
    Bytes operator()(const SdoAbort& m) const { return encode_abort(m); }
  };
  return std::visit(Encoder{}, response);
}

CanFrame encode_sdo_request(NodeId server, const SdoRequest& request) {
  return CanFrame::data(cob_id(CobFunction::sdo_rx, server), IdFormat::standard, encode_sdo(request));
}

CanFrame encode_sdo_response(NodeId server, const SdoResponse& response) {
  return CanFrame::data(cob_id(CobFunction::sdo_tx, server), IdFormat::standard, encode_sdo(response));
}

Result<SdoRequest, DecodeError> decode_sdo_request(std::span<const std::uint8_t> payload) {
  if (payload.size() != kSdoLength) return fail(DecodeError::wrong_length);
  switch (static_cast<SdoClientCommand>(specifier_of(payload[kSdoCommandByte]))) {
    case SdoClientCommand::initiate_download:
      return SdoRequest{SdoInitiateDownloadRequest{multiplexer_of(payload), decode_initiate(payload)}};
    case SdoClientCommand::download_segment: {
      Segment segment = decode_segment(payload);
      return SdoRequest{SdoDownloadSegmentRequest{segment.toggle, segment.data, segment.last}};
    }
    case SdoClientCommand::initiate_upload: return SdoRequest{SdoInitiateUploadRequest{multiplexer_of(payload)}};
    case SdoClientCommand::upload_segment:
      return SdoRequest{SdoUploadSegmentRequest{(payload[kSdoCommandByte] & kSdoToggleBit) != 0}};
    case SdoClientCommand::abort:
      return SdoRequest{SdoAbort{multiplexer_of(payload), static_cast<AbortCode>(u32_of(payload))}};
    case SdoClientCommand::block_upload:
    case SdoClientCommand::block_download: break;
  }
  return fail(DecodeError::unknown_command);
}

Result<SdoResponse, DecodeError> decode_sdo_response(std::span<const std::uint8_t> payload) {
  if (payload.size() != kSdoLength) return fail(DecodeError::wrong_length);
  switch (static_cast<SdoServerCommand>(specifier_of(payload[kSdoCommandByte]))) {
    case SdoServerCommand::initiate_download: return SdoResponse{SdoInitiateDownloadResponse{multiplexer_of(payload)}};
    case SdoServerCommand::download_segment:
      return SdoResponse{SdoDownloadSegmentResponse{(payload[kSdoCommandByte] & kSdoToggleBit) != 0}};
    case SdoServerCommand::initiate_upload:
      return SdoResponse{SdoInitiateUploadResponse{multiplexer_of(payload), decode_initiate(payload)}};
    case SdoServerCommand::upload_segment: {
      Segment segment = decode_segment(payload);
      return SdoResponse{SdoUploadSegmentResponse{segment.toggle, segment.data, segment.last}};
    }
    case SdoServerCommand::abort:
      return SdoResponse{SdoAbort{multiplexer_of(payload), static_cast<AbortCode>(u32_of(payload))}};
    case SdoServerCommand::block_download:
    case SdoServerCommand::block_upload: break;
  }
  return fail(DecodeError::unknown_command);
}

Result<SdoRequest, DecodeError> decode_sdo_request(NodeId server, const CanFrame& frame) {
  if (!is_classic_standard_data(frame)) return fail(DecodeError::wrong_frame_kind);
  if (frame.id() != cob_id(CobFunction::sdo_rx, server)) return fail(DecodeError::wrong_cob_id);
  return decode_sdo_request(frame.payload());
}

Result<SdoResponse, DecodeError> decode_sdo_response(NodeId server, const CanFrame& frame) {
  if (!is_classic_standard_data(frame)) return fail(DecodeError::wrong_frame_kind);
  if (frame.id() != cob_id(CobFunction::sdo_tx, server)) return fail(DecodeError::wrong_cob_id);
  return decode_sdo_response(frame.payload());
}

std::optional<ObjectAddress> sdo_multiplexer(std::span<const std::uint8_t> payload) {
  if (payload.size() < kSdoDataByte) return std::nullopt;
  return multiplexer_of(payload);
}

}  // namespace legbench::canopen
