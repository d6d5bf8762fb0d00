#pragma once
// A socket that moves along via-point trajectories: hip centre x_m, y_m (m), thigh angle (rad) and the
// weight fraction w(t) of the loaded mode. Each coordinate keeps its own mode and cycle.

#include <optional>

#include <legbench/plant/hip_motion.h>
#include <legbench/plant/trajectory.h>

namespace legbench::plant {

struct HipTrajectories {
  std::optional<ViaPointTrajectory> x_m = std::nullopt;              // absent = 0
  std::optional<ViaPointTrajectory> y_m = std::nullopt;              // absent = 0
  std::optional<ViaPointTrajectory> thigh_rad = std::nullopt;        // absent = 0
  std::optional<ViaPointTrajectory> weight_fraction = std::nullopt;  // absent = 1; via-point values within [0, 1]
};

class HipTrajectory final : public HipMotionSource {
 public:
  HipTrajectory() = default;  // a fixed hip at the origin, thigh vertical, full weight on the leg
  // Throws std::invalid_argument if a weight_fraction via-point value is outside [0, 1].
  explicit HipTrajectory(HipTrajectories trajectories);
  HipTrajectory(std::optional<ViaPointTrajectory> x_m, std::optional<ViaPointTrajectory> y_m,
                std::optional<ViaPointTrajectory> thigh_rad,
                std::optional<ViaPointTrajectory> weight_fraction = std::nullopt);

  // Allocation-free.
  HipState at(double t_s) const override;
  // The weight_fraction trajectory sampled in its own mode, clamped to [0, 1] (a spline may overshoot).
  double weight_fraction(double t_s) const override;

  const HipTrajectories& trajectories() const { return trajectories_; }

 private:
  HipTrajectories trajectories_;
};

}  // namespace legbench::plant
