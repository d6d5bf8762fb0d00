#include <legbench/bench/run/embedded_bench.h>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <limits>
#include <optional>
#include <string_view>
#include <utility>

#include <spdlog/spdlog.h>


namespace legbench::bench {

namespace {

constexpr std::string_view kSocketPrefix = "legbench-";

// The PID in "legbench-PID-N.sock" or "legbench-PID-N.sock.ctl", the names fresh_socket_path() makes;
// nullopt for any other name.
std::optional<pid_t> embedded_socket_owner(const std::string& name) {
  if (!name.starts_with(kSocketPrefix)) return std::nullopt;
  std::string_view rest = std::string_view(name).substr(kSocketPrefix.size());
  if (rest.ends_with(".ctl")) rest.remove_suffix(4);
  if (!rest.ends_with(".sock")) return std::nullopt;
  rest.remove_suffix(5);
  const std::size_t dash = rest.find('-');
  if (dash == std::string_view::npos || dash == 0 || dash + 1 == rest.size()) return std::nullopt;
  const auto all_digits = [](std::string_view t) { return std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; }); };
  if (!all_digits(rest.substr(0, dash)) || !all_digits(rest.substr(dash + 1))) return std::nullopt;
  long long pid = 0;
  const auto [end, error] = std::from_chars(rest.data(), rest.data() + dash, pid);
  if (error != std::errc() || pid <= 0 || pid > std::numeric_limits<pid_t>::max()) return std::nullopt;
  return static_cast<pid_t>(pid);
}

std::filesystem::path fresh_socket_path() {
  static std::atomic<int> counter{0};
  return std::filesystem::temp_directory_path() /
         (std::string(kSocketPrefix) + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".sock");
}

}  // namespace

std::size_t remove_stale_embedded_sockets(const std::filesystem::path& dir) {
  std::size_t removed = 0;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    std::error_code type_error;
    if (!entry.is_socket(type_error)) continue;  // only sockets: never a user's file of a similar name
    const std::optional<pid_t> owner = embedded_socket_owner(entry.path().filename().string());
    // ESRCH: no such process. EPERM means it lives (another user's): left alone, as is our own.
    if (!owner || *owner == ::getpid() || ::kill(*owner, 0) == 0 || errno != ESRCH) continue;
    std::error_code remove_error;
    if (std::filesystem::remove(entry.path(), remove_error)) {
      ++removed;
      spdlog::debug("removed {}, left by the embedded bench of process {}, which is gone", entry.path().string(), *owner);
    }
  }
  return removed;
}

plant::JointVector embedded_home_angles(const config::Scenario& scenario) { return scenario.joints.sample(0.0).q; }

EmbeddedBench::EmbeddedBench(const config::Scenario& scenario, const plant::LegParameters& emulated_leg,
                             const config::BenchConfig& bench, bool lockstep,
                             const std::vector<emulator::FaultSpec>& faults, ContactFeed* contact)
    : socket_path_(fresh_socket_path()) {
  // A daemon that was killed could not remove its hub's sockets; the next one does.
  remove_stale_embedded_sockets(socket_path_.parent_path());
  EmulatedBenchOptions options;
  options.lockstep = lockstep;
  options.faults = faults;
  // The leg stands in the scenario's start pose, as an operator sets it on the bench before a run (and
  // the daemon homes it there: embedded_home_angles). At q = 0 a scenario whose start pose has the heel
  // on the ground would start with the foot in the ground.
  options.start_q = embedded_home_angles(scenario);
  options.contact = contact;
  options.on_event = [](const emulator::EmulatorEvent& event) { spdlog::debug("emulator: axis {} event", event.axis); };
  options.on_message = [](std::string_view text) { spdlog::info("emulator: {}", text); };
  // The drives first: a bad fault spec is refused before a hub is made.
  drives_ = std::make_unique<EmulatedBench>(&scenario, emulated_leg, bench, std::move(options));

  can::VirtualHubOptions hub;
  hub.socket_path = socket_path_.string();
  hub.pacing = !lockstep;
  // In real time the hub and the emulated drives stand for hardware, which never lags behind a loaded
  // host: they run just below the loop's priority (when the loop asks for one and may have it).
  if (!lockstep && bench.realtime.priority > 1) hub.realtime_priority = bench.realtime.priority - 1;
  hub_ = std::make_unique<can::VirtualHub>(hub);
  hub_->start();
  if (hub_->realtime_error() != 0) spdlog::warn("the embedded CAN hub runs without real-time priority (errno {})", hub_->realtime_error());
  drives_->start(bus_url());
}

EmbeddedBench::~EmbeddedBench() { stop(); }

bool EmbeddedBench::answers_syncs(int joint) const noexcept {
  const emulator::EmulatorRunner* runner = drives_ ? drives_->runner() : nullptr;
  return runner != nullptr && runner->answers_syncs(joint);
}

can::HubStats EmbeddedBench::stop() {
  if (stopped_) return stats_;
  stopped_ = true;
  if (drives_) drives_->stop();
  if (hub_) stats_ = hub_->stop();
  return stats_;
}

}  // namespace legbench::bench
