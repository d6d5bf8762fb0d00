// The bench service's feed messages: see bench_json.h.

#include <legbench/bench/dashboard/bench_json.h>

#include <cmath>

namespace legbench::dashboard {

namespace {
nlohmann::json number_or_null(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(); }
}  // namespace

nlohmann::json bench_message(const service::BenchStatusMessage& s) {
  nlohmann::json drives = nlohmann::json::array();
  for (const service::DriveWatchState& d : s.drives) {
    drives.push_back({{"joint", d.joint},
                      {"node", d.node},
                      {"seen", d.seen},
                      {"nmt", d.nmt_state},
                      {"cia402", d.cia402_state},
                      {"temperature_C", number_or_null(d.temperature_C)},
                      {"heartbeat_age_s", number_or_null(d.heartbeat_age_s)},
                      {"emcy_code", d.last_emcy_code},
                      {"emcy", d.last_emcy}});
  }
  nlohmann::json queue = nlohmann::json::array();
  for (const service::QueuedRequestState& q : s.queue) {
    queue.push_back({{"request", q.request_id}, {"requester", q.requester}, {"scenario", q.scenario}});
  }
  return {{"type", "bench"},     {"bench", s.bench},         {"state", s.state},
          {"run", s.run_id},     {"detail", s.detail},       {"insecure", s.insecure},
          {"bus", s.bus},        {"bus_state", s.bus_state}, {"bus_load", number_or_null(s.bus_load)},
          {"drives", drives},    {"queue", queue},           {"runs_done", s.runs_done}};
}

nlohmann::json reply_message(const service::RunReplyMessage& r) {
  return {{"type", "reply"},         {"request", r.request_id},   {"kind", service::to_string(r.kind)},
          {"queue_position", r.queue_position}, {"reason", r.reason}, {"run", r.run_id},
          {"run_folder", r.run_folder}, {"verdict", r.verdict},   {"exit_code", r.exit_code}};
}

}  // namespace legbench::dashboard
