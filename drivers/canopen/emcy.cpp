#include <legbench/drivers/canopen/emcy.h>

#include <cstdio>
#include <utility>

#include <legbench/drivers/canopen/object_dictionary.h>

namespace legbench::canopen {

namespace {

struct CodeName {
  std::uint16_t code;
  std::string_view name;
};

// Codes with their own names: CiA 301 Table 21, CiA 402, and the Maxon EPOS4 CAN codes.
constexpr CodeName kCodeNames[] = {
    {emcy_code::kNoError, "error reset or no error"},
    {emcy_code::kGenericError, "generic error"},
    {emcy_code::kContinuousOverCurrent, "continuous over-current"},
    {emcy_code::kDcLinkOverVoltage, "DC link over-voltage"},
    {emcy_code::kDcLinkUnderVoltage, "DC link under-voltage"},
    {emcy_code::kPositionSensor, "position sensor error"},
    {emcy_code::kExcessTemperatureDevice, "excess temperature device"},
    {emcy_code::kCanOverrun, "CAN overrun (objects lost)"},
    {emcy_code::kCanErrorPassive, "CAN in error passive mode"},
    {emcy_code::kLifeGuardOrHeartbeat, "life guard error or heartbeat error"},
    {emcy_code::kRecoveredFromBusOff, "recovered from bus off"},
    {emcy_code::kCanIdCollision, "CAN-ID collision"},
    {emcy_code::kCanBusOff, "CAN bus off (vendor specific: Maxon EPOS4)"},
    {emcy_code::kPdoLengthError, "PDO not processed due to length error"},
    {emcy_code::kPdoLengthExceeded, "PDO length exceeded"},
    {emcy_code::kUnexpectedSyncLength, "unexpected SYNC data length"},
    {emcy_code::kRpdoTimeout, "RPDO timeout"},
    {emcy_code::kFollowingError, "following error"},
};

// Sub-classes by high byte (CiA 301 Table 21: xxNN where the high byte is given).
constexpr CodeName kHighByteClasses[] = {
    {0x2100, "current, device input side"},
    {0x2200, "current inside the device"},
    {0x2300, "current, device output side"},
    {0x3100, "mains voltage"},
    {0x3200, "voltage inside the device"},
    {0x3300, "output voltage"},
    {0x4100, "ambient temperature"},
    {0x4200, "device temperature"},
    {0x6100, "internal software"},
    {0x6200, "user software"},
    {0x6300, "data set"},
    {0x8100, "communication"},
    {0x8200, "protocol error"},
    {0xF000, "additional functions"},
    {0xFF00, "device specific"},
};

// Classes by top nibble.
constexpr std::string_view kNibbleClasses[16] = {
    "error reset or no error",      // 0xxxh (only 0000h and 00xxh are defined)
    "generic error",                // 1xxxh
    "current",                      // 2xxxh
    "voltage",                      // 3xxxh
    "temperature",                  // 4xxxh
    "device hardware",              // 5xxxh
    "device software",              // 6xxxh
    "additional modules",           // 7xxxh
    "monitoring / communication",   // 8xxxh
    "external error",               // 9xxxh
    "unassigned error code class",  // Axxxh
    "unassigned error code class",  // Bxxxh
    "unassigned error code class",  // Cxxxh
    "unassigned error code class",  // Dxxxh
    "unassigned error code class",  // Exxxh
    "additional functions",         // Fxxxh
};

constexpr std::uint16_t kHighByte = 0xFF00;
constexpr unsigned kNibbleShift = 12;

constexpr std::pair<std::uint8_t, std::string_view> kRegisterBits[] = {
    {kErrorRegisterGeneric, "generic"},
    {kErrorRegisterCurrent, "current"},
    {kErrorRegisterVoltage, "voltage"},
    {kErrorRegisterTemperature, "temperature"},
    {kErrorRegisterCommunication, "communication"},
    {kErrorRegisterDeviceProfile, "device profile"},
    {kErrorRegisterReserved, "reserved bit 6"},
    {kErrorRegisterManufacturer, "manufacturer"},
};

}  // namespace

CanFrame encode_emcy(const EmcyMessage& message) {
  const auto code = to_le_bytes(message.error_code);
  const auto& m = message.manufacturer;
  return CanFrame::data(cob_id(CobFunction::emcy, message.node), IdFormat::standard,
                        {code[0], code[1], message.error_register, m[0], m[1], m[2], m[3], m[4]});
}

Result<EmcyMessage, DecodeError> decode_emcy(const CanFrame& frame) {
  if (!is_classic_standard_data(frame)) return fail(DecodeError::wrong_frame_kind);
  const CobIdInfo info = classify(frame.id());
  if (info.function != CobFunction::emcy) return fail(DecodeError::wrong_cob_id);
  const auto payload = frame.payload();
  if (payload.size() != kEmcyLength) return fail(DecodeError::wrong_length);
  EmcyMessage message{*NodeId::from(info.node)};
  message.error_code = from_le_bytes<std::uint16_t>(payload.first<2>());
  message.error_register = payload[2];
  for (std::size_t i = 0; i < kEmcyManufacturerLength; ++i) message.manufacturer[i] = payload[3 + i];
  return message;
}

std::string_view emcy_code_name(std::uint16_t error_code) {
  for (const CodeName& entry : kCodeNames) {
    if (entry.code == error_code) return entry.name;
  }
  for (const CodeName& entry : kHighByteClasses) {
    if (entry.code == (error_code & kHighByte)) return entry.name;
  }
  return kNibbleClasses[error_code >> kNibbleShift];
}

std::string describe_error_register(std::uint8_t error_register) {
  if (error_register == 0) return "none";
  std::string text;
  for (const auto& [bit, name] : kRegisterBits) {
    if ((error_register & bit) == 0) continue;
    if (!text.empty()) text += ", ";
    text += name;
  }
  return text;
}

std::string describe(const EmcyMessage& message) {
  char head[64];
  std::snprintf(head, sizeof head, "EMCY node %u: 0x%04X ", unsigned{message.node.value()},
                unsigned{message.error_code});
  char reg[32];
  std::snprintf(reg, sizeof reg, ", error register 0x%02X (", unsigned{message.error_register});
  std::string text = std::string(head) + std::string(emcy_code_name(message.error_code)) + reg +
                     describe_error_register(message.error_register) + "), manufacturer";
  for (const std::uint8_t byte : message.manufacturer) {
    char hex[4];
    std::snprintf(hex, sizeof hex, " %02X", unsigned{byte});
    text += hex;
  }
  return text;
}

}  // namespace legbench::canopen
