// The operator actions' bodies: see action_requests.h.

#include <legbench/bench/dashboard/action_requests.h>

#include <nlohmann/json.hpp>

#include <legbench/bench/service/service_messages.h>

namespace legbench::dashboard {

namespace {

using nlohmann::json;
constexpr std::size_t kMaxScenarioNameBytes = 100;

std::variant<json, ActionRefusal> object_of(std::string_view body) {
  if (body.size() > kMaxActionBodyBytes) return ActionRefusal{"the body is larger than " + std::to_string(kMaxActionBodyBytes) + " bytes"};
  json value = json::parse(body, nullptr, false);
  if (value.is_discarded() || !value.is_object()) return ActionRefusal{"the body is not a JSON object"};
  return value;
}

// Printable ASCII only: an id goes into DDS, logs and the page.
bool is_plain_id(std::string_view id) {
  if (id.empty() || id.size() > service::kMaxIdBytes) return false;
  for (const char c : id) {
    if (c < 0x21 || c > 0x7e) return false;
  }
  return true;
}

}  // namespace

bool is_scenario_name(std::string_view name) {
  constexpr std::string_view kSuffix = ".yaml";
  if (name.size() <= kSuffix.size() || name.size() > kMaxScenarioNameBytes || name.front() == '.' ||
      !name.ends_with(kSuffix)) {
    return false;
  }
  for (const char c : name) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                       c == '-' || c == '.';
    if (!plain) return false;
  }
  return true;
}

std::variant<RunForm, ActionRefusal> parse_run_form(std::string_view body) {
  auto parsed = object_of(body);
  if (auto* refusal = std::get_if<ActionRefusal>(&parsed)) return *refusal;
  const json& value = std::get<json>(parsed);
  for (const auto& [key, field] : value.items()) {
    if (key != "scenario" && key != "lockstep" && key != "cycles") return ActionRefusal{"unknown field \"" + key + "\""};
  }
  RunForm form;
  const auto scenario = value.find("scenario");
  if (scenario == value.end() || !scenario->is_string()) return ActionRefusal{"\"scenario\" (a file name) is missing"};
  form.scenario = scenario->get<std::string>();
  if (!is_scenario_name(form.scenario)) {
    return ActionRefusal{"\"scenario\" must be a plain file name of the scenarios folder (NAME.yaml), not a path"};
  }
  if (const auto lockstep = value.find("lockstep"); lockstep != value.end()) {
    if (!lockstep->is_boolean()) return ActionRefusal{"\"lockstep\" must be true or false"};
    form.lockstep = lockstep->get<bool>();
  }
  if (const auto cycles = value.find("cycles"); cycles != value.end()) {
    if (!cycles->is_number_unsigned() || cycles->get<std::uint64_t>() > kMaxRunCycles) {
      return ActionRefusal{"\"cycles\" must be a whole number from 0 (the scenario's) to " + std::to_string(kMaxRunCycles)};
    }
    form.cycles = static_cast<std::uint32_t>(cycles->get<std::uint64_t>());
  }
  return form;
}

std::variant<RequestIdForm, ActionRefusal> parse_request_id_form(std::string_view body) {
  auto parsed = object_of(body);
  if (auto* refusal = std::get_if<ActionRefusal>(&parsed)) return *refusal;
  const json& value = std::get<json>(parsed);
  const auto request = value.find("request");
  if (value.size() != 1 || request == value.end() || !request->is_string()) {
    return ActionRefusal{"the body must be {\"request\": \"ID\"}"};
  }
  RequestIdForm form{request->get<std::string>()};
  if (!is_plain_id(form.request_id)) return ActionRefusal{"\"request\" is not a request id"};
  return form;
}

}  // namespace legbench::dashboard
