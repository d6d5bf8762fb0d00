#include <legbench/drivers/can/bus.h>

namespace legbench::can {

std::string_view to_string(SendStatus status) {
  switch (status) {
    case SendStatus::sent: return "sent";
    case SendStatus::would_block: return "would block (transmit queue full)";
    case SendStatus::not_supported: return "not supported by this bus";
    case SendStatus::link_down: return "link down";
    case SendStatus::failed: return "failed";
  }
  return "unknown";
}

std::string_view to_string(ReceiveStatus status) {
  switch (status) {
    case ReceiveStatus::received: return "received";
    case ReceiveStatus::timed_out: return "timed out";
    case ReceiveStatus::link_down: return "link down";
    case ReceiveStatus::failed: return "failed";
  }
  return "unknown";
}

}  // namespace legbench::can
