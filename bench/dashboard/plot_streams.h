#pragma once
// What the dashboard plots, in one place for the live feed (from DDS samples) and for past runs (from
// a run folder's samples.csv), so both views show the same series under the same names. Angles are
// in degrees here: the page is a report for people, and the edge is where degrees belong.
//
// stream "joints", per joint j (knee, ankle_pf, ankle_ie) six series:
//   j.target_deg  j.actual_deg  j.following_error_deg  j.commanded_torque_Nm  j.actual_torque_Nm  j.current_A
// (following_error_deg is NaN — no point — outside the phases that track: ramp, gait, rest)
// stream "contact": heel_force_y_N  toe_force_y_N  total_force_y_N  (vertical, world frame)

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include <legbench/bench/report/samples_table.h>
#include <legbench/bench/telemetry/telemetry_sample.h>

namespace legbench::dashboard {

inline constexpr std::size_t kJointSeriesPerJoint = 6;
inline constexpr std::size_t kJointSeries = kJointSeriesPerJoint * telemetry::kJointCount;
inline constexpr std::size_t kContactSeries = 3;

std::vector<std::string> joint_series_names();
std::vector<std::string> contact_series_names();

// `out` has kJointSeries / kContactSeries values.
void joint_series_values(const telemetry::JointStateSample& sample, std::span<double> out);
void contact_series_values(const telemetry::ContactSample& sample, std::span<double> out);
// Row `row` of a daemon's samples.csv; the contact values are NaN where the row has no contact
// (contact_known 0). std::out_of_range naming a missing column.
void joint_series_values(const bench::SamplesTable& table, std::size_t row, std::span<double> out);
void contact_series_values(const bench::SamplesTable& table, std::size_t row, std::span<double> out);

}  // namespace legbench::dashboard
