#pragma once
// A receive filter in the kernel's own form (struct can_filter): a frame passes when
//   (frame's can_id & mask) == (filter's can_id & mask)
// where both can_ids carry the CAN_EFF_FLAG / CAN_RTR_FLAG bits. The helpers put the format bit in
// the mask, so that a standard-id filter does not also match the extended id with the same number.
// Error frames are not subject to filters; a bus always delivers them.

#include <linux/can.h>

#include <cstdint>

#include <legbench/drivers/can/can_frame.h>

namespace legbench::can {

struct CanFilter {
  canid_t can_id = 0;
  canid_t can_mask = 0;  // 0: every frame passes

  static constexpr CanFilter standard(std::uint32_t id, std::uint32_t mask = kStandardIdMask) {
    return {id & kStandardIdMask, (mask & kStandardIdMask) | CAN_EFF_FLAG};
  }
  static constexpr CanFilter extended(std::uint32_t id, std::uint32_t mask = kExtendedIdMask) {
    return {(id & kExtendedIdMask) | CAN_EFF_FLAG, (mask & kExtendedIdMask) | CAN_EFF_FLAG};
  }
  static constexpr CanFilter accept_all() { return {0, 0}; }

  // The kernel's rule, for buses that filter in user space.
  bool matches(const CanFrame& frame) const {
    canid_t frame_id = frame.id();
    if (frame.is_extended()) frame_id |= CAN_EFF_FLAG;
    if (frame.is_remote()) frame_id |= CAN_RTR_FLAG;
    return (frame_id & can_mask) == (can_id & can_mask);
  }

  friend constexpr bool operator==(const CanFilter&, const CanFilter&) = default;
};

}  // namespace legbench::can
