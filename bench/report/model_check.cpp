#include <legbench/bench/report/model_check.h>

#include <array>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <limits>
#include <string>

#include <legbench/bench/run/feedforward_model.h>
#include <legbench/plant/contact_torque.h>
#include <legbench/plant/time_warp.h>
#include <legbench/plant/warped_motion.h>

namespace legbench::bench {

namespace {

using plant::kJointCount;
using plant::kJointNames;

// Rows on either side in the moving average (11 rows, 20 ms from the first to the last at 2 ms).
constexpr std::size_t kSmoothingRows = 5;
// Rows on either side in the local fit of a recorded value (7 rows, 12 ms from the first to the last).
// Measured on a recording of the published gait at 1.4 s strides (the acceptance gait then), 10 cycles (knee / ankle_pf residual RMS, N m): a
// quadratic through 11 rows 0.47 / 0.15, a cubic through 11 rows 0.18 / 0.05, through 7 rows
// 0.13 / 0.03; the encoder's quantization, which a shorter window lets through, is taken out by the
// moving average after.
constexpr std::size_t kFitRows = 3;

struct JointColumns {
  std::array<const std::vector<double>*, kJointCount> angle{}, torque{};
};

JointColumns joint_columns(const SamplesTable& t) {
  JointColumns c;
  for (int j = 0; j < kJointCount; ++j) {
    const std::string joint = kJointNames[j];
    c.angle[j] = &t.column(joint + "_actual_rad");
    c.torque[j] = &t.column(joint + "_torque_Nm");
  }
  return c;
}

// A recorded value, its rate and its second rate at the middle of the period before row k, from a
// least-squares cubic through the rows k - W .. k + W (Savitzky-Golay), with i the row offset:
//   v(i) = a + b i + c i^2 + d i^3, evaluated at i = -1/2.
// The even and the odd part separate on the symmetric window: c = sum((i^2 - m) v_i) / sum((i^2 - m)^2)
// with m = W (W + 1) / 3, a = mean(v) - c m, and b, d from the 2 x 2 normal equations of sum(i v_i) and
// sum(i^3 v_i). Why a cubic: a quadratic's second rate is one number for the whole window, the value at
// row k, half a period after the time it is used for; through the knee's terminal swing (the
// acceleration changes by ~100 rad/s^2 in 0.1 s) that lag alone was most of the model check's residual.
// For the joints from the angles, not the drive's velocity (606Ch): the velocity's unit is coarse (about
// 0.06 rad/s at the knee), and its difference is mostly that step. For the hip from the hip robot's
// measured position.
struct MidPeriod {
  double value = 0.0, rate = 0.0, second_rate = 0.0;
};

MidPeriod fit_mid_period(const std::vector<double>& samples, std::size_t k, double period_s) {
  constexpr double w = static_cast<double>(kFitRows);
  constexpr double m = w * (w + 1.0) / 3.0;
  double sum = 0.0, sum_c = 0.0, sum_cc = 0.0;                 // even part
  double sum_i = 0.0, sum_iii = 0.0;                           // odd part: sum(i v), sum(i^3 v)
  double s2 = 0.0, s4 = 0.0, s6 = 0.0;                         // sum(i^2), sum(i^4), sum(i^6)
  for (std::size_t r = k - kFitRows; r <= k + kFitRows; ++r) {
    const double i = static_cast<double>(r) - static_cast<double>(k);
    const double i2 = i * i;
    const double v = samples[r];
    sum += v;
    sum_c += (i2 - m) * v;
    sum_cc += (i2 - m) * (i2 - m);
    sum_i += i * v;
    sum_iii += i2 * i * v;
    s2 += i2;
    s4 += i2 * i2;
    s6 += i2 * i2 * i2;
  }
  const double c = sum_c / sum_cc;
  const double a = sum / (2.0 * w + 1.0) - c * m;
  const double det = s2 * s6 - s4 * s4;
  const double b = (s6 * sum_i - s4 * sum_iii) / det;
  const double d = (s2 * sum_iii - s4 * sum_i) / det;
  const double x = -0.5;
  return {a + x * (b + x * (c + x * d)), (b + x * (2.0 * c + 3.0 * d * x)) / period_s,
          (2.0 * c + 6.0 * d * x) / (period_s * period_s)};
}

void motion_at_mid_period(const std::vector<double>& angle, std::size_t k, double period_s,
                          plant::JointTrajectorySample& motion, int joint) {
  const MidPeriod fit = fit_mid_period(angle, k, period_s);
  motion.q[joint] = fit.value;
  motion.qd[joint] = fit.rate;
  motion.qdd[joint] = fit.second_rate;
}

// The hip robot's measured position over the window of row k, when every row of it has one.
bool hip_measured_around(const std::array<const std::vector<double>*, 2>& hip, std::size_t k) {
  if (hip[0] == nullptr || hip[1] == nullptr) return false;
  for (std::size_t r = k - kFitRows; r <= k + kFitRows; ++r) {
    if (!std::isfinite((*hip[0])[r]) || !std::isfinite((*hip[1])[r])) return false;
  }
  return true;
}

Eigen::Vector3d force_at(const std::array<const std::vector<double>*, 3>& columns, std::size_t row) {
  return {(*columns[0])[row], (*columns[1])[row], (*columns[2])[row]};
}

}  // namespace

plant::JointVector ModelCheckResult::rms_fraction() const {
  plant::JointVector f = plant::JointVector::Zero();
  for (int j = 0; j < kJointCount; ++j) {
    if (peak_reported_Nm[j] > 0.0) f[j] = rms_residual_Nm[j] / peak_reported_Nm[j];
  }
  return f;
}

ModelCheckResult check_model(const SamplesTable& t, const plant::LegParameters& leg, const plant::DriveSet& drives,
                             const plant::HipMotionSource& hip, bool ground_contact) {
  const JointColumns c = joint_columns(t);
  const std::vector<double>& time = t.column("run_time_s");
  const std::vector<double>& tau = t.column("scenario_time_s");
  const std::vector<double>& contact_known = t.column("contact_known");
  const std::array<const std::vector<double>*, 3> heel{&t.column("heel_force_x_N"), &t.column("heel_force_y_N"),
                                                       &t.column("heel_force_z_N")};
  const std::array<const std::vector<double>*, 3> toe{&t.column("toe_force_x_N"), &t.column("toe_force_y_N"),
                                                      &t.column("toe_force_z_N")};
  const std::vector<std::string>& phase = t.phases();
  // Rows with a late TPDO hold an earlier SYNC's values at this row's time: a fit through them would
  // see a jump that the leg never made. Recordings without the column (DDS) have every row fresh.
  const std::vector<double>* age = t.has("measurement_age_cycles") ? &t.column("measurement_age_cycles") : nullptr;
  // A cycle whose loop woke late sent its SYNC and set-points late (a DDS recording has 0 here).
  const std::vector<double>* wakeup_us = t.has("wakeup_latency_us") ? &t.column("wakeup_latency_us") : nullptr;
  // The hip robot's measured hip centre, when the recording has it (recordings made before these
  // columns, or a bench whose robot reports none, use the scenario's hip path).
  const std::array<const std::vector<double>*, 2> hip_measured{t.has("hip_x_m") ? &t.column("hip_x_m") : nullptr,
                                                               t.has("hip_y_m") ? &t.column("hip_y_m") : nullptr};
  // A robot that reports its position reports it for the whole run; a row without it (a reading lost
  // or late in real time) is not predicted from the scenario's path instead, which misses the axis's
  // ringing by several N m at the knee: mixing the two would read as the leg's torque.
  bool hip_reported = false;
  if (hip_measured[0] != nullptr && hip_measured[1] != nullptr) {
    for (std::size_t i = 0; i < t.rows() && !hip_reported; ++i) {
      hip_reported = std::isfinite((*hip_measured[0])[i]) && std::isfinite((*hip_measured[1])[i]);
    }
  }
  FeedforwardModel model(leg, drives);

  ModelCheckResult result;
  const std::size_t n = t.rows();
  result.predicted_Nm.assign(n, plant::JointVector::Constant(std::numeric_limits<double>::quiet_NaN()));
  plant::JointVector sum_squares = plant::JointVector::Zero();
  // The fit takes its rows as one period apart: a recording that lost rows (a DDS recording with
  // telemetry loss) jumps by more than a period there, and a fit across the gap would read a motion
  // the leg never made.
  enum class Window { usable, unusable, late };
  std::vector<bool> late_prediction(n, false);  // not predicted for timing alone
  const auto fit_window = [&](std::size_t k, double period) {
    bool late = false;
    for (std::size_t i = k - kFitRows; i <= k + kFitRows; ++i) {
      if (phase[i] != "gait") return Window::unusable;
      if (i > k - kFitRows && std::abs(time[i] - time[i - 1] - period) > 1e-3 * period) return Window::unusable;
      late = late || (age != nullptr && (*age)[i] != 0.0) ||
             (wakeup_us != nullptr && (*wakeup_us)[i] * 1e-6 > kLateWakeupFraction * period);
    }
    return late ? Window::late : Window::usable;
  };
  for (std::size_t k = kFitRows; k + kFitRows < n; ++k) {
    const double period = time[k] - time[k - 1];
    if (!(period > 0.0)) continue;
    const Window window = fit_window(k, period);
    if (window == Window::late) late_prediction[k] = true;
    if (window != Window::usable) continue;
    plant::JointTrajectorySample motion;
    for (int j = 0; j < kJointCount; ++j) motion_at_mid_period(*c.angle[j], k, period, motion, j);
    plant::WarpSample warp;
    warp.tau_s = 0.5 * (tau[k] + tau[k - 1]);
    warp.rate = (tau[k] - tau[k - 1]) / period;
    warp.rate_per_s = ((tau[k + 1] - tau[k]) / (time[k + 1] - time[k]) - warp.rate) / (0.5 * (time[k + 1] - time[k - 1]));
    plant::HipState hip_state = plant::warped(hip, warp);
    const bool hip_fitted = hip_measured_around(hip_measured, k);
    if (hip_reported && !hip_fitted) continue;
    if (hip_fitted) {
      // The hip where it was: on the loaded bench the axis's slider rings on its spring when the load
      // comes off, which the scenario's path does not know (the thigh angle is the robot's prescribed one).
      for (int axis = 0; axis < 2; ++axis) {
        const MidPeriod fit = fit_mid_period(*hip_measured[static_cast<std::size_t>(axis)], k, period);
        hip_state.position_m[axis] = fit.value;
        hip_state.velocity_mps[axis] = fit.rate;
        hip_state.acceleration_mps2[axis] = fit.second_rate;
      }
    }
    plant::JointVector contact = plant::JointVector::Zero();
    if (contact_known[k] != 0.0 && contact_known[k - 1] != 0.0) {
      const Eigen::Vector3d heel_N = 0.5 * (force_at(heel, k) + force_at(heel, k - 1));
      const Eigen::Vector3d toe_N = 0.5 * (force_at(toe, k) + force_at(toe, k - 1));
      contact = plant::contact_joint_torques(model.model(), motion.q, hip_state.pose(), heel_N, toe_N);
    }
    result.predicted_Nm[k] = model.compute(motion, hip_state, contact).drive_torque_Nm;
  }
  // Both sides through the same centred moving average: the reported torque carries the current loop's
  // ripple on the encoder's quantization, the prediction the quantization of the velocity it
  // differentiates; the model check is about the torque the leg needs, not that noise.
  // Only the swing is compared (no force on heel or toe anywhere in the window): in stance the joint
  // torques are mostly the ground's, which a recording knows only as 2 ms samples of a stiff contact
  // (an impact's force changes several-fold within a period), so there the comparison would measure
  // the sampling, not the leg. In swing the leg's own dynamics (masses, inertias, friction, the drive
  // train) are the whole torque: that is what the check is for. The prediction for stance rows is still
  // made (with the recorded contact forces), for the report's plot.
  const auto in_swing = [&](std::size_t i) {
    return contact_known[i] != 0.0 && (*heel[1])[i] <= 0.0 && (*toe[1])[i] <= 0.0;
  };
  const auto smoothed = [&](std::size_t k, auto value) {
    double sum = 0.0;
    for (std::size_t i = k - kSmoothingRows; i <= k + kSmoothingRows; ++i) sum += value(i);
    return sum / static_cast<double>(2 * kSmoothingRows + 1);
  };
  std::size_t last_timing_excluded_row = 0;  // where a stretch of them ends: the next row continues it
  for (std::size_t k = kSmoothingRows; k + kSmoothingRows < n; ++k) {
    bool comparable = true;
    bool late = false;  // comparable but for rows not predicted for timing
    for (std::size_t i = k - kSmoothingRows; i <= k + kSmoothingRows && comparable; ++i) {
      late = late || late_prediction[i];
      comparable = (late_prediction[i] || !std::isnan(result.predicted_Nm[i][0])) && (!ground_contact || in_swing(i));
    }
    if (comparable && late) {
      const bool starts = result.timing_excluded_rows == 0 || last_timing_excluded_row + 1 != k;
      if (starts) result.timing_excluded_from_s.push_back(time[k]);
      ++result.timing_excluded_rows;
      last_timing_excluded_row = k;
    }
    if (!comparable || late) continue;
    for (int j = 0; j < kJointCount; ++j) {
      const double reported = smoothed(k, [&](std::size_t i) { return (*c.torque[j])[i]; });
      const double predicted = smoothed(k, [&](std::size_t i) { return result.predicted_Nm[i][j]; });
      const double residual = reported - predicted;
      sum_squares[j] += residual * residual;
      result.peak_residual_Nm[j] = std::max(result.peak_residual_Nm[j], std::abs(residual));
      result.peak_reported_Nm[j] = std::max(result.peak_reported_Nm[j], std::abs(reported));
    }
    ++result.samples;
  }
  if (result.samples > 0) result.rms_residual_Nm = (sum_squares / static_cast<double>(result.samples)).cwiseSqrt();
  return result;
}

void write_model_check_csv(const std::filesystem::path& path, const SamplesTable& t, const ModelCheckResult& result) {
  std::FILE* out = std::fopen(path.c_str(), "w");
  if (out == nullptr) throw std::runtime_error(path.string() + ": cannot write the model check");
  std::fprintf(out, "run_time_s");
  for (const char* joint : kJointNames) std::fprintf(out, ",%s_reported_Nm,%s_predicted_Nm", joint, joint);
  std::fprintf(out, "\n");
  const JointColumns c = joint_columns(t);
  const std::vector<double>& time = t.column("run_time_s");
  for (std::size_t k = 0; k < t.rows(); ++k) {
    std::fprintf(out, "%.6f", time[k]);
    for (int j = 0; j < kJointCount; ++j) {
      const double predicted = result.predicted_Nm[k][j];
      if (std::isnan(predicted)) {
        std::fprintf(out, ",%.6g,", (*c.torque[j])[k]);
      } else {
        std::fprintf(out, ",%.6g,%.6g", (*c.torque[j])[k], predicted);
      }
    }
    std::fprintf(out, "\n");
  }
  // A write that failed (a full disk) shows in the stream's error flag or at the close: a file cut short
  // is removed rather than left to be read as the whole check.
  const bool write_failed = std::ferror(out) != 0;
  const int error = errno;
  if (std::fclose(out) != 0 || write_failed) {
    const std::string why = std::strerror(write_failed ? error : errno);
    std::error_code ignored;
    std::filesystem::remove(path, ignored);
    throw std::runtime_error(path.string() + ": cannot write the model check (" + why + ")");
  }
}

}  // namespace legbench::bench
