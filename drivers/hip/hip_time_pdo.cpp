#include <legbench/drivers/hip/hip_time_pdo.h>

#include <cmath>
#include <limits>

namespace legbench::hip {

namespace {

std::int64_t clamped(double value, std::int64_t lo, std::int64_t hi) {
  if (!(value == value)) return 0;
  const double rounded = std::round(value);
  if (rounded < static_cast<double>(lo)) return lo;
  if (rounded > static_cast<double>(hi)) return hi;
  return static_cast<std::int64_t>(rounded);
}

}  // namespace

std::uint32_t scenario_clock_cob_id(canopen::NodeId node) { return canopen::kCobIdRpdo1Base + node.value(); }

can::CanFrame encode_scenario_clock(canopen::NodeId node, const ScenarioClock& clock) {
  constexpr std::uint64_t kTickMask = 0xFFFFFFFFu;  // UNSIGNED32 wraps
  const double units = clock.tau_s / kTimeUnit_s;
  const bool representable = units >= 0.0 && units < 9.0e18;  // false for NaN too
  const std::int64_t ticks =
      representable ? static_cast<std::int64_t>(static_cast<std::uint64_t>(std::llround(units)) & kTickMask) : 0;
  const std::int64_t values[] = {
      ticks,
      clamped(clock.rate / kRateUnit, std::numeric_limits<std::int16_t>::min(), std::numeric_limits<std::int16_t>::max()),
      clamped(clock.rate_per_s / kRateChangeUnit_per_s, std::numeric_limits<std::int16_t>::min(),
              std::numeric_limits<std::int16_t>::max()),
  };
  const auto payload = kScenarioClockMapping.pack(values);  // in range by construction
  return can::CanFrame::data(scenario_clock_cob_id(node), can::IdFormat::standard, payload.value().span());
}

std::optional<ScenarioClock> decode_scenario_clock(canopen::NodeId node, const can::CanFrame& frame) {
  if (frame.kind() != can::FrameKind::data || frame.is_extended() || frame.id() != scenario_clock_cob_id(node)) {
    return std::nullopt;
  }
  const auto values = kScenarioClockMapping.unpack(frame);
  if (!values) return std::nullopt;
  const canopen::PdoValues& v = values.value();
  return ScenarioClock{static_cast<double>(v[0]) * kTimeUnit_s, static_cast<double>(v[1]) * kRateUnit,
                           static_cast<double>(v[2]) * kRateChangeUnit_per_s};
}

}  // namespace legbench::hip
