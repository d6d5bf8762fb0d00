#pragma once
// Process data objects, CiA 301 7.2.2: the PDO parameter records and the packing of mapped objects
// into a PDO's data bytes.
//   - Communication parameter records, objects 1400h + n - 1 (RPDO n) and 1800h + n - 1 (TPDO n):
//     sub 1 COB-ID (bit 31 PDO invalid, bit 30 no RTR allowed, bit 29 29-bit identifier), sub 2
//     transmission type, sub 3 inhibit time (100 us), sub 5 event timer (ms), sub 6 SYNC start.
//   - Mapping parameter records, objects 1600h + n - 1 and 1A00h + n - 1: sub 0 the number of
//     mapped objects, subs 1..n one UNSIGNED32 each, index << 16 | sub-index << 8 | bit length.
//   - PdoMapping: the mapped objects with their types; pack() and unpack() move their values in and
//     out of the (up to 8) data bytes, little-endian, in mapping order, without allocating.
//   - pdo_configuration_writes(): the CiA 301 procedure to (re)configure a PDO on a node as the list
//     of SDO writes the master sends.
// Only byte-aligned 8/16/32-bit objects are supported (all legbench maps); bit-level mapping,
// dummy entries and 64-bit objects are refused by validation rather than mis-packed.

#include <array>
#include <cstdint>
#include <initializer_list>
#include <iosfwd>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <legbench/drivers/canopen/bounded_bytes.h>
#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/drivers/canopen/object_dictionary.h>
#include <legbench/drivers/canopen/result.h>

namespace legbench::canopen {

// RPDO: the node receives (master -> node); TPDO: the node transmits (node -> master).
enum class PdoDirection : std::uint8_t { receive, transmit };

inline constexpr unsigned kMinPdoNumber = 1;
inline constexpr unsigned kMaxPdoNumber = 512;

// Object indices of PDO n (1..512); std::invalid_argument for another n.
std::uint16_t pdo_communication_index(PdoDirection direction, unsigned pdo_number);
std::uint16_t pdo_mapping_index(PdoDirection direction, unsigned pdo_number);

// ---- communication parameter record ------------------------------------------------------------

inline constexpr std::uint8_t kPdoCobIdSub = 1;             // UNSIGNED32
inline constexpr std::uint8_t kPdoTransmissionTypeSub = 2;  // UNSIGNED8
inline constexpr std::uint8_t kPdoInhibitTimeSub = 3;       // UNSIGNED16, multiples of 100 us
inline constexpr std::uint8_t kPdoEventTimerSub = 5;        // UNSIGNED16, ms (sub 4 is reserved)
inline constexpr std::uint8_t kPdoSyncStartSub = 6;         // UNSIGNED8, TPDO only

inline constexpr std::uint32_t kPdoCobIdInvalidBit = 1u << 31;             // 1: the PDO does not exist / is off
inline constexpr std::uint32_t kPdoCobIdNoRtrBit = 1u << 30;               // TPDO: 1 = no RTR allowed (RPDO: reserved)
inline constexpr std::uint32_t kPdoCobIdExtendedBit = 1u << 29;            // 1: 29-bit CAN identifier
inline constexpr std::uint32_t kPdoCobIdCanIdMask = can::kExtendedIdMask;  // bits 28..0

struct PdoCobId {
  std::uint32_t can_id = 0;
  bool valid = true;
  bool rtr_allowed = true;  // TPDOs only; written as 0 for RPDOs, where the bit is reserved
  bool extended = false;

  constexpr std::uint32_t to_u32() const {
    return (can_id & kPdoCobIdCanIdMask) | (valid ? 0u : kPdoCobIdInvalidBit) | (rtr_allowed ? 0u : kPdoCobIdNoRtrBit) |
           (extended ? kPdoCobIdExtendedBit : 0u);
  }
  static constexpr PdoCobId from_u32(std::uint32_t value) {
    const bool extended = (value & kPdoCobIdExtendedBit) != 0;
    return {value & (extended ? kPdoCobIdCanIdMask : can::kStandardIdMask), (value & kPdoCobIdInvalidBit) == 0,
            (value & kPdoCobIdNoRtrBit) == 0, extended};
  }
  friend constexpr bool operator==(const PdoCobId&, const PdoCobId&) = default;
};

// Transmission types (sub 2). RPDO: 0..240 = act on the data at the next SYNC, 254/255 = at once.
inline constexpr std::uint8_t kPdoSynchronousAcyclic = 0;    // TPDO: at SYNC, after an event
inline constexpr std::uint8_t kPdoSynchronousCyclicMin = 1;  // TPDO: every Nth SYNC, N = 1..240
inline constexpr std::uint8_t kPdoSynchronousCyclicMax = 240;
inline constexpr std::uint8_t kPdoRtrOnlySynchronous = 252;  // TPDO: sampled at SYNC, sent on RTR
inline constexpr std::uint8_t kPdoRtrOnlyEvent = 253;        // TPDO: sent on RTR
inline constexpr std::uint8_t kPdoEventManufacturer = 254;   // event-driven, manufacturer-specific
inline constexpr std::uint8_t kPdoEventProfile = 255;        // event-driven, device/application profile

constexpr bool is_synchronous(std::uint8_t transmission_type) {
  return transmission_type <= kPdoSynchronousCyclicMax || transmission_type == kPdoRtrOnlySynchronous;
}
constexpr bool is_event_driven(std::uint8_t transmission_type) {
  return transmission_type == kPdoEventManufacturer || transmission_type == kPdoEventProfile;
}
constexpr bool is_reserved_transmission_type(std::uint8_t transmission_type) {
  return transmission_type > kPdoSynchronousCyclicMax && transmission_type < kPdoRtrOnlySynchronous;
}

struct PdoCommunication {
  PdoCobId cob_id;
  std::uint8_t transmission_type = kPdoEventProfile;
  std::optional<std::uint16_t> inhibit_time_100us{};  // written only when set
  std::optional<std::uint16_t> event_timer_ms{};      // written only when set
  friend constexpr bool operator==(const PdoCommunication&, const PdoCommunication&) = default;
};

// ---- mapping parameter record ------------------------------------------------------------------

inline constexpr std::uint8_t kPdoMappingCountSub = 0;               // UNSIGNED8: number of mapped objects
inline constexpr unsigned kPdoMappingIndexShift = 16;                // entry bits 31..16: index
inline constexpr unsigned kPdoMappingSubShift = 8;                   // entry bits 15..8: sub-index
inline constexpr std::uint32_t kPdoMappingByteMask = 0xFF;           // one byte field of an entry (length: 7..0)
inline constexpr std::size_t kPdoMaxBytes = can::kClassicMaxLength;  // 8
inline constexpr std::size_t kPdoMaxBits = kPdoMaxBytes * 8;         // 64
inline constexpr std::size_t kPdoMaxEntries = kPdoMaxBytes;          // byte-aligned entries only

// One mapping entry as stored in 1600h.. / 1A00h.. (what a node reports or is told).
struct PdoMappingEntry {
  ObjectAddress object;
  std::uint8_t bit_length = 0;
  constexpr std::uint32_t to_u32() const {
    return std::uint32_t{object.index} << kPdoMappingIndexShift | std::uint32_t{object.sub} << kPdoMappingSubShift |
           bit_length;
  }
  static constexpr PdoMappingEntry from_u32(std::uint32_t value) {
    return {{static_cast<std::uint16_t>(value >> kPdoMappingIndexShift),
             static_cast<std::uint8_t>((value >> kPdoMappingSubShift) & kPdoMappingByteMask)},
            static_cast<std::uint8_t>(value & kPdoMappingByteMask)};
  }
  friend constexpr bool operator==(const PdoMappingEntry&, const PdoMappingEntry&) = default;
};

// The types pack/unpack support: CiA 301 UNSIGNED8/16/32, INTEGER8/16/32.
enum class PdoValueType : std::uint8_t { u8, i8, u16, i16, u32, i32 };

constexpr std::uint8_t bit_length(PdoValueType type) {
  switch (type) {
    case PdoValueType::u8:
    case PdoValueType::i8: return 8;
    case PdoValueType::u16:
    case PdoValueType::i16: return 16;
    case PdoValueType::u32:
    case PdoValueType::i32: return 32;
  }
  return 0;
}
constexpr bool is_signed(PdoValueType type) {
  return type == PdoValueType::i8 || type == PdoValueType::i16 || type == PdoValueType::i32;
}
constexpr std::int64_t min_value(PdoValueType type) {
  return is_signed(type) ? -(std::int64_t{1} << (bit_length(type) - 1)) : 0;
}
constexpr std::int64_t max_value(PdoValueType type) {
  return is_signed(type) ? (std::int64_t{1} << (bit_length(type) - 1)) - 1 : (std::int64_t{1} << bit_length(type)) - 1;
}

// A mapped object and its type.
struct PdoEntry {
  ObjectAddress object;
  PdoValueType type = PdoValueType::u8;
  constexpr PdoMappingEntry mapping_entry() const { return {object, bit_length(type)}; }
  friend constexpr bool operator==(const PdoEntry&, const PdoEntry&) = default;
};

enum class PdoErrorKind : std::uint8_t {
  too_many_entries,      // more than fit into 8 bytes
  too_many_bits,         // the objects add up to more than 64 bits
  not_byte_aligned,      // a bit length that is not a multiple of 8 (bit-level mapping)
  unsupported_length,    // a byte-aligned length other than 8, 16, 32 (or 0)
  value_count_mismatch,  // pack() got another number of values than there are entries
  value_out_of_range,    // a value the entry's type cannot hold
  payload_too_short,     // fewer bytes than mapped: CiA 301 EMCY 8210h
  wrong_frame_kind,      // not a classic data frame
};

struct PdoError {
  PdoErrorKind kind = PdoErrorKind::too_many_entries;
  std::size_t entry = 0;  // the entry concerned (0-based), where one is
  friend constexpr bool operator==(const PdoError&, const PdoError&) = default;
};

std::string describe(const PdoError& error);
std::ostream& operator<<(std::ostream& out, const PdoError& error);

// Raw mapping entries as a node stores them: every length byte-aligned and supported, at most
// 64 bits in all. (The check CiA 301 makes when sub 0 is written: abort 06040042h otherwise.)
Result<void, PdoError> validate_mapping(std::span<const PdoMappingEntry> entries);

using PdoPayload = BoundedBytes<kPdoMaxBytes>;

// The values of an unpacked PDO, in mapping order.
class PdoValues {
 public:
  std::size_t size() const { return size_; }
  std::int64_t operator[](std::size_t i) const { return values_[i]; }
  std::span<const std::int64_t> span() const { return {values_.data(), size_}; }
  // The PDO had more bytes than mapped: the first ones were used (CiA 301 lets the consumer
  // process them; it may report EMCY 8220h).
  bool length_exceeded() const { return length_exceeded_; }

 private:
  friend class PdoMapping;
  std::array<std::int64_t, kPdoMaxEntries> values_{};
  std::size_t size_ = 0;
  bool length_exceeded_ = false;
};

class PdoMapping {
 public:
  constexpr PdoMapping() = default;
  // At compile time (constexpr mappings such as the default PDOs, drivers/cia402/default_pdos.h): too
  // many entries or bits do not compile.
  consteval PdoMapping(std::initializer_list<PdoEntry> entries) {
    if (entries.size() > kPdoMaxEntries) throw std::invalid_argument("PdoMapping: more than 8 entries");
    for (const PdoEntry& entry : entries) {
      entries_[size_++] = entry;
      bits_ += canopen::bit_length(entry.type);
    }
    if (bits_ > kPdoMaxBits) throw std::invalid_argument("PdoMapping: more than 64 bits");
  }
  // At run time.
  static Result<PdoMapping, PdoError> from_entries(std::span<const PdoEntry> entries);

  constexpr std::span<const PdoEntry> entries() const { return {entries_.data(), size_}; }
  constexpr std::size_t size() const { return size_; }
  constexpr bool empty() const { return size_ == 0; }
  constexpr std::size_t bit_length() const { return bits_; }
  constexpr std::size_t byte_length() const { return bits_ / 8; }

  // values[i] for entries()[i]; value_count_mismatch or value_out_of_range (with its entry).
  Result<PdoPayload, PdoError> pack(std::span<const std::int64_t> values) const;
  Result<PdoPayload, PdoError> pack(std::initializer_list<std::int64_t> values) const {
    return pack(std::span<const std::int64_t>(values.begin(), values.size()));
  }
  // payload_too_short when the bytes do not cover the mapping.
  Result<PdoValues, PdoError> unpack(std::span<const std::uint8_t> payload) const;
  Result<PdoValues, PdoError> unpack(const CanFrame& frame) const;  // a classic data frame

  friend constexpr bool operator==(const PdoMapping& a, const PdoMapping& b) {
    if (a.size_ != b.size_) return false;
    for (std::size_t i = 0; i < a.size_; ++i) {
      if (!(a.entries_[i] == b.entries_[i])) return false;
    }
    return true;
  }

 private:
  std::array<PdoEntry, kPdoMaxEntries> entries_{};
  std::size_t size_ = 0;
  std::size_t bits_ = 0;
};

// ---- configuring a PDO on a node ---------------------------------------------------------------

// One SDO download of the configuration: the object and its value, little-endian.
struct SdoWrite {
  ObjectAddress object;
  BoundedBytes<4> data;
  friend bool operator==(const SdoWrite&, const SdoWrite&) = default;
};
std::ostream& operator<<(std::ostream& out, const SdoWrite& write);

// The CiA 301 7.2.2 PDO mapping procedure for PDO `pdo_number` of `direction`:
//   1. sub 1 of the communication record: the COB-ID with bit 31 set (PDO invalid)
//   2. sub 2: the transmission type (and, when set, sub 3 inhibit time, sub 5 event timer, which
//      may only change while the PDO is invalid)
//   3. sub 0 of the mapping record: 0 (mapping disabled)
//   4. subs 1..n: the mapping entries
//   5. sub 0: n (the node checks the mapping here)
//   6. sub 1: the COB-ID as given (bit 31 clear when communication.cob_id.valid, the usual case)
// Mapping a PDO takes place in NMT pre-operational. std::invalid_argument for a PDO number
// outside 1..512.
std::vector<SdoWrite> pdo_configuration_writes(PdoDirection direction, unsigned pdo_number,
                                               const PdoCommunication& communication, const PdoMapping& mapping);
// Switch a PDO off: its COB-ID with bit 31 set.
SdoWrite pdo_disable_write(PdoDirection direction, unsigned pdo_number, PdoCobId cob_id);

}  // namespace legbench::canopen
