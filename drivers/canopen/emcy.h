#pragma once
// Emergency object (EMCY), CiA 301 7.2.7: a node's report of an error that occurred or was reset,
// on COB-ID 080h + node-id (object 1014h). Eight bytes:
//   bytes 0-1  emergency error code, UNSIGNED16 little-endian (CiA 301 Table 21, profiles add
//              theirs: CiA 402 8611h following error; vendors add theirs in the ranges of a class)
//   byte  2    the error register, object 1001h
//   bytes 3-7  manufacturer-specific error field
// An error code of 0000h ("error reset or no error") says an error has gone.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/drivers/canopen/decode_error.h>
#include <legbench/drivers/canopen/result.h>

namespace legbench::canopen {

inline constexpr std::size_t kEmcyLength = 8;
inline constexpr std::size_t kEmcyManufacturerLength = 5;
// Object 1014h (COB-ID EMCY): bit 31 set = the node sends no EMCY.
inline constexpr std::uint32_t kEmcyCobIdInvalidBit = 1u << 31;

// Bits of the error register, CiA 301 object 1001h. Bit 6 is reserved (0).
inline constexpr std::uint8_t kErrorRegisterGeneric = 1u << 0;  // set whenever any error is present
inline constexpr std::uint8_t kErrorRegisterCurrent = 1u << 1;
inline constexpr std::uint8_t kErrorRegisterVoltage = 1u << 2;
inline constexpr std::uint8_t kErrorRegisterTemperature = 1u << 3;
inline constexpr std::uint8_t kErrorRegisterCommunication = 1u << 4;  // overrun, error state
inline constexpr std::uint8_t kErrorRegisterDeviceProfile = 1u << 5;
inline constexpr std::uint8_t kErrorRegisterReserved = 1u << 6;
inline constexpr std::uint8_t kErrorRegisterManufacturer = 1u << 7;

// Emergency error codes that legbench acts on or names; the classes of CiA 301 Table 21 name the rest.
namespace emcy_code {
inline constexpr std::uint16_t kNoError = 0x0000;  // error reset or no error
inline constexpr std::uint16_t kGenericError = 0x1000;
inline constexpr std::uint16_t kContinuousOverCurrent = 0x2310;  // CiA 402; Maxon: over-current
inline constexpr std::uint16_t kDcLinkOverVoltage = 0x3210;
inline constexpr std::uint16_t kDcLinkUnderVoltage = 0x3220;
inline constexpr std::uint16_t kExcessTemperatureDevice = 0x4210;
inline constexpr std::uint16_t kPositionSensor = 0x7320;  // CiA 402: position sensor error
inline constexpr std::uint16_t kCanOverrun = 0x8110;            // objects lost
inline constexpr std::uint16_t kCanErrorPassive = 0x8120;       // Maxon EPOS4: CAN passive mode error
inline constexpr std::uint16_t kLifeGuardOrHeartbeat = 0x8130;  // life guard error or heartbeat error
inline constexpr std::uint16_t kRecoveredFromBusOff = 0x8140;
inline constexpr std::uint16_t kCanIdCollision = 0x8150;
inline constexpr std::uint16_t kCanBusOff = 0x81FD;       // Maxon EPOS4: CAN bus turned off
inline constexpr std::uint16_t kPdoLengthError = 0x8210;  // PDO not processed: length error
inline constexpr std::uint16_t kPdoLengthExceeded = 0x8220;
inline constexpr std::uint16_t kUnexpectedSyncLength = 0x8240;
inline constexpr std::uint16_t kRpdoTimeout = 0x8250;
inline constexpr std::uint16_t kFollowingError = 0x8611;  // CiA 402 positioning controller
}  // namespace emcy_code

struct EmcyMessage {
  NodeId node;
  std::uint16_t error_code = emcy_code::kNoError;
  std::uint8_t error_register = 0;
  std::array<std::uint8_t, kEmcyManufacturerLength> manufacturer{};
  bool is_error_reset() const { return error_code == emcy_code::kNoError; }
  friend bool operator==(const EmcyMessage&, const EmcyMessage&) = default;
};

CanFrame encode_emcy(const EmcyMessage& message);
// A data frame on 081h..0FFh of exactly 8 bytes (CiA 301 7.2.7.3.1).
Result<EmcyMessage, DecodeError> decode_emcy(const CanFrame& frame);

// The name of an error code: the code's own name when it is one of the above, otherwise the name
// of its class (by high byte, then by the top nibble: 2xxxh current, 8xxxh monitoring /
// communication, FFxxh device specific ...). Never empty, never allocates.
std::string_view emcy_code_name(std::uint16_t error_code);
// "generic, current" for 03h; "none" for 0.
std::string describe_error_register(std::uint8_t error_register);
// "EMCY node 2: 0x8611 following error, error register 0x21 (generic, device profile), manufacturer 00 00 00 00 00"
std::string describe(const EmcyMessage& message);

}  // namespace legbench::canopen
