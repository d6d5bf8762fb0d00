// C++ samples <-> IDL C structs: see dds_conversion.h.

#include <legbench/bench/telemetry/dds_conversion.h>

#include <algorithm>

namespace legbench::telemetry {
namespace {

// The generated C char* fields are not const; Cyclone only reads them on write.
char* writable(const char* text) { return const_cast<char*>(text); }
std::string_view text_of(const char* text) { return text == nullptr ? std::string_view() : std::string_view(text); }

legbench_msg_LatencyStats to_msg(const LatencyStats& in) { return {in.p50_us, in.p99_us, in.p999_us, in.max_us}; }
LatencyStats from_msg(const legbench_msg_LatencyStats& in) { return {in.p50_us, in.p99_us, in.p999_us, in.max_us}; }

legbench_msg_CheckState to_msg(CheckState state) {
  switch (state) {
    case CheckState::passed: return legbench_msg_PASSED;
    case CheckState::failed: return legbench_msg_FAILED;
    case CheckState::not_judged: return legbench_msg_NOT_JUDGED;
  }
  return legbench_msg_FAILED;
}

// A value outside the enum (another writer's newer IDL, a damaged sample): failed, never a pass.
CheckState from_msg(legbench_msg_CheckState state) {
  switch (state) {
    case legbench_msg_PASSED: return CheckState::passed;
    case legbench_msg_FAILED: return CheckState::failed;
    case legbench_msg_NOT_JUDGED: return CheckState::not_judged;
  }
  return CheckState::failed;
}

legbench_msg_Severity to_msg(Severity severity) {
  switch (severity) {
    case Severity::info: return legbench_msg_INFO;
    case Severity::warning: return legbench_msg_WARNING;
    case Severity::fault: return legbench_msg_FAULT;
  }
  return legbench_msg_FAULT;
}

Severity from_msg(legbench_msg_Severity severity) {
  switch (severity) {
    case legbench_msg_INFO: return Severity::info;
    case legbench_msg_WARNING: return Severity::warning;
    case legbench_msg_FAULT: return Severity::fault;
  }
  return Severity::fault;
}

}  // namespace

void to_msg(const JointStateSample& in, const char* run_id, std::uint64_t seq, legbench_msg_JointState& out) {
  out.run_id = writable(run_id);
  out.seq = seq;
  out.run_time_ns = in.run_time_ns;
  out.wall_time_ns = in.wall_time_ns;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const JointValues& v = in.joints[j];
    out.joints[j] = {v.target_position_rad, v.actual_position_rad, v.actual_velocity_radps, v.commanded_torque_Nm,
                     v.actual_torque_Nm,    v.following_error_rad, v.current_A,             v.statusword,
                     v.temperature_C};
  }
  out.scenario_time_ns = in.scenario_time_ns;
  out.phase = writable(in.phase.c_str());
  out.measurement_age_cycles = in.measurement_age_cycles;
}

void to_msg(const DriveStatusSample& in, const char* run_id, legbench_msg_DriveStatus& out) {
  out.run_id = writable(run_id);
  out.run_time_ns = in.run_time_ns;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const DriveValues& v = in.drives[j];
    out.drives[j] = {v.cia402_state, v.statusword, static_cast<char>(v.mode), v.error_code, v.current_A,
                     v.temperature_C};
  }
}

void to_msg(const ContactSample& in, const char* run_id, legbench_msg_Contact& out) {
  out.run_id = writable(run_id);
  out.run_time_ns = in.run_time_ns;
  std::copy(in.heel_force_N.begin(), in.heel_force_N.end(), out.heel_force_N);
  std::copy(in.toe_force_N.begin(), in.toe_force_N.end(), out.toe_force_N);
  out.hip_measured = in.hip_measured;
  std::copy(in.hip_position_m.begin(), in.hip_position_m.end(), out.hip_position_m);
}

void to_msg(const EventSample& in, const char* run_id, legbench_msg_Event& out) {
  out.run_id = writable(run_id);
  out.run_time_ns = in.run_time_ns;
  out.severity = to_msg(in.severity);
  out.source = writable(in.source.c_str());
  out.code = in.code;
  out.text = writable(in.text.c_str());
}

void to_msg(const RunStatusSample& in, const char* run_id, legbench_msg_RunStatus& out) {
  out.run_id = writable(run_id);
  out.bench = writable(in.bench.c_str());
  out.scenario = writable(in.scenario.c_str());
  out.phase = writable(in.phase.c_str());
  out.progress = in.progress;
  out.cycle = in.cycle;
  out.cycles = in.cycles;
  out.wakeup_latency = to_msg(in.wakeup_latency);
  out.compute_time = to_msg(in.compute_time);
  out.overruns = in.overruns;
  out.planned_gait_cycles = in.planned_gait_cycles;
}

void to_msg(const RunInfoSample& in, const char* run_id, legbench_msg_RunInfo& out) {
  out.run_id = writable(run_id);
  out.bench = writable(in.bench.c_str());
  out.scenario = writable(in.scenario.c_str());
  out.scenario_yaml = writable(in.scenario_yaml.c_str());
  out.scenario_yaml_truncated = in.scenario_yaml_truncated;
  out.lockstep = in.lockstep;
  out.period_s = in.period_s;
  out.legbench_version = writable(in.legbench_version.c_str());
}

void to_msg(const AcceptanceResultSample& in, const char* run_id, legbench_msg_AcceptanceCheck* checks,
            legbench_msg_AcceptanceResult& out) {
  const std::uint32_t count = std::min<std::uint32_t>(in.check_count, kMaxAcceptanceChecks);
  for (std::uint32_t i = 0; i < count; ++i) {
    const AcceptanceCheckSample& c = in.checks[i];
    checks[i] = {writable(c.name.c_str()), c.measured, c.limit, to_msg(c.state), writable(c.unit.c_str())};
  }
  out.run_id = writable(run_id);
  out.passed = in.passed;
  out.checks._maximum = count;
  out.checks._length = count;
  out.checks._buffer = checks;
  out.checks._release = false;  // the buffer is ours, Cyclone must not free it
}

JointStateSample from_msg(const legbench_msg_JointState& in) {
  JointStateSample out;
  out.run_time_ns = in.run_time_ns;
  out.wall_time_ns = in.wall_time_ns;
  out.scenario_time_ns = in.scenario_time_ns;
  out.phase.assign(text_of(in.phase));
  out.measurement_age_cycles = in.measurement_age_cycles;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const legbench_msg_JointSample& v = in.joints[j];
    out.joints[j] = {v.target_position_rad, v.actual_position_rad, v.actual_velocity_radps, v.commanded_torque_Nm,
                     v.actual_torque_Nm,    v.following_error_rad, v.current_A,             v.statusword,
                     v.temperature_C};
  }
  return out;
}

DriveStatusSample from_msg(const legbench_msg_DriveStatus& in) {
  DriveStatusSample out;
  out.run_time_ns = in.run_time_ns;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const legbench_msg_DriveState& v = in.drives[j];
    out.drives[j] = {v.cia402_state, v.statusword, static_cast<std::int8_t>(v.mode), v.error_code, v.current_A,
                     v.temperature_C};
  }
  return out;
}

ContactSample from_msg(const legbench_msg_Contact& in) {
  ContactSample out;
  out.run_time_ns = in.run_time_ns;
  std::copy(std::begin(in.heel_force_N), std::end(in.heel_force_N), out.heel_force_N.begin());
  std::copy(std::begin(in.toe_force_N), std::end(in.toe_force_N), out.toe_force_N.begin());
  out.hip_measured = in.hip_measured;
  std::copy(std::begin(in.hip_position_m), std::end(in.hip_position_m), out.hip_position_m.begin());
  return out;
}

EventSample from_msg(const legbench_msg_Event& in) {
  EventSample out;
  out.run_time_ns = in.run_time_ns;
  out.severity = from_msg(in.severity);
  out.source.assign(text_of(in.source));
  out.code = in.code;
  out.text.assign(text_of(in.text));
  return out;
}

RunStatusSample from_msg(const legbench_msg_RunStatus& in) {
  RunStatusSample out;
  out.bench.assign(text_of(in.bench));
  out.scenario.assign(text_of(in.scenario));
  out.phase.assign(text_of(in.phase));
  out.progress = in.progress;
  out.cycle = in.cycle;
  out.cycles = in.cycles;
  out.wakeup_latency = from_msg(in.wakeup_latency);
  out.compute_time = from_msg(in.compute_time);
  out.overruns = in.overruns;
  out.planned_gait_cycles = in.planned_gait_cycles;
  return out;
}

RunInfoSample from_msg(const legbench_msg_RunInfo& in) {
  RunInfoSample out;
  out.bench.assign(text_of(in.bench));
  out.scenario.assign(text_of(in.scenario));
  out.set_scenario_yaml(text_of(in.scenario_yaml));
  // Cut by the daemon, or (a longer text from another writer) here: either way not the whole file.
  out.scenario_yaml_truncated = out.scenario_yaml_truncated || in.scenario_yaml_truncated;
  out.lockstep = in.lockstep;
  out.period_s = in.period_s;
  out.legbench_version.assign(text_of(in.legbench_version));
  return out;
}

AcceptanceResultSample from_msg(const legbench_msg_AcceptanceResult& in) {
  AcceptanceResultSample out;
  out.passed = in.passed;
  for (std::uint32_t i = 0; i < in.checks._length; ++i) {
    const legbench_msg_AcceptanceCheck& c = in.checks._buffer[i];
    if (!out.add({FixedText<48>(text_of(c.name)), c.measured, c.limit, from_msg(c.state), FixedText<16>(text_of(c.unit))})) {
      break;  // marks it failed
    }
  }
  out.passed = out.passed && in.checks._length <= kMaxAcceptanceChecks;
  return out;
}

}  // namespace legbench::telemetry
