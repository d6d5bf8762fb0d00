#pragma once
// How the leg is brought up to a scenario's state at t = 0 whatever the gait's phase there (docs/bring-up.md).
//
// From connect to the end of ramp the hip robot holds the scenario's hip pose at t = 0 raised by `lift`,
// with the weight off the leg (w = 0) and the belt still: the ramp moves the joints with the foot in
// the air. The lift is what keeps the sole `foot_clearance_m` above the ground all along the ramp (a
// straight line in joint space from the pose the drives are homed at to the start pose), 0 when it
// clears anyway. The load phase then blends, minimum-jerk (min_jerk.h):
//   first half   the lift to 0: the foot comes straight down onto the scenario's start;
//   second half  the weight scale 0 -> 1: the load goes onto a leg that stands (a weight that rose while
//                the foot was in the air would drop the hip onto it);
// and the gait clock starts with the leg in the scenario's state at t = 0.
//
// The belt: a foot standing on a moving belt is dragged (the friction of the load on the heel, some
// 100 N m at the knee with 45 kg), and in the gait's lead-in the scenario's foot moves at rate x its
// speed. So the belt runs at the scenario's speed times the gait clock's rate when the foot is on the
// ground at t = 0 (a stance start: belt and foot move together from standstill), and reaches full speed
// in the load phase when it is in the air (a swing start: the belt is at speed before the foot lands,
// as the shipped gaits always had it).
//
// A load with nothing to blend (no lift, no weight at t = 0, the belt aside) lasts kTrivialLoad_s.

#include <legbench/bench/config/bench_config.h>
#include <legbench/bench/config/scenario.h>
#include <legbench/drivers/hip/hip_bring_up_pdo.h>
#include <legbench/plant/hip_offset.h>
#include <legbench/plant/leg_model.h>

namespace legbench::bench {

inline constexpr double kTrivialLoad_s = 0.1;

// The lowest point of the sole's spheres (heel, toe) in the world, m.
double sole_height_m(const plant::LegModel& model, const plant::JointVector& q, const plant::HipPose& hip);

struct BringUpPlan {
  double lift_m = 0.0;               // the hip above its scenario height from connect to the end of ramp
  double start_clearance_m = 0.0;    // the sole above the ground in the scenario's state at t = 0 (< 0: in it)
  double min_ramp_clearance_m = 0.0; // the sole's lowest over the ramp, hip not lifted
  bool belt_on_gait_clock = false;   // a stance start: the belt runs at speed x the gait clock's rate
  double belt_speed_mps = 0.0;       // the scenario's
  double start_weight_fraction = 0.0;  // w(0) (0 with a prescribed hip: nothing bears on the leg by it)
  double load_s = kTrivialLoad_s;    // the load phase
  bool has_ground = false;
};

// from_q: the pose the ramp starts from (where the drives are homed).
BringUpPlan plan_bring_up(const config::Scenario& scenario, const config::BenchConfig& bench,
                          const plant::JointVector& from_q);

// The set-point the hip robot is sent (and the daemon's model of the hip uses):
hip::BringUpSetPoint lifted_set_point(const BringUpPlan& plan);                 // connect .. ramp
hip::BringUpSetPoint load_set_point(const BringUpPlan& plan, double t_s);       // t into the load phase
hip::BringUpSetPoint gait_set_point(const BringUpPlan& plan, double clock_rate);  // gait and after
// The same as the offset of the plant's hip (with the lift's acceleration, which the PDO does not carry).
plant::HipOffset load_offset(const BringUpPlan& plan, double t_s);
plant::HipOffset to_offset(const hip::BringUpSetPoint& set_point);

}  // namespace legbench::bench
