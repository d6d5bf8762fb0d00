#include <legbench/bench/run/pose_ramp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <legbench/plant/number_text.h>

namespace legbench::bench {

PoseRamp::PoseRamp(const plant::JointVector& from, const plant::JointVector& to,
                   const plant::JointVector& max_speed_radps, double min_duration_s)
    : from_(from), to_(to), duration_s_(min_duration_s) {
  if (!(min_duration_s > 0.0)) throw std::invalid_argument("PoseRamp: the minimum duration must be > 0 s");
  if (!from.allFinite() || !to.allFinite()) throw std::invalid_argument("PoseRamp: poses must be finite");
  for (int j = 0; j < plant::kJointCount; ++j) {
    if (!(max_speed_radps[j] > 0.0)) {
      throw std::invalid_argument(std::string("PoseRamp: ") + plant::kJointNames[j] + " speed limit must be > 0 rad/s (got " +
                                  plant::number_text(max_speed_radps[j]) + ")");
    }
    duration_s_ = std::max(duration_s_, kQuinticPeakSpeedFactor * std::abs(to[j] - from[j]) / max_speed_radps[j]);
  }
}

JointReference PoseRamp::at(double t_s) const noexcept {
  double v = t_s / duration_s_;
  if (!(v > 0.0)) v = 0.0;  // before the start, and NaN
  if (v > 1.0) v = 1.0;
  const double s = v * v * v * (10.0 + v * (-15.0 + 6.0 * v));
  const double ds = 30.0 * v * v * (1.0 - v) * (1.0 - v) / duration_s_;
  const double dds = 60.0 * v * (1.0 - v) * (1.0 - 2.0 * v) / (duration_s_ * duration_s_);
  const plant::JointVector delta = to_ - from_;
  return {from_ + s * delta, ds * delta, dds * delta};
}

}  // namespace legbench::bench
