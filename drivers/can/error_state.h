#pragma once
// The fault-confinement state of a CAN controller (ISO 11898-1 clause 12), followed from the error
// frames it reports. A bus tracks it so that the supervisor can ask "are we bus-off?" without
// decoding error frames itself.

#include <cstdint>
#include <string_view>

#include <legbench/drivers/can/can_frame.h>

namespace legbench::can {

enum class ErrorState : std::uint8_t {
  error_active,   // both error counters below 96: normal operation
  error_warning,  // a counter reached 96 (CAN_ERROR_WARNING_THRESHOLD): still active, a warning
  error_passive,  // a counter reached 128 (CAN_ERROR_PASSIVE_THRESHOLD): passive error flags only
  bus_off,        // TX counter reached 256: the controller takes no part in bus traffic
};

std::string_view to_string(ErrorState state);

// The state after `frame`. Frames that are not error frames, or whose classes say nothing about the
// state (lost arbitration, a protocol violation alone), leave `current` unchanged. Only a restart
// leaves bus-off, as on a real controller.
ErrorState next_error_state(ErrorState current, const CanFrame& frame);

}  // namespace legbench::can
