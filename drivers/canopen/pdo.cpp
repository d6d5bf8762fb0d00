#include <legbench/drivers/canopen/pdo.h>

#include <cstdio>
#include <ostream>

namespace legbench::canopen {

namespace {

constexpr unsigned kBitsPerByte = 8;

void check_pdo_number(unsigned pdo_number) {
  if (pdo_number < kMinPdoNumber || pdo_number > kMaxPdoNumber) {
    throw std::invalid_argument("PDO number " + std::to_string(pdo_number) + " is outside 1..512 (CiA 301 7.2.2)");
  }
}

std::uint16_t record_index(std::uint16_t base, unsigned pdo_number) {
  check_pdo_number(pdo_number);
  return static_cast<std::uint16_t>(base + pdo_number - 1);
}

template <CanopenInteger T>
SdoWrite write_of(ObjectAddress object, T value) {
  const auto bytes = to_le_bytes(value);
  return {object, BoundedBytes<4>(std::span<const std::uint8_t>(bytes))};
}

// The COB-ID entry as written: bit 30 is reserved for RPDOs and goes out as 0.
std::uint32_t cob_id_value(PdoDirection direction, PdoCobId cob_id) {
  if (direction == PdoDirection::receive) cob_id.rtr_allowed = true;
  return cob_id.to_u32();
}

std::string_view name_of(PdoErrorKind kind) {
  switch (kind) {
    case PdoErrorKind::too_many_entries: return "more mapped objects than fit into 8 bytes";
    case PdoErrorKind::too_many_bits: return "the mapped objects exceed 64 bits";
    case PdoErrorKind::not_byte_aligned: return "bit length is not a multiple of 8 (bit-level mapping unsupported)";
    case PdoErrorKind::unsupported_length: return "bit length is not 8, 16 or 32";
    case PdoErrorKind::value_count_mismatch: return "number of values differs from the number of mapped objects";
    case PdoErrorKind::value_out_of_range: return "value out of range of the mapped object's type";
    case PdoErrorKind::payload_too_short: return "PDO shorter than its mapping (EMCY 8210h)";
    case PdoErrorKind::wrong_frame_kind: return "not a classic CAN data frame";
  }
  return "unknown PDO error";
}

bool has_entry(PdoErrorKind kind) {
  return kind == PdoErrorKind::too_many_entries || kind == PdoErrorKind::too_many_bits ||
         kind == PdoErrorKind::not_byte_aligned || kind == PdoErrorKind::unsupported_length ||
         kind == PdoErrorKind::value_out_of_range;
}

}  // namespace

std::uint16_t pdo_communication_index(PdoDirection direction, unsigned pdo_number) {
  return record_index(direction == PdoDirection::receive ? od::kRpdoCommunicationBase : od::kTpdoCommunicationBase,
                      pdo_number);
}

std::uint16_t pdo_mapping_index(PdoDirection direction, unsigned pdo_number) {
  return record_index(direction == PdoDirection::receive ? od::kRpdoMappingBase : od::kTpdoMappingBase, pdo_number);
}

std::string describe(const PdoError& error) {
  std::string text(name_of(error.kind));
  if (has_entry(error.kind)) text += " (entry " + std::to_string(error.entry + 1) + ")";
  return text;
}

std::ostream& operator<<(std::ostream& out, const PdoError& error) { return out << describe(error); }

Result<void, PdoError> validate_mapping(std::span<const PdoMappingEntry> entries) {
  std::size_t bits = 0;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const std::uint8_t length = entries[i].bit_length;
    if (length % kBitsPerByte != 0) return fail(PdoError{PdoErrorKind::not_byte_aligned, i});
    if (length != 8 && length != 16 && length != 32) return fail(PdoError{PdoErrorKind::unsupported_length, i});
    bits += length;
    if (bits > kPdoMaxBits) return fail(PdoError{PdoErrorKind::too_many_bits, i});
  }
  return {};
}

Result<PdoMapping, PdoError> PdoMapping::from_entries(std::span<const PdoEntry> entries) {
  PdoMapping mapping;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (i == kPdoMaxEntries) return fail(PdoError{PdoErrorKind::too_many_entries, i});
    mapping.bits_ += canopen::bit_length(entries[i].type);
    if (mapping.bits_ > kPdoMaxBits) return fail(PdoError{PdoErrorKind::too_many_bits, i});
    mapping.entries_[mapping.size_++] = entries[i];
  }
  return mapping;
}

Result<PdoPayload, PdoError> PdoMapping::pack(std::span<const std::int64_t> values) const {
  if (values.size() != size_) return fail(PdoError{PdoErrorKind::value_count_mismatch, 0});
  std::array<std::uint8_t, kPdoMaxBytes> bytes{};
  std::size_t at = 0;
  for (std::size_t i = 0; i < size_; ++i) {
    const PdoValueType type = entries_[i].type;
    const std::int64_t value = values[i];
    if (value < min_value(type) || value > max_value(type)) {
      return fail(PdoError{PdoErrorKind::value_out_of_range, i});
    }
    // Two's complement, least significant byte first (CiA 301 7.1).
    auto bits = static_cast<std::uint64_t>(value);
    for (unsigned b = 0; b < canopen::bit_length(type) / kBitsPerByte; ++b) {
      bytes[at++] = static_cast<std::uint8_t>(bits);
      bits >>= kBitsPerByte;
    }
  }
  return PdoPayload(std::span<const std::uint8_t>(bytes.data(), at));
}

Result<PdoValues, PdoError> PdoMapping::unpack(std::span<const std::uint8_t> payload) const {
  if (payload.size() < byte_length()) return fail(PdoError{PdoErrorKind::payload_too_short, 0});
  PdoValues values;
  std::size_t at = 0;
  for (std::size_t i = 0; i < size_; ++i) {
    const PdoValueType type = entries_[i].type;
    const unsigned length = canopen::bit_length(type);
    std::uint64_t bits = 0;
    for (unsigned b = length / kBitsPerByte; b-- > 0;) bits = bits << kBitsPerByte | payload[at + b];
    at += length / kBitsPerByte;
    const std::uint64_t sign = std::uint64_t{1} << (length - 1);
    // Sign extension of a signed field: (x ^ sign) - sign.
    values.values_[i] = is_signed(type) ? static_cast<std::int64_t>(bits ^ sign) - static_cast<std::int64_t>(sign)
                                        : static_cast<std::int64_t>(bits);
  }
  values.size_ = size_;
  values.length_exceeded_ = payload.size() > byte_length();
  return values;
}

Result<PdoValues, PdoError> PdoMapping::unpack(const CanFrame& frame) const {
  if (frame.kind() != can::FrameKind::data) return fail(PdoError{PdoErrorKind::wrong_frame_kind, 0});
  return unpack(frame.payload());
}

std::ostream& operator<<(std::ostream& out, const SdoWrite& write) {
  out << write.object << " =";
  char hex[4];
  for (const std::uint8_t byte : write.data) {
    std::snprintf(hex, sizeof hex, " %02X", unsigned{byte});
    out << hex;
  }
  return out;
}

std::vector<SdoWrite> pdo_configuration_writes(PdoDirection direction, unsigned pdo_number,
                                               const PdoCommunication& communication, const PdoMapping& mapping) {
  const std::uint16_t comm = pdo_communication_index(direction, pdo_number);
  const std::uint16_t map = pdo_mapping_index(direction, pdo_number);
  PdoCobId invalid = communication.cob_id;
  invalid.valid = false;

  std::vector<SdoWrite> writes;
  writes.reserve(6 + mapping.size() + 2);
  writes.push_back(write_of<std::uint32_t>({comm, kPdoCobIdSub}, cob_id_value(direction, invalid)));           // 1
  writes.push_back(write_of<std::uint8_t>({comm, kPdoTransmissionTypeSub}, communication.transmission_type));  // 2
  if (communication.inhibit_time_100us) {
    writes.push_back(write_of<std::uint16_t>({comm, kPdoInhibitTimeSub}, *communication.inhibit_time_100us));
  }
  if (communication.event_timer_ms) {
    writes.push_back(write_of<std::uint16_t>({comm, kPdoEventTimerSub}, *communication.event_timer_ms));
  }
  writes.push_back(write_of<std::uint8_t>({map, kPdoMappingCountSub}, 0));  // 3
  for (std::size_t i = 0; i < mapping.size(); ++i) {                        // 4
    writes.push_back(write_of<std::uint32_t>({map, static_cast<std::uint8_t>(i + 1)},
                                             mapping.entries()[i].mapping_entry().to_u32()));
  }
  writes.push_back(write_of<std::uint8_t>({map, kPdoMappingCountSub}, static_cast<std::uint8_t>(mapping.size())));  // 5
  writes.push_back(write_of<std::uint32_t>({comm, kPdoCobIdSub}, cob_id_value(direction, communication.cob_id)));   // 6
  return writes;
}

SdoWrite pdo_disable_write(PdoDirection direction, unsigned pdo_number, PdoCobId cob_id) {
  cob_id.valid = false;
  return write_of<std::uint32_t>({pdo_communication_index(direction, pdo_number), kPdoCobIdSub},
                                 cob_id_value(direction, cob_id));
}

}  // namespace legbench::canopen
