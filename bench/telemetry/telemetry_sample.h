#pragma once
// The telemetry samples the bench fills, as plain C++ values: fixed arrays, fixed-capacity text, no
// heap, trivially copyable, SI units (latencies in µs, as the IDL has them). They mirror the DDS
// types of idl/legbench.idl without the run id, which the publisher adds (it is the same for every
// sample of a run), and without the JointState sequence number, which the publisher counts.
//
// This header knows nothing of DDS: the loop includes it (and telemetry_queue.h) and nothing else of
// the telemetry. dds_conversion.{h,cpp} turns these into the IDL's C structs and back.
//
// LoopSample: what the real-time loop pushes every tick (or every few ticks).
// StatusSample: what the other threads post (scenario runner, acceptance checks, supervisor
// reports outside the loop) — rare, larger, and kept by DDS for late joiners.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>

#include <legbench/bench/telemetry/check_state.h>

namespace legbench::telemetry {

inline constexpr std::size_t kJointCount = 3;  // knee, ankle_pf, ankle_ie (docs/plant-model.md, "Joints")

// Text of at most N-1 bytes, always NUL-terminated (the DDS strings point into it). Longer input is
// cut at N-1 bytes: telemetry must not fail on a long message.
template <std::size_t N>
struct FixedText {
  static_assert(N >= 2);
  std::array<char, N> chars{};

  FixedText() = default;
  // Implicit, so that `event.text = "overrun";` reads like assigning a string.
  FixedText(std::string_view text) { assign(text); }                        // NOLINT(google-explicit-constructor)
  FixedText(const char* text) { assign(text == nullptr ? "" : text); }      // NOLINT(google-explicit-constructor)
  FixedText(const std::string& text) { assign(text); }                      // NOLINT(google-explicit-constructor)
  void assign(std::string_view text) {
    const std::size_t length = std::min(text.size(), N - 1);
    std::copy_n(text.data(), length, chars.data());
    chars[length] = '\0';
  }
  std::string_view view() const { return std::string_view(chars.data()); }
  const char* c_str() const { return chars.data(); }
  static constexpr std::size_t max_length() { return N - 1; }
  friend bool operator==(const FixedText& a, const FixedText& b) { return a.view() == b.view(); }
};

struct JointValues {
  double target_position_rad = 0;
  double actual_position_rad = 0;
  double actual_velocity_radps = 0;
  double commanded_torque_Nm = 0;
  double actual_torque_Nm = 0;
  double following_error_rad = 0;
  double current_A = 0;            // motor current actual (mean over the period)
  std::uint16_t statusword = 0;    // 6041h
  // The drive's winding temperature 3201h:02 as last read (bench/run/temperature_poll.h), NaN before the
  // first reading; degC, the one non-SI unit: what drives and data sheets report.
  double temperature_C = 0;
  friend bool operator==(const JointValues&, const JointValues&) = default;
};

struct JointStateSample {
  std::int64_t run_time_ns = 0;   // since the run started (virtual time in lockstep)
  std::int64_t wall_time_ns = 0;  // CLOCK_REALTIME when the sample was taken
  std::int64_t scenario_time_ns = 0;  // the hip robot's scenario time at this cycle (the warped clock)
  FixedText<12> phase;            // the run's phase (bench/run/run_phase.h names)
  std::uint16_t measurement_age_cycles = 0;  // as samples.csv's column (bench/run/run_recorder.h)
  std::array<JointValues, kJointCount> joints{};
  friend bool operator==(const JointStateSample&, const JointStateSample&) = default;
};

struct DriveValues {
  std::uint16_t cia402_state = 0;  // the power drive state decoded from the statusword
  std::uint16_t statusword = 0;    // 6041h as received
  std::int8_t mode = 0;            // 6061h modes of operation display
  std::uint16_t error_code = 0;    // 603Fh
  double current_A = 0;
  double temperature_C = 0;        // as JointValues::temperature_C (the same reading)
  friend bool operator==(const DriveValues&, const DriveValues&) = default;
};

struct DriveStatusSample {
  std::int64_t run_time_ns = 0;
  std::array<DriveValues, kJointCount> drives{};
  friend bool operator==(const DriveStatusSample&, const DriveStatusSample&) = default;
};

struct ContactSample {
  std::int64_t run_time_ns = 0;
  std::array<double, 3> heel_force_N{};  // world frame: x anterior, y up (normal), z lateral
  std::array<double, 3> toe_force_N{};
  // The hip robot's measured hip centre (world x, y) at the same instant, when it reports one.
  bool hip_measured = false;
  std::array<double, 2> hip_position_m{};
  friend bool operator==(const ContactSample&, const ContactSample&) = default;
};

enum class Severity : std::uint8_t { info, warning, fault };

struct EventSample {
  std::int64_t run_time_ns = 0;
  Severity severity = Severity::info;
  FixedText<32> source;  // e.g. "supervisor", "drive.knee", "master"
  std::uint32_t code = 0;  // EMCY code or a legbench reason code
  FixedText<160> text;
  friend bool operator==(const EventSample&, const EventSample&) = default;
};

struct LatencyStats {
  double p50_us = 0;
  double p99_us = 0;
  double p999_us = 0;
  double max_us = 0;
  friend bool operator==(const LatencyStats&, const LatencyStats&) = default;
};

struct RunStatusSample {
  FixedText<64> bench;
  FixedText<64> scenario;
  FixedText<16> phase;  // connect, configure, home, enable, ramp, gait, rest, disable, report
  double progress = 0;  // 0..1
  std::uint32_t cycle = 0;
  std::uint32_t cycles = 0;
  LatencyStats wakeup_latency;
  LatencyStats compute_time;
  std::uint64_t overruns = 0;
  std::uint32_t planned_gait_cycles = 0;  // loop cycles the gait phase takes (fixed when the run is planned)
  friend bool operator==(const RunStatusSample&, const RunStatusSample&) = default;
};

// What a recording needs to judge the run again without the daemon (`legbench check`), posted once
// when the telemetry starts. The scenario's text rides along whole up to kMaxScenarioYamlBytes (the
// shipped scenarios are 1-4 KiB); it is the one large status sample, and it makes every slot of the
// status ring this large (256 slots: about 4 MiB, allocated once) — the price of keeping the samples
// free of heap.
inline constexpr std::size_t kMaxScenarioYamlBytes = 16383;

struct RunInfoSample {
  FixedText<64> bench;
  FixedText<64> scenario;  // its name
  FixedText<kMaxScenarioYamlBytes + 1> scenario_yaml;
  bool scenario_yaml_truncated = false;  // the file was longer than kMaxScenarioYamlBytes: the text is cut
  bool lockstep = false;
  double period_s = 0;
  FixedText<32> legbench_version;

  void set_scenario_yaml(std::string_view text) {
    scenario_yaml.assign(text);
    scenario_yaml_truncated = text.size() > kMaxScenarioYamlBytes;
  }
  friend bool operator==(const RunInfoSample&, const RunInfoSample&) = default;
};

struct AcceptanceCheckSample {
  FixedText<48> name;
  double measured = 0;  // 0 when not judged
  double limit = 0;
  CheckState state = CheckState::failed;
  FixedText<16> unit;  // of measured and limit (bench::AcceptanceCheck::unit)
  friend bool operator==(const AcceptanceCheckSample&, const AcceptanceCheckSample&) = default;
};

// At most kMaxAcceptanceChecks checks per result; a longer list is a defect of the caller (add()
// returns false and the result is marked failed, so it cannot pass by truncation). A run has at most 30
// today (bench/run/acceptance.h, every optional check present); 48 leaves room for the next ones.
inline constexpr std::size_t kMaxAcceptanceChecks = 48;

struct AcceptanceResultSample {
  bool passed = false;
  std::uint32_t check_count = 0;
  std::array<AcceptanceCheckSample, kMaxAcceptanceChecks> checks{};

  bool add(const AcceptanceCheckSample& check) {
    if (check_count == kMaxAcceptanceChecks) {
      passed = false;
      return false;
    }
    checks[check_count++] = check;
    return true;
  }
  friend bool operator==(const AcceptanceResultSample& a, const AcceptanceResultSample& b) {
    return a.passed == b.passed && a.check_count == b.check_count &&
           std::equal(a.checks.begin(), a.checks.begin() + a.check_count, b.checks.begin());
  }
};

using LoopSample = std::variant<JointStateSample, DriveStatusSample, ContactSample, EventSample>;
using StatusSample = std::variant<EventSample, RunStatusSample, AcceptanceResultSample, RunInfoSample>;

}  // namespace legbench::telemetry
