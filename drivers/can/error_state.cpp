#include <legbench/drivers/can/error_state.h>

#include <algorithm>

namespace legbench::can {

namespace {

constexpr std::uint8_t kPassiveBits = CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE;
constexpr std::uint8_t kWarningBits = CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING;

ErrorState state_from_counters(std::uint8_t tx_count, std::uint8_t rx_count) {
  const int worst = std::max(tx_count, rx_count);
  if (worst >= CAN_ERROR_PASSIVE_THRESHOLD) return ErrorState::error_passive;
  if (worst >= CAN_ERROR_WARNING_THRESHOLD) return ErrorState::error_warning;
  return ErrorState::error_active;
}

}  // namespace

std::string_view to_string(ErrorState state) {
  switch (state) {
    case ErrorState::error_active: return "error-active";
    case ErrorState::error_warning: return "error-warning";
    case ErrorState::error_passive: return "error-passive";
    case ErrorState::bus_off: return "bus-off";
  }
  return "unknown";
}

ErrorState next_error_state(ErrorState current, const CanFrame& frame) {
  if (!frame.is_error()) return current;
  const ErrorClasses classes = frame.error_classes();
  const ErrorDetails details = frame.error_details();
  if (classes.contains(ErrorClass::bus_off)) return ErrorState::bus_off;
  if (classes.contains(ErrorClass::restarted)) return ErrorState::error_active;
  if (current == ErrorState::bus_off) return current;
  if (classes.contains(ErrorClass::controller)) {
    // Drivers report the state they reached; "back to active" wins over stale warning bits.
    if ((details.controller_status & CAN_ERR_CRTL_ACTIVE) != 0) return ErrorState::error_active;
    if ((details.controller_status & kPassiveBits) != 0) return ErrorState::error_passive;
    if ((details.controller_status & kWarningBits) != 0) return ErrorState::error_warning;
  }
  if (classes.contains(ErrorClass::error_counters)) {
    return state_from_counters(details.tx_error_count, details.rx_error_count);
  }
  return current;
}

}  // namespace legbench::can
