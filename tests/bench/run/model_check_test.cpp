// The model check on a recording of an exact leg: the angles sampled at each SYNC and the torque an
// ideal drive reports (the mean over the period before the row of the drive torque the model needs
// along the exact motion). Such a leg is its model, so what is left is the check's own error: how well
// it recovers the motion from the sampled angles and times the prediction. The motion changes its
// acceleration quickly (a 6 Hz harmonic, faster than the knee's terminal swing), where a fit that
// holds the acceleration of row k for the mid-period before it reads a residual of its own.
#include <legbench/bench/report/model_check.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include <legbench/bench/config/drive_data.h>
#include <legbench/bench/run/feedforward_model.h>

namespace {

using namespace legbench;
using plant::JointVector;
using plant::kJointCount;
using plant::kJointNames;

constexpr double kPeriod_s = 0.002;
constexpr int kRows = 1500;  // 3 s

// The exact motion: per joint a slow swing and a fast harmonic (rad, rad/s, rad/s^2 at t).
plant::JointTrajectorySample exact_motion(double t) {
  constexpr double w1 = 2.0 * std::numbers::pi * 0.9, w2 = 2.0 * std::numbers::pi * 6.0;
  const JointVector a1(0.5, 0.2, 0.05), a2(0.05, 0.02, 0.005);
  plant::JointTrajectorySample m;
  for (int j = 0; j < kJointCount; ++j) {
    m.q[j] = a1[j] * std::sin(w1 * t) + a2[j] * std::sin(w2 * t + 0.3);
    m.qd[j] = a1[j] * w1 * std::cos(w1 * t) + a2[j] * w2 * std::cos(w2 * t + 0.3);
    m.qdd[j] = -a1[j] * w1 * w1 * std::sin(w1 * t) - a2[j] * w2 * w2 * std::sin(w2 * t + 0.3);
  }
  m.q[0] += 0.6;  // the knee flexed, off its stop
  return m;
}

// The hip swings the thigh (its coupling into the joints is in the prediction as in the reported torque)
// and, when it translates, moves up and down by 10 mm at 3 Hz (as a bench's axis rings).
class SwingingThigh final : public plant::HipMotionSource {
 public:
  explicit SwingingThigh(bool translates = false) : translates_(translates) {}
  plant::HipState at(double t) const override {
    constexpr double w = 2.0 * std::numbers::pi * 0.9, wy = 2.0 * std::numbers::pi * 3.0;
    plant::HipState h;
    h.thigh_rad = 0.3 * std::sin(w * t);
    h.thigh_radps = 0.3 * w * std::cos(w * t);
    h.thigh_radps2 = -0.3 * w * w * std::sin(w * t);
    if (translates_) {
      h.position_m.y() = 0.01 * std::sin(wy * t);
      h.velocity_mps.y() = 0.01 * wy * std::cos(wy * t);
      h.acceleration_mps2.y() = -0.01 * wy * wy * std::sin(wy * t);
    }
    return h;
  }

 private:
  bool translates_;
};

struct Recording {
  bench::SamplesTable table;
  plant::DriveSet drives = config::default_drive_data();
  SwingingThigh hip;  // the hip the leg moved with
};

// Row k: the angles at t_k = k T; the torque the mean over [t_k - T, t_k] (midpoint rule, 40 steps).
void record_exact_leg(Recording& r, double torque_lag_s = 0.0) {
  bench::FeedforwardModel model(plant::LegParameters{}, r.drives);
  bench::SamplesTable& t = r.table;
  std::vector<double>& time = t.add_column("run_time_s");
  std::vector<double>& tau = t.add_column("scenario_time_s");
  std::vector<double>& known = t.add_column("contact_known");
  for (const char* column : {"heel_force_x_N", "heel_force_y_N", "heel_force_z_N", "toe_force_x_N", "toe_force_y_N",
                             "toe_force_z_N"}) {
    t.add_column(column).assign(kRows, 0.0);
  }
  std::array<std::vector<double>*, kJointCount> angle{}, torque{};
  for (int j = 0; j < kJointCount; ++j) {
    angle[j] = &t.add_column(std::string(kJointNames[j]) + "_actual_rad");
    torque[j] = &t.add_column(std::string(kJointNames[j]) + "_torque_Nm");
  }
  constexpr int kSteps = 40;
  for (int k = 0; k < kRows; ++k) {
    const double tk = k * kPeriod_s;
    time.push_back(tk);
    tau.push_back(tk);
    known.push_back(1.0);  // known, and no force: the foot in the air
    JointVector mean = JointVector::Zero();
    for (int s = 0; s < kSteps; ++s) {
      const double ts = tk - kPeriod_s + (s + 0.5) * kPeriod_s / kSteps - torque_lag_s;
      mean += model.compute(exact_motion(ts), r.hip.at(ts)).drive_torque_Nm / kSteps;
    }
    const plant::JointTrajectorySample at_row = exact_motion(tk);
    for (int j = 0; j < kJointCount; ++j) {
      angle[j]->push_back(at_row.q[j]);
      torque[j]->push_back(mean[j]);
    }
  }
  t.phases().assign(kRows, "gait");
}

TEST(ModelCheck, AnExactLegLeavesAlmostNoResidual) {
  Recording r;
  record_exact_leg(r);
  const bench::ModelCheckResult result = bench::check_model(r.table, plant::LegParameters{}, r.drives, r.hip, true);
  EXPECT_GT(result.samples, static_cast<std::size_t>(kRows - 30));  // all but the windows' ends
  for (int j = 0; j < kJointCount; ++j) {
    ASSERT_GT(result.peak_reported_Nm[j], 0.0) << kJointNames[j];
    // Measured (knee / ankle_pf / ankle_ie): 0.19 / 0.14 / 0.17 % of the peak; a quadratic fit through
    // 11 rows, which holds row k's acceleration for the mid-period before it, gave 2.0 / 1.7 / 2.0 %.
    EXPECT_LT(result.rms_fraction()[j], 4e-3) << kJointNames[j] << ": " << result.rms_residual_Nm[j] << " N m RMS of "
                                              << result.peak_reported_Nm[j] << " N m";
  }
}

TEST(ModelCheck, ATorqueHalfAPeriodLateIsSeen) {
  // The same leg, its torque reported half a period late: the check's timing is what tells them apart.
  Recording exact, late;
  record_exact_leg(exact);
  record_exact_leg(late, 0.5 * kPeriod_s);
  const auto on_time = bench::check_model(exact.table, plant::LegParameters{}, exact.drives, exact.hip, true);
  const auto lagging = bench::check_model(late.table, plant::LegParameters{}, late.drives, late.hip, true);
  EXPECT_GT(lagging.rms_residual_Nm[0], 5.0 * on_time.rms_residual_Nm[0]);
}

TEST(ModelCheck, ThePredictionIsMadeForEveryRowWithItsFitWindowInTheGait) {
  Recording r;
  record_exact_leg(r);
  const auto result = bench::check_model(r.table, plant::LegParameters{}, r.drives, r.hip, true);
  ASSERT_EQ(result.predicted_Nm.size(), static_cast<std::size_t>(kRows));
  // The fit window is the row and 3 on either side: the first and last 3 rows have none.
  for (std::size_t k : {0u, 1u, 2u, kRows - 3u, kRows - 2u, kRows - 1u}) {
    EXPECT_TRUE(std::isnan(result.predicted_Nm[k][0])) << k;
  }
  for (std::size_t k : {3u, kRows / 2u, kRows - 4u}) EXPECT_FALSE(std::isnan(result.predicted_Nm[k][0])) << k;
  // The prediction at a row is the period-mean drive torque there, to the fit's accuracy.
  const double reported = r.table.column("knee_torque_Nm")[kRows / 2];
  EXPECT_NEAR(result.predicted_Nm[kRows / 2][0], reported, 1e-3 * result.peak_reported_Nm[0]);
}

TEST(ModelCheck, RowsAcrossSkippedSyncsAreNotFitted) {
  // A recording that lost rows (telemetry loss in a DDS recording) jumps by more than a period there.
  // Taken out of an exact leg's recording, two rows leave a gap that a fit across would read as a motion.
  Recording r;
  record_exact_leg(r);
  const std::size_t gap = kRows / 2;
  bench::SamplesTable gapped;
  for (const std::string name : {"run_time_s", "scenario_time_s", "contact_known", "heel_force_x_N", "heel_force_y_N",
                                 "heel_force_z_N", "toe_force_x_N", "toe_force_y_N", "toe_force_z_N", "knee_actual_rad",
                                 "ankle_pf_actual_rad", "ankle_ie_actual_rad", "knee_torque_Nm", "ankle_pf_torque_Nm",
                                 "ankle_ie_torque_Nm"}) {
    std::vector<double> column = r.table.column(name);
    column.erase(column.begin() + static_cast<std::ptrdiff_t>(gap), column.begin() + static_cast<std::ptrdiff_t>(gap + 2));
    gapped.add_column(name) = column;
  }
  gapped.phases().assign(kRows - 2, "gait");
  const auto result = bench::check_model(gapped, plant::LegParameters{}, r.drives, r.hip, true);
  for (std::size_t k = gap - 3; k < gap + 3; ++k) EXPECT_TRUE(std::isnan(result.predicted_Nm[k][0])) << k;
  EXPECT_FALSE(std::isnan(result.predicted_Nm[gap - 4][0]));
  EXPECT_FALSE(std::isnan(result.predicted_Nm[gap + 3][0]));
  EXPECT_LT(result.rms_fraction()[0], 4e-3) << result.rms_residual_Nm[0] << " N m";
}

TEST(ModelCheck, ARowWithoutTheHipReadingIsNotPredictedFromTheScenarioPath) {
  // The leg moved with a hip that rings up and down (the hip robot's readings say so); the scenario's
  // path does not know the ringing. A reading lost in real time must not bring that path in for the
  // rows around it.
  Recording r;
  r.hip = SwingingThigh(/*translates=*/true);
  record_exact_leg(r);
  const SwingingThigh scenario_path;  // the same thigh, no translation
  std::vector<double>& x = r.table.add_column("hip_x_m");
  std::vector<double>& y = r.table.add_column("hip_y_m");
  for (int k = 0; k < kRows; ++k) {
    const plant::HipState h = r.hip.at(k * kPeriod_s);
    x.push_back(h.position_m.x());
    y.push_back(h.position_m.y());
  }
  const std::size_t lost = kRows / 2;
  x[lost] = y[lost] = std::numeric_limits<double>::quiet_NaN();
  const auto result = bench::check_model(r.table, plant::LegParameters{}, r.drives, scenario_path, true);
  for (std::size_t k = lost - 3; k <= lost + 3; ++k) EXPECT_TRUE(std::isnan(result.predicted_Nm[k][0])) << k;
  EXPECT_FALSE(std::isnan(result.predicted_Nm[lost - 4][0]));
  EXPECT_FALSE(std::isnan(result.predicted_Nm[lost + 4][0]));
  EXPECT_LT(result.rms_fraction()[0], 4e-3) << "the readings carry the ringing: " << result.rms_residual_Nm[0] << " N m";

  // Without any reading (a robot that reports none) the scenario's path is taken everywhere, and misses
  // the ringing.
  x.assign(kRows, std::numeric_limits<double>::quiet_NaN());
  y.assign(kRows, std::numeric_limits<double>::quiet_NaN());
  const auto from_path = bench::check_model(r.table, plant::LegParameters{}, r.drives, scenario_path, true);
  EXPECT_FALSE(std::isnan(from_path.predicted_Nm[lost][0]));
  EXPECT_GT(from_path.rms_residual_Nm[0], 5.0 * result.rms_residual_Nm[0]);
}

}  // namespace
