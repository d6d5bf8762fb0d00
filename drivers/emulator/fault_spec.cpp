#include <legbench/drivers/emulator/fault_spec.h>

#include <array>
#include <charconv>
#include <cmath>
#include <utility>

#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/plant/leg_parameters.h>

namespace legbench::emulator {

namespace {

constexpr std::array<std::pair<std::string_view, FaultKind>, 9> kKinds{{
    {"following-error", FaultKind::following_error},
    {"heartbeat-loss", FaultKind::heartbeat_loss},
    {"rpdo-timeout", FaultKind::rpdo_timeout},
    {"over-current", FaultKind::over_current},
    {"over-temperature", FaultKind::over_temperature},
    {"silent", FaultKind::silent},
    {"bus-off", FaultKind::bus_off},
    {"plant-divergence", FaultKind::plant_divergence},
    {"host-stall", FaultKind::host_stall},
}};
constexpr std::string_view kKindList =
    "following-error, heartbeat-loss, rpdo-timeout, over-current, over-temperature, silent, bus-off[=ms], "
    "plant-divergence, host-stall[=ms]";
constexpr std::string_view kFormat = "JOINT_OR_NODE:KIND[@TIME_s], e.g. knee:following-error@1.5";
constexpr long kMaxBusOffMs = 3'600'000;  // an hour: beyond it surely a typo
constexpr long kMaxHostStallMs = 10'000;  // far beyond what a run survives (supervisor.h: host_stall)

[[noreturn]] void bad(std::string_view text, const std::string& what) {
  throw FaultSpecError("fault spec '" + std::string(text) + "': " + what);
}

}  // namespace

std::string_view to_string(FaultKind kind) {
  for (const auto& [name, k] : kKinds) {
    if (k == kind) return name;
  }
  return "fault";
}

FaultSpec parse_fault_spec(std::string_view text) {
  FaultSpec spec;
  spec.text = std::string(text);
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos) bad(text, "no ':' between the joint or node and the kind (" + std::string(kFormat) + ")");
  const std::string_view target = text.substr(0, colon);
  std::string_view rest = text.substr(colon + 1);
  if (target.empty()) bad(text, "no joint or node before ':' (knee, ankle_pf, ankle_ie or a node-id 1..127)");
  for (int j = 0; j < plant::kJointCount; ++j) {
    if (target == plant::kJointNames[j]) spec.joint = j;
  }
  if (!spec.joint) {
    unsigned node = 0;
    const auto [end, error] = std::from_chars(target.data(), target.data() + target.size(), node);
    if (error != std::errc() || end != target.data() + target.size() || !canopen::is_valid_node_id(node)) {
      bad(text, "'" + std::string(target) + "' is neither a joint (knee, ankle_pf, ankle_ie) nor a node-id 1..127");
    }
    spec.node = node;
  }
  const std::size_t at = rest.find('@');
  if (at != std::string_view::npos) {
    const std::string time(rest.substr(at + 1));
    rest = rest.substr(0, at);
    double seconds = 0.0;
    const auto [end, error] = std::from_chars(time.data(), time.data() + time.size(), seconds);
    if (time.empty() || error != std::errc() || end != time.data() + time.size() || !std::isfinite(seconds) ||
        seconds < 0.0 || seconds > kMaxFaultTime_s) {
      bad(text, "time '" + time + "' after '@' is not a number of seconds 0.." + std::to_string(static_cast<long>(kMaxFaultTime_s)));
    }
    spec.at_s = seconds;
  }
  std::string_view kind = rest;
  std::optional<std::string_view> argument;
  if (const std::size_t equals = rest.find('='); equals != std::string_view::npos) {
    kind = rest.substr(0, equals);
    argument = rest.substr(equals + 1);
  }
  bool known = false;
  for (const auto& [name, k] : kKinds) {
    if (kind == name) {
      spec.kind = k;
      known = true;
    }
  }
  if (!known) bad(text, "unknown kind '" + std::string(kind) + "' (known: " + std::string(kKindList) + ")");
  if (spec.kind == FaultKind::host_stall) spec.duration = kDefaultHostStall;
  if (argument) {
    if (spec.kind != FaultKind::bus_off && spec.kind != FaultKind::host_stall) {
      bad(text, "only bus-off and host-stall take a value ('=ms'), not " + std::string(kind));
    }
    const long max_ms = spec.kind == FaultKind::bus_off ? kMaxBusOffMs : kMaxHostStallMs;
    long ms = 0;
    const auto [end, error] = std::from_chars(argument->data(), argument->data() + argument->size(), ms);
    if (argument->empty() || error != std::errc() || end != argument->data() + argument->size() || ms <= 0 || ms > max_ms) {
      bad(text, std::string(kind) + " duration '" + std::string(*argument) + "' is not a whole number of milliseconds 1.." +
                    std::to_string(max_ms));
    }
    spec.duration = std::chrono::milliseconds(ms);
  }
  return spec;
}

}  // namespace legbench::emulator
