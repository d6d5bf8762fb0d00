#pragma once
// ObservedBus: a bus connection that notes what it carries for the service's watch — when each node's
// heartbeat last came, and the bits sent and received (the bus load between runs) — and passes every
// frame on unchanged to the master that uses it.

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>

#include <legbench/drivers/can/bus.h>

namespace legbench::service {

class ObservedBus final : public can::Bus {
 public:
  explicit ObservedBus(std::unique_ptr<can::Bus> bus) : bus_(std::move(bus)) {}

  std::string_view name() const override { return bus_->name(); }
  bool supports_fd() const override { return bus_->supports_fd(); }
  can::SendResult send(const can::CanFrame& frame) override;
  can::ReceiveResult receive(can::CanFrame& frame, std::chrono::nanoseconds timeout) override;
  int poll_fd() const override { return bus_->poll_fd(); }
  void set_filters(std::span<const can::CanFilter> filters) override { bus_->set_filters(filters); }
  can::ErrorState error_state() const override { return bus_->error_state(); }

  // steady_clock time of node's last heartbeat (or boot-up); zero: none yet.
  std::chrono::steady_clock::time_point last_heartbeat(unsigned node) const { return heartbeat_.at(node); }
  // Bits on the bus so far (both ways, with the frames' overhead).
  std::uint64_t bits() const { return bits_; }
  // The controller's transmit / receive error counters (TEC, REC) as the last error frame that carried
  // them said (class cnt, data[6..7]); none until one has.
  std::optional<std::uint8_t> tx_error_count() const { return tx_errors_; }
  std::optional<std::uint8_t> rx_error_count() const { return rx_errors_; }

 private:
  std::unique_ptr<can::Bus> bus_;
  std::array<std::chrono::steady_clock::time_point, 128> heartbeat_{};
  std::uint64_t bits_ = 0;
  std::optional<std::uint8_t> tx_errors_;
  std::optional<std::uint8_t> rx_errors_;
};

}  // namespace legbench::service
