#pragma once
// The model check that makes the bench a hardware-in-the-loop one: along the motion the drives actually
// made, the plant's inverse dynamics predicts each drive's torque, and the prediction is compared with
// the torque the drives report (6077h). A leg that behaves unlike its model (friction, a loose screw, a
// wrong mass) fails it even when it tracks its reference well, because the controller's integrators
// quietly make up for the difference.
//
// From the recording (samples.csv, SamplesTable), over the gait phase: row k holds the angle at SYNC k
// and the velocity and torque the drive averaged over the period before it (an EPOS4 reports 606Ch and
// 6077h as period means), so the prediction for row k is made at the middle of that period:
//   q, qd, qdd from a least-squares cubic through the angles of rows k-3 .. k+3 (the drive's
//              velocity 606Ch is too coarse to differentiate; a quadratic's acceleration would be row
//              k's, half a period late)
//   hip = the scenario's hip motion at the scenario time of the mid-period (rows hold the hip robot's
//         scenario time), with the warp's rate from the same column; where the rows k-3 .. k+3 hold the
//         hip robot's measured position (hip_x_m, hip_y_m), its x and y from a cubic through them as
//         for the joints (the thigh angle stays the scenario's: the robot prescribes it); in a recording
//         that has them, a row without them in its window is not predicted
//   contact: the ground forces of the recording (when known), (f_k + f_k-1) / 2, through
//         plant::contact_joint_torques
// and the drive torque to compare is FeedforwardModel's: the inverse dynamics on the leg with the drives'
// armature, as motor torque x N with the train's efficiency by power flow (feedforward_model.h).
// Compared: the swing (foot off the ground), after both sides went through the same 11-row moving
// average (the current loop's ripple). Residual = reported - predicted; per joint its RMS and peak, and the peak of the reported torque to
// scale them (the acceptance limits are in N m and as a fraction of that peak).

#include <cstddef>
#include <filesystem>
#include <vector>

#include <legbench/bench/report/samples_table.h>
#include <legbench/plant/drive_parameters.h>
#include <legbench/plant/hip_motion.h>
#include <legbench/plant/leg_parameters.h>

namespace legbench::bench {

struct ModelCheckResult {
  plant::JointVector rms_residual_Nm = plant::JointVector::Zero();
  plant::JointVector peak_residual_Nm = plant::JointVector::Zero();
  plant::JointVector peak_reported_Nm = plant::JointVector::Zero();
  std::size_t samples = 0;  // rows compared
  // Per row of the table: the predicted drive torque (NaN where none was made: where the fit window,
  // the row and 3 on either side, reaches outside the gait phase, so the first and last 3 rows of it;
  // or holds a late TPDO, a gap, or a missing hip reading in a recording that has them).
  std::vector<plant::JointVector> predicted_Nm;
  // Rows that would have been compared but for the host's or the bus's timing: a row of their windows
  // was not predicted because its fit window held a late TPDO or a cycle whose loop woke more than
  // kLateWakeupFraction of a period late (its SYNC and RPDO went out late: a real drive interpolates on
  // its own clock). Excluded on purpose — the timing checks judge them, and the coverage leaves them
  // out of its rows; the run time where each stretch of them starts, for the report.
  std::size_t timing_excluded_rows = 0;
  std::vector<double> timing_excluded_from_s;

  plant::JointVector rms_fraction() const;  // rms_residual / peak_reported (0 where the peak is 0)
};

inline constexpr double kLateWakeupFraction = 0.5;

// model_check.csv in a run folder: run_time_s, then per joint the reported and the predicted drive
// torque (N m; empty where no prediction was made), for the report's torque plot.
void write_model_check_csv(const std::filesystem::path& path, const SamplesTable& samples, const ModelCheckResult& result);

// The table needs the columns of samples.csv: run_time_s, phase, scenario_time_s, <joint>_actual_rad,
// <joint>_torque_Nm, and for the contact contact_known and the force columns.
// std::out_of_range naming a missing column.
// ground_contact: the scenario has a ground; then only rows whose recorded contact forces show the foot
// in the air are compared (see the .cpp), and a recording without contact forces compares none.
ModelCheckResult check_model(const SamplesTable& samples, const plant::LegParameters& leg,
                             const plant::DriveSet& drives, const plant::HipMotionSource& hip, bool ground_contact);

}  // namespace legbench::bench
