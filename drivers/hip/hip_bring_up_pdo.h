#pragma once
// The hip robot's bring-up set-point, a second RPDO to its node (drivers/hip/hip_time_pdo.h is the first).
//
// From connect to the end of the load phase the leg is not on the scenario's path: the hip is lifted so
// that the foot clears the ground, the weight is off the leg and the belt stands still (docs/bring-up.md).
// The robot's set-point is the scenario's state at the scenario clock's tau, changed by this PDO:
//
//   y = y_s(tau) + lift,   w = weight_scale * w_s(tau),   belt speed = belt_speed (not from tau)
//
// x and phi are the scenario's (the lifted state is the start pose raised straight up, so that the foot
// comes down onto the spot it will stand on). A synchronous RPDO2, COB-ID 300h + node-id, sent every SYNC
// with the clock, acted on at the SYNC:
//
//   bytes 0-1  lift, INTEGER16, 10 um (+-0.327 m)
//   bytes 2-3  d lift / dt, INTEGER16, 10 um/s
//   bytes 4-5  weight scale, UNSIGNED16, 1/10000 (1.0 = 10000: the scenario's weight fraction)
//   bytes 6-7  belt speed, UNSIGNED16, 0.1 mm/s (0..6.5 m/s; the belt moves toward world -X)
//
// The robot extrapolates the lift over a period with its rate; the acceleration it needs for its own
// feed-forward it takes from successive rates. Objects 2101h:01-04 (manufacturer area).

#include <cstdint>
#include <optional>

#include <legbench/drivers/can/can_frame.h>
#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/drivers/canopen/pdo.h>

namespace legbench::hip {

inline constexpr std::uint16_t kBringUpIndex = 0x2101;
inline constexpr canopen::PdoMapping kBringUpMapping{
    {{kBringUpIndex, 0x01}, canopen::PdoValueType::i16},
    {{kBringUpIndex, 0x02}, canopen::PdoValueType::i16},
    {{kBringUpIndex, 0x03}, canopen::PdoValueType::u16},
    {{kBringUpIndex, 0x04}, canopen::PdoValueType::u16},
};
inline constexpr double kLiftUnit_m = 10e-6;
inline constexpr double kLiftRateUnit_mps = 10e-6;
inline constexpr double kWeightScaleUnit = 1e-4;
inline constexpr double kBeltSpeedUnit_mps = 1e-4;

struct BringUpSetPoint {
  double lift_m = 0.0;        // the hip above the scenario's height
  double lift_mps = 0.0;      // its rate
  double weight_scale = 1.0;  // times the scenario's weight fraction
  double belt_mps = 0.0;      // the belt's speed
  friend bool operator==(const BringUpSetPoint&, const BringUpSetPoint&) = default;
};

std::uint32_t bring_up_cob_id(canopen::NodeId node);  // 300h + node-id

// Values out of range are clamped (NaN as 0).
can::CanFrame encode_bring_up(canopen::NodeId node, const BringUpSetPoint& set_point);
// Nothing for another frame or one of the wrong length.
std::optional<BringUpSetPoint> decode_bring_up(canopen::NodeId node, const can::CanFrame& frame);

}  // namespace legbench::hip
