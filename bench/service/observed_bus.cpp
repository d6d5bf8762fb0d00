// ObservedBus: see observed_bus.h.

#include <legbench/bench/service/observed_bus.h>

#include <legbench/drivers/can/bit_timing.h>
#include <legbench/drivers/can/can_error.h>

namespace legbench::service {

can::SendResult ObservedBus::send(const can::CanFrame& frame) {
  const can::SendResult result = bus_->send(frame);
  if (result.ok()) bits_ += can::worst_case_frame_bits(frame).total();
  return result;
}

can::ReceiveResult ObservedBus::receive(can::CanFrame& frame, std::chrono::nanoseconds timeout) {
  const can::ReceiveResult result = bus_->receive(frame, timeout);
  if (!result.ok()) return result;
  if (frame.is_error() && frame.error_classes().contains(can::ErrorClass::error_counters)) {
    const can::ErrorDetails details = frame.error_details();
    tx_errors_ = details.tx_error_count;
    rx_errors_ = details.rx_error_count;
  }
  if (!frame.is_error()) {
    bits_ += can::worst_case_frame_bits(frame).total();
    // 701h..77Fh: heartbeat or boot-up of node 1..127 (CiA 301 7.2.8.3.2).
    const std::uint32_t id = frame.id();
    if (!frame.is_remote() && id > 0x700 && id <= 0x77F) heartbeat_[id - 0x700] = std::chrono::steady_clock::now();
  }
  return result;
}

}  // namespace legbench::service
