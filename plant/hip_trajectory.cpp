#include <legbench/plant/hip_trajectory.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include <legbench/plant/number_text.h>

namespace legbench::plant {

namespace {

TrajectorySample sample_or_zero(const std::optional<ViaPointTrajectory>& trajectory, double t_s) noexcept {
  return trajectory ? trajectory->sample(t_s) : TrajectorySample{};
}

}  // namespace

HipTrajectory::HipTrajectory(HipTrajectories trajectories) : trajectories_(std::move(trajectories)) {
  if (trajectories_.weight_fraction) {
    for (const ViaPoint& p : trajectories_.weight_fraction->points()) {
      if (!(p.value >= 0.0 && p.value <= 1.0)) {
        throw std::invalid_argument("weight_fraction values must be within [0, 1] (got " + number_text(p.value) +
                                    " at t = " + number_text(p.t_s) + ")");
      }
    }
  }
}

HipTrajectory::HipTrajectory(std::optional<ViaPointTrajectory> x_m, std::optional<ViaPointTrajectory> y_m,
                             std::optional<ViaPointTrajectory> thigh_rad,
                             std::optional<ViaPointTrajectory> weight_fraction)
    : HipTrajectory(HipTrajectories{std::move(x_m), std::move(y_m), std::move(thigh_rad), std::move(weight_fraction)}) {}

HipState HipTrajectory::at(double t_s) const {
  const TrajectorySample x = sample_or_zero(trajectories_.x_m, t_s);
  const TrajectorySample y = sample_or_zero(trajectories_.y_m, t_s);
  const TrajectorySample thigh = sample_or_zero(trajectories_.thigh_rad, t_s);
  HipState state;
  state.position_m = {x.value, y.value};
  state.velocity_mps = {x.rate, y.rate};
  state.acceleration_mps2 = {x.acceleration, y.acceleration};
  state.thigh_rad = thigh.value;
  state.thigh_radps = thigh.rate;
  state.thigh_radps2 = thigh.acceleration;
  return state;
}

double HipTrajectory::weight_fraction(double t_s) const {
  if (!trajectories_.weight_fraction) return 1.0;
  return std::clamp(trajectories_.weight_fraction->sample(t_s).value, 0.0, 1.0);
}

}  // namespace legbench::plant
