#include <legbench/drivers/can/can_error.h>

#include <algorithm>
#include <cctype>

namespace legbench::can {

namespace {

constexpr std::array kErrorClasses{
    ErrorClass::tx_timeout, ErrorClass::lost_arbitration, ErrorClass::controller,
    ErrorClass::protocol,   ErrorClass::transceiver,      ErrorClass::no_ack,
    ErrorClass::bus_off,    ErrorClass::bus_error,        ErrorClass::restarted,
    ErrorClass::error_counters,
};

}  // namespace

std::span<const ErrorClass> all_error_classes() { return kErrorClasses; }

std::string_view error_class_name(ErrorClass error_class) {
  switch (error_class) {
    case ErrorClass::tx_timeout: return "tx_timeout";
    case ErrorClass::lost_arbitration: return "lostarb";
    case ErrorClass::controller: return "crtl";
    case ErrorClass::protocol: return "prot";
    case ErrorClass::transceiver: return "trx";
    case ErrorClass::no_ack: return "ack";
    case ErrorClass::bus_off: return "busoff";
    case ErrorClass::bus_error: return "buserror";
    case ErrorClass::restarted: return "restarted";
    case ErrorClass::error_counters: return "cnt";
  }
  return "unknown";
}

std::optional<ErrorClass> error_class_from_name(std::string_view name) {
  std::string normalized(name);
  std::ranges::transform(normalized, normalized.begin(), [](char c) {
    return c == '-' ? '_' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  });
  for (ErrorClass error_class : kErrorClasses) {
    if (error_class_name(error_class) == normalized) return error_class;
  }
  return std::nullopt;
}

std::string error_classes_to_string(ErrorClasses classes) {
  std::string text;
  for (ErrorClass error_class : kErrorClasses) {
    if (!classes.contains(error_class)) continue;
    if (!text.empty()) text += '|';
    text += error_class_name(error_class);
  }
  return text.empty() ? "none" : text;
}

std::array<std::uint8_t, CAN_ERR_DLC> ErrorDetails::to_bytes() const {
  std::array<std::uint8_t, CAN_ERR_DLC> data{};
  data[error_byte::kLostArbitrationBit] = lost_arbitration_bit;
  data[error_byte::kControllerStatus] = controller_status;
  data[error_byte::kProtocolType] = protocol_type;
  data[error_byte::kProtocolLocation] = protocol_location;
  data[error_byte::kTransceiverStatus] = transceiver_status;
  data[error_byte::kTxErrorCount] = tx_error_count;
  data[error_byte::kRxErrorCount] = rx_error_count;
  return data;
}

ErrorDetails ErrorDetails::from_bytes(std::span<const std::uint8_t> data) {
  auto at = [&](std::size_t i) -> std::uint8_t { return i < data.size() ? data[i] : 0; };
  ErrorDetails details;
  details.lost_arbitration_bit = at(error_byte::kLostArbitrationBit);
  details.controller_status = at(error_byte::kControllerStatus);
  details.protocol_type = at(error_byte::kProtocolType);
  details.protocol_location = at(error_byte::kProtocolLocation);
  details.transceiver_status = at(error_byte::kTransceiverStatus);
  details.tx_error_count = at(error_byte::kTxErrorCount);
  details.rx_error_count = at(error_byte::kRxErrorCount);
  return details;
}

}  // namespace legbench::can
