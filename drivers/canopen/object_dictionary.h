#pragma once
// The few object-dictionary things every CANopen message needs: the address of an object (index and
// sub-index, the SDO "multiplexer"), the standard objects of the communication profile area by name
// (CiA 301 7.5.2), and the little-endian transfer syntax of the basic integer types (CiA 301 7.1:
// multi-byte values travel least significant byte first).

#include <array>
#include <concepts>
#include <cstdint>
#include <iosfwd>
#include <span>
#include <string>
#include <type_traits>

#include <legbench/drivers/canopen/decode_error.h>
#include <legbench/drivers/canopen/result.h>

namespace legbench::canopen {

// An object of a node's object dictionary: 16-bit index, 8-bit sub-index.
struct ObjectAddress {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  friend constexpr auto operator<=>(const ObjectAddress&, const ObjectAddress&) = default;
};

std::string to_string(ObjectAddress object);  // "0x6065:00"
std::ostream& operator<<(std::ostream& out, ObjectAddress object);

// Standard objects of the communication profile area (CiA 301 7.5.2), by index.
namespace od {
inline constexpr std::uint16_t kDeviceType = 0x1000;                // UNSIGNED32, ro
inline constexpr std::uint16_t kErrorRegister = 0x1001;             // UNSIGNED8, ro (bits: emcy.h)
inline constexpr std::uint16_t kCobIdSync = 0x1005;                 // UNSIGNED32 (bits: sync.h)
inline constexpr std::uint16_t kCommunicationCyclePeriod = 0x1006;  // UNSIGNED32, microseconds
inline constexpr std::uint16_t kManufacturerDeviceName = 0x1008;    // VISIBLE_STRING
inline constexpr std::uint16_t kGuardTime = 0x100C;                 // UNSIGNED16, milliseconds
inline constexpr std::uint16_t kLifeTimeFactor = 0x100D;            // UNSIGNED8
inline constexpr std::uint16_t kCobIdEmcy = 0x1014;                 // UNSIGNED32 (bits: emcy.h)
inline constexpr std::uint16_t kConsumerHeartbeatTime = 0x1016;     // ARRAY of UNSIGNED32
inline constexpr std::uint16_t kProducerHeartbeatTime = 0x1017;     // UNSIGNED16, milliseconds
inline constexpr std::uint16_t kIdentity = 0x1018;                  // RECORD
inline constexpr std::uint16_t kSyncCounterOverflow = 0x1019;       // UNSIGNED8 (0, 2..240)
// PDO parameter records, one per PDO n = 1..512 at base + n - 1 (records: pdo.h).
inline constexpr std::uint16_t kRpdoCommunicationBase = 0x1400;
inline constexpr std::uint16_t kRpdoMappingBase = 0x1600;
inline constexpr std::uint16_t kTpdoCommunicationBase = 0x1800;
inline constexpr std::uint16_t kTpdoMappingBase = 0x1A00;

// Sub-index 0 of a record or array: the highest sub-index it supports (or the number of entries).
inline constexpr std::uint8_t kHighestSubIndex = 0;

// Sub-indices of the identity object 1018h, all UNSIGNED32.
inline constexpr std::uint8_t kIdentityVendorId = 1;
inline constexpr std::uint8_t kIdentityProductCode = 2;
inline constexpr std::uint8_t kIdentityRevisionNumber = 3;
inline constexpr std::uint8_t kIdentitySerialNumber = 4;

// One entry of the consumer heartbeat time array 1016h: bits 23..16 the producer's node-id, bits
// 15..0 the consumer time in milliseconds (0 = not monitored).
inline constexpr std::uint32_t kConsumerHeartbeatNodeShift = 16;
inline constexpr std::uint32_t kConsumerHeartbeatNodeMask = 0xFF;
inline constexpr std::uint32_t kConsumerHeartbeatTimeMask = 0xFFFF;
constexpr std::uint32_t consumer_heartbeat_entry(std::uint8_t node, std::uint16_t time_ms) {
  return (std::uint32_t{node} & kConsumerHeartbeatNodeMask) << kConsumerHeartbeatNodeShift | time_ms;
}
}  // namespace od

// The integer types of CiA 301 7.1 that this library moves in SDOs and PDOs.
template <typename T>
concept CanopenInteger =
    std::same_as<T, std::uint8_t> || std::same_as<T, std::uint16_t> || std::same_as<T, std::uint32_t> ||
    std::same_as<T, std::int8_t> || std::same_as<T, std::int16_t> || std::same_as<T, std::int32_t>;

// The value as it travels: least significant byte first, two's complement for signed types.
template <CanopenInteger T>
constexpr std::array<std::uint8_t, sizeof(T)> to_le_bytes(T value) {
  using Unsigned = std::make_unsigned_t<T>;
  auto bits = static_cast<Unsigned>(value);
  std::array<std::uint8_t, sizeof(T)> bytes{};
  for (std::uint8_t& byte : bytes) {
    byte = static_cast<std::uint8_t>(bits & 0xFFu);
    bits = static_cast<Unsigned>(bits >> 8);  // one byte further; `bits >> 8` on uint8 is 0
  }
  return bytes;
}

// The value of exactly sizeof(T) bytes.
template <CanopenInteger T>
constexpr T from_le_bytes(std::span<const std::uint8_t, sizeof(T)> bytes) {
  using Unsigned = std::make_unsigned_t<T>;
  std::uint32_t bits = 0;
  for (std::size_t i = sizeof(T); i-- > 0;) bits = (bits << 8) | bytes[i];
  return static_cast<T>(static_cast<Unsigned>(bits));  // modular conversion to signed (C++20)
}

// The same from a byte string of any length: DecodeError::wrong_length unless it has sizeof(T)
// bytes (an SDO upload of an UNSIGNED16 that returns 4 bytes is a mismatch worth knowing about).
template <CanopenInteger T>
constexpr Result<T, DecodeError> read_le(std::span<const std::uint8_t> bytes) {
  if (bytes.size() != sizeof(T)) return fail(DecodeError::wrong_length);
  return from_le_bytes<T>(bytes.template first<sizeof(T)>());
}

}  // namespace legbench::canopen
