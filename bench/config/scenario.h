#pragma once
// A gait scenario: the joints' trajectories over a gait cycle, optionally the hip (socket) motion, the
// ground, and overrides of the leg model's parameters. Read from YAML by load_scenario(); degrees are
// converted to radians on reading, so a Scenario holds SI values only.
//
// Schema (every key is checked; unknown keys are errors with a suggestion):
//
//   name: seed_swing              # optional; default = the file's stem. A plain file name: ASCII letters,
//                                 #   digits, _ - . + (first a letter, digit or _), no '..', <= 100 characters
//   cycle_s: 2.5                  # required, (0, 60]: the gait cycle; cycles x cycle_s <= 24 h
//   cycles: 1                     # optional integer >= 1 (default 1)
//   sample_period_s: 0.001        # optional, 0 < period <= cycle_s (default 0.001)
//   trajectory:
//     mode: cubic_rest            # optional: cubic_rest (the paper's, default) | periodic_spline
//     joints:                     # required, all three joints; [t_s, angle_deg] via-points, t from 0 to
//       knee:     [[0, 0], [1.25, 60], [2.5, 0]]       # cycle_s, strictly increasing; angles within the
//       ankle_pf: [[0, 0], [1.25, -20], [2.5, 0]]      # joint's range (kJointRangesDeg below)
//       ankle_ie: [[0, 0], [1.25, 5], [2.5, 0]]
//       # a joint may also be {mode: periodic_spline, points: [[t, deg], ...]} to use its own mode
//   hip:                          # optional; absent = socket fixed at the origin, thigh vertical
//     mode: prescribed            # prescribed (default) | loaded
//     trajectory_mode: ...        # optional default mode of the hip paths (default = trajectory.mode)
//     x_m:       [[0, 0], [2.5, 0]]                    # optional paths, absent = 0; each a list of
//     y_m:       [[0, 0], [0.625, -0.04], [2.5, 0]]    # [t_s, value] or {mode, points}
//     thigh_deg: [[0, 20], [1.25, -10], [2.5, 20]]     # hip flexion positive
//     load_mass_kg: 40            # loaded: required, (0, 200] (the share of body weight on the leg)
//     weight_fraction: [[0, 1], [1.5, 1], [1.6, 0], [2.5, 0]]   # loaded: optional, w in [0, 1], default 1
//     axis_stiffness_N_per_m: 2e4 # loaded: optional, (0, 1e6] (default 2e4)
//     axis_damping_Ns_per_m: 1789 # loaded: optional, [0, 1e5] (default critical, 2 sqrt(k M))
//   contact:                      # optional; absent = no ground
//     ground_y_m: -0.95           # required
//     treadmill_speed_mps: 0      # optional, >= 0: the belt moves backward (world -X) at this speed
//   parameters:                   # optional overrides of the leg model (bench/config/leg_parameters_yaml.h)
//     masses_kg: [1.74, 1.34, 1.34]
//   acceptance:                   # optional: the limits `legbench run` judges the run by (defaults shown)
//     following_error_max_deg: 1.0   # a number for all joints, or {knee: 1, ankle_pf: 1, ankle_ie: 0.5}
//     current_max_A: 8.0             # optional: peak motor current per joint (number or per-joint map)
//     drive_temperature_max_C: 100   # the drives' winding temperature (3201h:02), number or per-joint map
//     overruns_max: 0                # real-time loop cycles that overran their period
//     wakeup_latency_p999_max_us: 500   # real-time runs only (lockstep runs have no wake-up latency)
//     telemetry_loss_max: 0          # samples the DDS ring could not take
//     model_check_coverage_min: 0.1  # the share of the gait's rows the model check must compare, in [0, 1]
//     (the model check's torque_residual_* limits, motor_duty_max and stance_force_min_N/max_N: below)
//   control:                      # optional: how `legbench run` drives the joints (bench/run/mode_control.h)
//     mode: csp                   # csp (default) | csv | cst for all joints, or {knee: cst, ankle_pf: cst, ankle_ie: csv}
//                                 #   csp: the drive closes the position loop on 607Ah; 60B2h = the model's torque
//                                 #   csv: 60FFh = reference velocity + csv_kp_per_s x position error; 60B2h as in csp
//                                 #   cst: 6071h = model torque + kp e + kd de/dt, clamped to the drive's 6072h
//     csv_kp_per_s: 20            # csv only: (deg/s) per deg of position error, > 0; number or per-joint map
//     cst_kp_Nm_per_deg: {knee: 50, ankle_pf: 50, ankle_ie: 5}      # cst only, > 0; number or per-joint map
//     cst_kd_Nms_per_deg: {knee: 1.0, ankle_pf: 0.5, ankle_ie: 0.1} # cst only, > 0; number or per-joint map
//   A gain for a mode no joint runs is an error (it would do nothing).
//
// Errors: ConfigError "FILE:LINE:COL: key.path: message" (bench/config/yaml_location.h).

#include <array>
#include <cstddef>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>

#include <legbench/plant/drive_parameters.h>
#include <legbench/plant/hip_trajectory.h>
#include <legbench/plant/joint_trajectory.h>
#include <legbench/plant/leg_parameters.h>
#include <legbench/plant/leg_simulation.h>
#include <legbench/plant/trajectory.h>

namespace legbench::config {

// Joint ranges of the prosthesis, degrees; via-points (and, in periodic_spline mode, the curve between
// them) must stay within them. Signs as in plant-model.md:
//   knee     -5 .. 120: flexion positive. 5 deg of hyperextension for the extension stop's compliance;
//            120 deg flexion covers gait (~65 deg in swing), stairs (~95) and sitting down (~110).
//   ankle_pf -30 .. 30: plantarflexion positive. Gait uses ~20 deg plantar and ~15 deg dorsiflexion;
//            30 deg each way adds slopes and stairs, and stays within a ball-screw ankle's stroke.
//   ankle_ie -15 .. 20: inversion positive. The anatomical foot inverts ~30 and everts ~15 deg; a
//            prosthetic ankle needs less: 20 deg inversion and 15 deg eversion for uneven ground.
struct JointRangeDeg {
  double min_deg;
  double max_deg;
};
inline constexpr std::array<JointRangeDeg, plant::kJointCount> kJointRangesDeg{
    {{-5.0, 120.0}, {-30.0, 30.0}, {-15.0, 20.0}}};

// The longest run, cycles x cycle_s (a scenario's or --cycles'): a day is longer than any bench
// session, and keeps a typo from running a leg for months.
inline constexpr double kMaxRunDuration_s = 86400.0;

enum class HipMode { prescribed, loaded };

struct HipScenario {
  HipMode mode = HipMode::prescribed;
  // x_m, y_m (m), thigh_rad (rad); weight_fraction only in loaded mode.
  plant::HipTrajectories trajectories;
  double load_mass_kg = 0.0;               // loaded only
  double axis_stiffness_N_per_m = 2.0e4;   // loaded only
  double axis_damping_Ns_per_m = 0.0;      // loaded only; default 2 sqrt(k M)
};

struct ContactScenario {
  double ground_y_m = 0.0;
  double treadmill_speed_mps = 0.0;
};

// The acceptance limits of a run (SI). Absent optionals are not checked.
struct AcceptanceLimits {
  std::array<double, plant::kJointCount> following_error_max_rad{kDefaultFollowingErrorMaxRad,
                                                                 kDefaultFollowingErrorMaxRad,
                                                                 kDefaultFollowingErrorMaxRad};
  std::optional<std::array<double, plant::kJointCount>> current_max_A;
  // The model check (bench/report/model_check.h): reported minus predicted drive torque over the swing,
  // its RMS and peak in N m, and its RMS as a fraction of the joint's peak reported torque. Defaults from
  // the emulated bench (acceptance gait, 10 cycles: RMS 0.13 / 0.06 / 0.01 N m, 0.3 / 0.2 / 3.8 % of the
  // peaks; a 30 % heavier shank reads 5 x the knee's). ankle_ie's torques (0.3 N m peak) are a few units
  // of 6077h, so its fraction is loose.
  std::array<double, plant::kJointCount> torque_residual_rms_max_Nm{0.5, 0.5, 0.1};
  std::array<double, plant::kJointCount> torque_residual_peak_max_Nm{5.0, 2.5, 0.3};
  std::array<double, plant::kJointCount> torque_residual_fraction_max{0.05, 0.1, 0.5};
  // The share of the gait's rows the model check compared, at least: rows whose fit window has a late
  // TPDO, a lost hip reading or a gap are not compared, nor stance rows. The acceptance gait compares
  // 0.45 of its rows; 0.1 keeps a check that compared next to nothing from passing unnoticed.
  double model_check_coverage_min = 0.1;
  // RMS motor current over the run / the motor's nominal current: 1 = the motor's continuous rating.
  std::array<double, plant::kJointCount> motor_duty_max{1.0, 1.0, 1.0};
  // The highest winding temperature a drive reports (3201h:02, its thermal motor model), degC. 100 degC:
  // 55 K below the DCX's permissible 155 degC (where the drive derates and then trips, EMCY 4210h), so a
  // run that reaches it fails on its thermal margin before a drive limits the gait; a prosthesis' motor
  // is also worn on the body. The emulated acceptance gait (5 cycles) warms the knee's by 2 K.
  std::array<double, plant::kJointCount> drive_temperature_max_C{kDefaultDriveTemperatureMaxC,
                                                                 kDefaultDriveTemperatureMaxC,
                                                                 kDefaultDriveTemperatureMaxC};
  // Peak vertical ground force in the gait (when the contact is known): at least min (the leg carried
  // its load), at most max (no impact beyond what the socket is tested for).
  double stance_force_min_N = 20.0;
  double stance_force_max_N = 400.0;
  long long overruns_max = 0;
  double wakeup_latency_p999_max_s = 500e-6;
  long long telemetry_loss_max = 0;

  static constexpr double kDefaultFollowingErrorMaxRad = 1.0 * std::numbers::pi / 180.0;  // 1 deg
  static constexpr double kDefaultDriveTemperatureMaxC = 100.0;
};

// The cyclic synchronous mode of CiA 402 a joint's drive runs in (6060h: csp 8, csv 9, cst 10).
enum class ControlMode { csp, csv, cst };
std::string_view to_string(ControlMode mode);

// How the daemon drives each joint, and the gains of the position loops it closes itself (SI, joint side).
// The defaults track the acceptance gait on the emulated bench (lockstep, 2 ms) within its acceptance
// limits, with margin both ways; measured peak following errors, knee / ankle_pf / ankle_ie, in degrees
// (limits 0.5 / 0.5 / 0.25):
//   csv  Kv 20/s: 0.10 / 0.09 / 0.002. Kv 5 to 80 track as well (the reference velocity does the work);
//        at 160 the knee rings (torque residual peak 5.7 N m): a gain margin of 8.
//   cst  0.24 / 0.21 / 0.005, all at heel strike and weight acceptance: the ground's torques are not in
//        the model (a real bench does not know them), so there the PD's stiffness is what holds the
//        joint. Twice the kp tracks (0.18 / 0.18 / 0.002) and twice the kd is still quiet; 2.4 x
//        ankle_pf's kd rings (torque residual peak 3.7 N m), 2.8 x it and 3 x ankle_ie's oscillate (the
//        loop's delay; at ankle_ie also the differenced encoder counts, one count per period being
//        0.7 deg/s): a gain margin of about 2 on kd, the tightest one.
struct ControlScenario {
  std::array<ControlMode, plant::kJointCount> modes{ControlMode::csp, ControlMode::csp, ControlMode::csp};
  // csv: target velocity = reference velocity + csv_kp_per_s x position error (rad/s per rad).
  std::array<double, plant::kJointCount> csv_kp_per_s{kDefaultCsvKpPerS, kDefaultCsvKpPerS, kDefaultCsvKpPerS};
  // cst: joint torque = model torque + kp e + kd de/dt (N m per rad, N m s per rad).
  std::array<double, plant::kJointCount> cst_kp_Nm_per_rad{50.0 * kPerDeg, 50.0 * kPerDeg, 5.0 * kPerDeg};
  std::array<double, plant::kJointCount> cst_kd_Nms_per_rad{1.0 * kPerDeg, 0.5 * kPerDeg, 0.1 * kPerDeg};

  bool uses(ControlMode mode) const;

  static constexpr double kDefaultCsvKpPerS = 20.0;
  static constexpr double kPerDeg = 180.0 / std::numbers::pi;  // a gain per degree, as one per radian
};

// Where the keys that the bench's bring-up check judges (bench/run/bring_up_check.h) are written, as
// "FILE:LINE:COL", so that a scenario refused after parsing still names its place. Empty for a scenario
// made in code (the check then names the file).
struct KeyLocation {
  std::string where;     // FILE:LINE:COL
  std::string key_path;  // e.g. contact.ground_y_m
};
struct ScenarioLocations {
  std::array<KeyLocation, plant::kJointCount> joint_start;  // each joint's first via-point (t = 0)
  KeyLocation ground_y_m;
  KeyLocation treadmill_speed_mps;
};

struct Scenario {
  explicit Scenario(plant::JointTrajectory joint_trajectory) : joints(std::move(joint_trajectory)) {}

  std::string name;
  std::string source;  // the file, as named on the command line
  double cycle_s = 0.0;
  int cycles = 1;
  double sample_period_s = 0.001;
  plant::TrajectoryMode trajectory_mode = plant::TrajectoryMode::cubic_rest;

  plant::JointTrajectory joints;           // radians
  std::optional<HipScenario> hip;          // absent: fixed socket, thigh vertical
  std::optional<ContactScenario> contact;  // absent: no ground
  plant::LegParameters parameters;         // defaults with the scenario's overrides applied
  bool reflected_inertia = false;          // parameters.reflected_inertia: true (values from drives.yaml)
  AcceptanceLimits acceptance;
  ControlScenario control;
  ScenarioLocations locations;

  double duration_s() const { return cycles * cycle_s; }
  // Samples at t = k sample_period_s, k = 0 .. round(duration / period): both ends included.
  std::size_t sample_count() const;
  double sample_time(std::size_t k) const { return static_cast<double>(k) * sample_period_s; }

  // The hip motion as a HipMotionSource: the hip block's paths, or a fixed hip when there is none.
  plant::HipTrajectory hip_motion() const;
  // Forward-simulation options from the hip and contact blocks (dt = sample_period_s).
  plant::SimulationOptions simulation_options() const;
};

// Reads and checks a scenario file. The reflected inertia option takes its values from `drives`.
// Throws ConfigError; nothing else for bad input.
Scenario load_scenario(const std::filesystem::path& path, const plant::DriveSet& drives);
// The same with the built-in drive data (default_drive_data()).
Scenario load_scenario(const std::filesystem::path& path);
// Parses scenario text; display_name is what error messages call the file.
Scenario parse_scenario(const std::string& yaml_text, const std::string& display_name, const plant::DriveSet& drives);

}  // namespace legbench::config
