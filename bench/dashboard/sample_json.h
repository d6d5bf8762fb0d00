#pragma once
// The telemetry samples (bench/telemetry/telemetry_sample.h) as JSON with the IDL's field names and
// units (SI, latencies in µs, temperatures in °C), plus the run id and the JointState seq — what the
// Foxglove channels carry (foxglove_protocol.h) and what a tool reads from the dashboard's API.
// Each topic also has its JSON Schema (draft-07), so Foxglove Studio can offer every field to plot.

#include <string>

#include <nlohmann/json.hpp>

#include <legbench/bench/telemetry/dds_recorder.h>
#include <legbench/bench/telemetry/dds_topics.h>

namespace legbench::dashboard {

nlohmann::json to_json(const telemetry::Received<telemetry::JointStateSample>& s);
nlohmann::json to_json(const telemetry::Received<telemetry::DriveStatusSample>& s);
nlohmann::json to_json(const telemetry::Received<telemetry::ContactSample>& s);
nlohmann::json to_json(const telemetry::Received<telemetry::EventSample>& s);
nlohmann::json to_json(const telemetry::Received<telemetry::RunStatusSample>& s);
nlohmann::json to_json(const telemetry::Received<telemetry::AcceptanceResultSample>& s);
nlohmann::json to_json(const telemetry::Received<telemetry::RunInfoSample>& s);

// "info", "warning", "fault".
const char* severity_name(telemetry::Severity severity);

// The JSON Schema of to_json()'s output for the topic's sample type.
nlohmann::json json_schema(telemetry::Topic topic);
// The IDL type name, e.g. "legbench::msg::JointState".
std::string schema_name(telemetry::Topic topic);

}  // namespace legbench::dashboard
