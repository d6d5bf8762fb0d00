#include <legbench/drivers/hip/hip_bring_up_pdo.h>

#include <cmath>
#include <limits>

namespace legbench::hip {

namespace {

template <typename Int>
std::int64_t clamped_units(double value, double unit) {
  const double units = std::round(value / unit);
  if (!(units == units)) return 0;
  if (units < static_cast<double>(std::numeric_limits<Int>::min())) return std::numeric_limits<Int>::min();
  if (units > static_cast<double>(std::numeric_limits<Int>::max())) return std::numeric_limits<Int>::max();
  return static_cast<std::int64_t>(units);
}

}  // namespace

std::uint32_t bring_up_cob_id(canopen::NodeId node) { return canopen::kCobIdRpdo2Base + node.value(); }

can::CanFrame encode_bring_up(canopen::NodeId node, const BringUpSetPoint& s) {
  const std::int64_t values[] = {
      clamped_units<std::int16_t>(s.lift_m, kLiftUnit_m),
      clamped_units<std::int16_t>(s.lift_mps, kLiftRateUnit_mps),
      clamped_units<std::uint16_t>(s.weight_scale, kWeightScaleUnit),
      clamped_units<std::uint16_t>(s.belt_mps, kBeltSpeedUnit_mps),
  };
  const auto payload = kBringUpMapping.pack(values);  // in range by construction
  return can::CanFrame::data(bring_up_cob_id(node), can::IdFormat::standard, payload.value().span());
}

std::optional<BringUpSetPoint> decode_bring_up(canopen::NodeId node, const can::CanFrame& frame) {
  if (frame.kind() != can::FrameKind::data || frame.is_extended() || frame.id() != bring_up_cob_id(node)) {
    return std::nullopt;
  }
  const auto values = kBringUpMapping.unpack(frame);
  if (!values) return std::nullopt;
  const canopen::PdoValues& v = values.value();
  return BringUpSetPoint{static_cast<double>(v[0]) * kLiftUnit_m, static_cast<double>(v[1]) * kLiftRateUnit_mps,
                         static_cast<double>(v[2]) * kWeightScaleUnit, static_cast<double>(v[3]) * kBeltSpeedUnit_mps};
}

}  // namespace legbench::hip
