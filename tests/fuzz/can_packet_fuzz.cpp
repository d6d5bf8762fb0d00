// Packets of the virtual bus (drivers/can/can_frame.h CanFrame::decode): what a hub or a VirtualBus
// receives from its socket, any bytes. The throwing and the counting decoder agree, and a frame that
// decoded encodes to a packet that decodes to the same frame.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <span>

#include <legbench/drivers/can/can_frame.h>

using legbench::can::CanFrame;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> packet(reinterpret_cast<const std::byte*>(data), size);
  const std::optional<CanFrame> counted = CanFrame::try_decode(packet);
  std::optional<CanFrame> thrown;
  try {
    thrown = CanFrame::decode(packet);
  } catch (const legbench::can::FrameError&) {
  }
  if (counted != thrown) std::abort();
  if (!counted) return 0;

  alignas(canfd_frame) std::array<std::byte, legbench::can::kFdWireSize> wire{};
  const std::size_t written = counted->encode(wire);
  if (written != counted->wire_size()) std::abort();
  const std::optional<CanFrame> again = CanFrame::try_decode(std::span<const std::byte>(wire.data(), written));
  if (again != counted) std::abort();
  return 0;
}
