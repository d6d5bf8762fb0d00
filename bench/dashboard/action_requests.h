#pragma once
// The bodies of the dashboard's operator actions (POST /api/run, /api/cancel, /api/arm), parsed and
// bounded before anything is sent to a bench: small JSON objects, every field checked, anything else a
// reason for a 400. A pure function of the bytes, so that the tests and a fuzzer can call it on anything.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>

namespace legbench::dashboard {

// The largest action body the server reads (the forms are a few dozen bytes).
inline constexpr std::size_t kMaxActionBodyBytes = 4096;
// The most cycles a run from the page may ask for (0: the scenario's own).
inline constexpr std::uint32_t kMaxRunCycles = 10000;

// {"scenario": "acceptance_gait.yaml", "lockstep": true, "cycles": 2}
struct RunForm {
  std::string scenario;  // a plain name in the scenarios folder (is_scenario_name)
  bool lockstep = false;
  std::uint32_t cycles = 0;
};

// {"request": "ID"}: Cancel and Arm.
struct RequestIdForm {
  std::string request_id;
};

struct ActionRefusal {
  std::string reason;
};

std::variant<RunForm, ActionRefusal> parse_run_form(std::string_view body);
std::variant<RequestIdForm, ActionRefusal> parse_request_id_form(std::string_view body);

// A scenario's file name as the page may name it: letters, digits, '_', '-', '.', ending in .yaml, not
// starting with '.', at most 100 bytes. No '/', so never a path ("../x.yaml", "/etc/x.yaml").
bool is_scenario_name(std::string_view name);

}  // namespace legbench::dashboard
