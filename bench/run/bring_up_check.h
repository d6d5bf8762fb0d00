#pragma once
// A scenario the bench cannot bring up safely is refused before any drive is enabled (exit 2), the
// error at the key that is to blame, "FILE:LINE:COL: key.path: message" (config::ConfigError):
//   - a start pose beyond a joint's range (trajectory.joints.<joint>, its first via-point): the ramp would
//     drive the joint there;
//   - a ground that the hip robot cannot lift the foot clear of (contact.ground_y_m): clearing it by
//     bring_up.foot_clearance_m along the ramp needs more lift than bring_up.hip_lift_max_m;
//   - a belt faster than the bench's (contact.treadmill_speed_mps > bring_up.treadmill_speed_max_mps).
// A scenario made in code has no locations: the error then names the file only.

#include <legbench/bench/config/bench_config.h>
#include <legbench/bench/config/scenario.h>
#include <legbench/bench/run/bring_up.h>

namespace legbench::bench {

void check_bring_up(const config::Scenario& scenario, const config::BenchConfig& bench, const BringUpPlan& plan);

}  // namespace legbench::bench
