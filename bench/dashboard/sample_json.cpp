// Telemetry samples as JSON, and their schemas: see sample_json.h.

#include <legbench/bench/dashboard/sample_json.h>

#include <array>
#include <string_view>

namespace legbench::dashboard {

namespace {

using nlohmann::json;
using telemetry::Received;
using telemetry::Topic;

constexpr std::array<const char*, telemetry::kJointCount> kJoints = {"knee", "ankle_pf", "ankle_ie"};

json latency(const telemetry::LatencyStats& l) {
  return {{"p50_us", l.p50_us}, {"p99_us", l.p99_us}, {"p999_us", l.p999_us}, {"max_us", l.max_us}};
}

template <typename Sample>
json header(const Received<Sample>& s) {
  return {{"run_id", s.run_id}, {"source_time_ns", s.source_time_ns}};
}

// ---- schemas ----

json number() { return {{"type", "number"}}; }
json integer() { return {{"type", "integer"}}; }
json text() { return {{"type", "string"}}; }
json boolean() { return {{"type", "boolean"}}; }
json array_of(json items) { return {{"type", "array"}, {"items", std::move(items)}}; }
json object_of(json properties) {
  json o = {{"type", "object"}, {"properties", std::move(properties)}};
  return o;
}
json with_header(json properties) {
  properties["run_id"] = text();
  properties["source_time_ns"] = integer();
  json schema = object_of(std::move(properties));
  schema["$schema"] = "http://json-schema.org/draft-07/schema#";
  return schema;
}
json latency_schema() {
  return object_of({{"p50_us", number()}, {"p99_us", number()}, {"p999_us", number()}, {"max_us", number()}});
}

}  // namespace

const char* severity_name(telemetry::Severity severity) {
  switch (severity) {
    case telemetry::Severity::info: return "info";
    case telemetry::Severity::warning: return "warning";
    case telemetry::Severity::fault: return "fault";
  }
  return "fault";
}

json to_json(const Received<telemetry::JointStateSample>& s) {
  json out = header(s);
  out["seq"] = s.seq;
  out["run_time_ns"] = s.sample.run_time_ns;
  out["wall_time_ns"] = s.sample.wall_time_ns;
  out["scenario_time_ns"] = s.sample.scenario_time_ns;
  out["phase"] = std::string(s.sample.phase.view());
  out["measurement_age_cycles"] = s.sample.measurement_age_cycles;
  json joints = json::array();
  for (std::size_t j = 0; j < telemetry::kJointCount; ++j) {
    const telemetry::JointValues& v = s.sample.joints[j];
    joints.push_back({{"name", kJoints[j]},
                      {"target_position_rad", v.target_position_rad},
                      {"actual_position_rad", v.actual_position_rad},
                      {"actual_velocity_radps", v.actual_velocity_radps},
                      {"commanded_torque_Nm", v.commanded_torque_Nm},
                      {"actual_torque_Nm", v.actual_torque_Nm},
                      {"following_error_rad", v.following_error_rad},
                      {"current_A", v.current_A},
                      {"temperature_C", v.temperature_C},
                      {"statusword", v.statusword}});
  }
  out["joints"] = std::move(joints);
  return out;
}

json to_json(const Received<telemetry::DriveStatusSample>& s) {
  json out = header(s);
  out["run_time_ns"] = s.sample.run_time_ns;
  json drives = json::array();
  for (std::size_t j = 0; j < telemetry::kJointCount; ++j) {
    const telemetry::DriveValues& d = s.sample.drives[j];
    drives.push_back({{"name", kJoints[j]},
                      {"cia402_state", d.cia402_state},
                      {"statusword", d.statusword},
                      {"mode", d.mode},
                      {"error_code", d.error_code},
                      {"current_A", d.current_A},
                      {"temperature_C", d.temperature_C}});
  }
  out["drives"] = std::move(drives);
  return out;
}

json to_json(const Received<telemetry::ContactSample>& s) {
  json out = header(s);
  out["run_time_ns"] = s.sample.run_time_ns;
  out["heel_force_N"] = s.sample.heel_force_N;
  out["toe_force_N"] = s.sample.toe_force_N;
  out["hip_measured"] = s.sample.hip_measured;
  out["hip_position_m"] = s.sample.hip_position_m;
  return out;
}

json to_json(const Received<telemetry::EventSample>& s) {
  json out = header(s);
  out["run_time_ns"] = s.sample.run_time_ns;
  out["severity"] = severity_name(s.sample.severity);
  out["source"] = std::string(s.sample.source.view());
  out["code"] = s.sample.code;
  out["text"] = std::string(s.sample.text.view());
  return out;
}

json to_json(const Received<telemetry::RunStatusSample>& s) {
  const telemetry::RunStatusSample& r = s.sample;
  json out = header(s);
  out["bench"] = std::string(r.bench.view());
  out["scenario"] = std::string(r.scenario.view());
  out["phase"] = std::string(r.phase.view());
  out["progress"] = r.progress;
  out["cycle"] = r.cycle;
  out["cycles"] = r.cycles;
  out["planned_gait_cycles"] = r.planned_gait_cycles;
  out["wakeup_latency"] = latency(r.wakeup_latency);
  out["compute_time"] = latency(r.compute_time);
  out["overruns"] = r.overruns;
  return out;
}

json to_json(const Received<telemetry::AcceptanceResultSample>& s) {
  json out = header(s);
  out["passed"] = s.sample.passed;
  json checks = json::array();
  for (std::uint32_t i = 0; i < s.sample.check_count && i < s.sample.checks.size(); ++i) {
    const telemetry::AcceptanceCheckSample& c = s.sample.checks[i];
    checks.push_back({{"name", std::string(c.name.view())},
                      {"measured", c.measured},
                      {"limit", c.limit},
                      {"unit", std::string(c.unit.view())},
                      {"state", std::string(telemetry::json_name(c.state))}});
  }
  out["checks"] = std::move(checks);
  return out;
}

json to_json(const Received<telemetry::RunInfoSample>& s) {
  const telemetry::RunInfoSample& r = s.sample;
  json out = header(s);
  out["bench"] = std::string(r.bench.view());
  out["scenario"] = std::string(r.scenario.view());
  out["scenario_yaml"] = std::string(r.scenario_yaml.view());
  out["scenario_yaml_truncated"] = r.scenario_yaml_truncated;
  out["lockstep"] = r.lockstep;
  out["period_s"] = r.period_s;
  out["legbench_version"] = std::string(r.legbench_version.view());
  return out;
}

json json_schema(Topic topic) {
  switch (topic) {
    case Topic::joint_state: {
      const json joint = object_of({{"name", text()},
                                    {"target_position_rad", number()},
                                    {"actual_position_rad", number()},
                                    {"actual_velocity_radps", number()},
                                    {"commanded_torque_Nm", number()},
                                    {"actual_torque_Nm", number()},
                                    {"following_error_rad", number()},
                                    {"current_A", number()},
                                    {"temperature_C", number()},
                                    {"statusword", integer()}});
      return with_header({{"seq", integer()},
                          {"run_time_ns", integer()},
                          {"wall_time_ns", integer()},
                          {"scenario_time_ns", integer()},
                          {"phase", text()},
                          {"measurement_age_cycles", integer()},
                          {"joints", array_of(joint)}});
    }
    case Topic::drive_status: {
      const json drive = object_of({{"name", text()},
                                    {"cia402_state", integer()},
                                    {"statusword", integer()},
                                    {"mode", integer()},
                                    {"error_code", integer()},
                                    {"current_A", number()},
                                    {"temperature_C", number()}});
      return with_header({{"run_time_ns", integer()}, {"drives", array_of(drive)}});
    }
    case Topic::contact:
      return with_header(
          {{"run_time_ns", integer()},
           {"heel_force_N", array_of(number())},
           {"toe_force_N", array_of(number())},
           {"hip_measured", {{"type", "boolean"}}},
           {"hip_position_m", array_of(number())}});
    case Topic::event:
      return with_header({{"run_time_ns", integer()},
                          {"severity", {{"type", "string"}, {"enum", {"info", "warning", "fault"}}}},
                          {"source", text()},
                          {"code", integer()},
                          {"text", text()}});
    case Topic::run_status:
      return with_header({{"bench", text()},
                          {"scenario", text()},
                          {"phase", text()},
                          {"progress", number()},
                          {"cycle", integer()},
                          {"cycles", integer()},
                          {"planned_gait_cycles", integer()},
                          {"wakeup_latency", latency_schema()},
                          {"compute_time", latency_schema()},
                          {"overruns", integer()}});
    case Topic::acceptance_result: {
      const json state = {{"type", "string"}, {"enum", {"passed", "failed", "not_judged"}}};
      const json check =
          object_of({{"name", text()}, {"measured", number()}, {"limit", number()}, {"unit", text()}, {"state", state}});
      return with_header({{"passed", boolean()}, {"checks", array_of(check)}});
    }
    case Topic::run_info:
      return with_header({{"bench", text()},
                          {"scenario", text()},
                          {"scenario_yaml", text()},
                          {"scenario_yaml_truncated", boolean()},
                          {"lockstep", boolean()},
                          {"period_s", number()},
                          {"legbench_version", text()}});
  }
  return json::object();
}

std::string schema_name(Topic topic) {
  const std::string_view name = telemetry::topic_name(topic);  // "legbench/JointState"
  return "legbench::msg::" + std::string(name.substr(name.find('/') + 1));
}

}  // namespace legbench::dashboard
