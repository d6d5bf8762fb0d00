// LiveRuns: see live_runs.h.

#include <legbench/bench/dashboard/live_runs.h>

#include <algorithm>
#include <array>

#include <legbench/bench/dashboard/past_runs.h>
#include <legbench/bench/dashboard/plot_streams.h>
#include <legbench/bench/report/check_state_json.h>
#include <legbench/bench/run/text_escaping.h>
#include <legbench/bench/dashboard/sample_json.h>

namespace legbench::dashboard {

using nlohmann::json;

namespace {

constexpr double kNsPerS = 1e9;

// Text from DDS may be any bytes: what is not UTF-8 becomes U+FFFD (dump() would throw).
FeedMessage message(const json& value, bool droppable) {
  return {bench::json_text(value), droppable};
}

json series_message(const std::string& run, const char* stream, json points) {
  return {{"type", "series"}, {"run", run}, {"stream", stream}, {"points", std::move(points)}};
}

json phase_message_of(const std::string& run, const std::string& phase, double run_time_s) {
  return {{"type", "phase"}, {"run", run}, {"phase", phase}, {"run_time_s", run_time_s}};
}

// A sample's JSON (sample_json.h) as a feed message: its type, the run as "run", no DDS stamp.
template <typename Sample>
json feed_message(const char* type, const telemetry::Received<Sample>& s) {
  json m = to_json(s);
  m.erase("run_id");
  m.erase("source_time_ns");
  m["type"] = type;
  m["run"] = s.run_id;
  return m;
}

void keep_last(std::deque<json>& kept, json value, std::size_t limit) {
  kept.push_back(std::move(value));
  while (kept.size() > limit) kept.pop_front();
}

}  // namespace

LiveRuns::Run::Run() : joints(kJointSeries), contact(kContactSeries) {}

LiveRuns::Run& LiveRuns::run(const std::string& id, Clock::time_point now, std::vector<FeedMessage>& out) {
  auto it = runs_.find(id);
  if (it == runs_.end()) {
    auto made = std::make_unique<Run>();
    made->id = id;
    made->order = next_order_++;
    it = runs_.emplace(id, std::move(made)).first;
    forget_old_runs();
    it = runs_.find(id);
    it->second->last_sample = now;
    out.push_back(message(run_message(*it->second), false));
  }
  Run& r = *it->second;
  r.last_sample = now;
  if (r.state == "lost") {  // it speaks again (a stalled network, not a dead daemon)
    r.state = "live";
    out.push_back(message(run_message(r), false));
  }
  return r;
}

json LiveRuns::phase_message(const Run& r) { return phase_message_of(r.id, r.phase, r.run_time_s); }

json LiveRuns::run_message(const Run& r) const {
  json m = {{"type", "run"}, {"run", r.id}, {"state", r.state}};
  m.update(r.info);
  m["streams"] = {{"joints", joint_series_names()}, {"contact", contact_series_names()}};
  return m;
}

void LiveRuns::forget_old_runs() {
  while (runs_.size() > kKeptRuns) {
    // The oldest run that is not live; if all are live, the oldest.
    const auto rank = [](const Run& r) { return std::pair(r.state == "live", r.order); };
    auto victim = runs_.begin();
    for (auto it = runs_.begin(); it != runs_.end(); ++it) {
      if (rank(*it->second) < rank(*victim->second)) victim = it;
    }
    runs_.erase(victim);
  }
}

void LiveRuns::take(const telemetry::ReceivedBatch& batch, Clock::time_point now, std::vector<FeedMessage>& out) {
  for (const auto& s : batch.run_infos) {
    Run& r = run(s.run_id, now, out);
    r.info["bench"] = std::string(s.sample.bench.view());
    r.info["scenario"] = std::string(s.sample.scenario.view());
    r.info["lockstep"] = s.sample.lockstep;
    r.info["period_s"] = s.sample.period_s;
    r.info["legbench_version"] = std::string(s.sample.legbench_version.view());
    out.push_back(message(run_message(r), false));
  }
  std::array<double, kJointSeries> joint_values{};
  for (const auto& s : batch.joint_states) {
    Run& r = run(s.run_id, now, out);
    r.run_time_s = static_cast<double>(s.sample.run_time_ns) / kNsPerS;
    if (s.sample.phase.view() != r.phase) {
      r.phase = std::string(s.sample.phase.view());
      out.push_back(message(phase_message(r), false));
    }
    joint_series_values(s.sample, joint_values);
    r.joints.add(r.run_time_s, joint_values);
  }
  std::array<double, kContactSeries> contact_values{};
  for (const auto& s : batch.contacts) {
    Run& r = run(s.run_id, now, out);
    contact_series_values(s.sample, contact_values);
    r.contact.add(static_cast<double>(s.sample.run_time_ns) / kNsPerS, contact_values);
  }
  for (const auto& s : batch.drive_statuses) run(s.run_id, now, out);
  for (const auto& s : batch.events) {
    Run& r = run(s.run_id, now, out);
    const json m = {{"type", "event"},
                    {"run", r.id},
                    {"time_s", static_cast<double>(s.sample.run_time_ns) / kNsPerS},
                    {"severity", severity_name(s.sample.severity)},
                    {"source", std::string(s.sample.source.view())},
                    {"code", s.sample.code},
                    {"text", std::string(s.sample.text.view())}};
    keep_last(r.events, m, kKeptEvents);
    out.push_back(message(m, false));
  }
  for (const auto& s : batch.run_statuses) {
    Run& r = run(s.run_id, now, out);
    json m = feed_message("status", s);
    const bool first = r.status.is_null();
    if (first || r.info.value("bench", "") != m["bench"] || r.info.value("scenario", "") != m["scenario"]) {
      r.info["bench"] = m["bench"];
      r.info["scenario"] = m["scenario"];
      out.push_back(message(run_message(r), false));
    }
    m["run_time_s"] = r.run_time_s;
    r.status = m;
    out.push_back(message(m, true));
  }
  for (const auto& s : batch.acceptance_results) {
    Run& r = run(s.run_id, now, out);
    const json m = feed_message("acceptance", s);
    r.acceptance = m;
    r.state = "ended";
    out.push_back(message(run_message(r), false));
    out.push_back(message(m, false));
  }
}

void LiveRuns::flush(Clock::time_point now, std::vector<FeedMessage>& out) {
  for (auto& [id, r] : runs_) {
    if (!r->joints.empty()) {
      json point = to_json(r->joints.take());
      keep_last(r->joint_points, point, kKeptPoints);
      out.push_back(message(series_message(id, "joints", json::array({std::move(point)})), true));
    }
    if (!r->contact.empty()) {
      json point = to_json(r->contact.take());
      keep_last(r->contact_points, point, kKeptPoints);
      out.push_back(message(series_message(id, "contact", json::array({std::move(point)})), true));
    }
    if (r->state == "live" && now - r->last_sample > kSilenceForLost) {
      r->state = "lost";
      out.push_back(message(run_message(*r), false));
    }
  }
}

std::vector<FeedMessage> LiveRuns::snapshot() const {
  std::vector<const Run*> ordered;
  for (const auto& [id, r] : runs_) ordered.push_back(r.get());
  std::sort(ordered.begin(), ordered.end(), [](const Run* a, const Run* b) { return a->order < b->order; });
  std::vector<FeedMessage> out;
  for (const Run* r : ordered) {
    out.push_back(message(run_message(*r), false));
    if (!r->status.is_null()) out.push_back(message(r->status, false));
    if (!r->phase.empty()) out.push_back(message(phase_message(*r), false));
    for (const json& e : r->events) out.push_back(message(e, false));
    const auto points = [](const std::deque<json>& kept) { return json(std::vector<json>(kept.begin(), kept.end())); };
    if (!r->joint_points.empty()) out.push_back(message(series_message(r->id, "joints", points(r->joint_points)), false));
    if (!r->contact_points.empty()) {
      out.push_back(message(series_message(r->id, "contact", points(r->contact_points)), false));
    }
    if (!r->acceptance.is_null()) out.push_back(message(r->acceptance, false));
  }
  return out;
}

json LiveRuns::summary() const {
  json list = json::array();
  for (const auto& [id, r] : runs_) {
    json entry = {{"run", id}, {"state", r->state}, {"run_time_s", r->run_time_s}};
    entry["bench"] = r->info.value("bench", "");
    entry["scenario"] = r->info.value("scenario", "");
    if (!r->status.is_null()) {
      entry["phase"] = r->status["phase"];
      entry["cycle"] = r->status["cycle"];
      entry["cycles"] = r->status["cycles"];
    }
    entry["passed"] = r->acceptance.is_null() ? json() : r->acceptance["passed"];
    entry["not_judged"] = r->acceptance.is_null() ? json() : json(bench::not_judged_in_json(r->acceptance["checks"]));
    entry["events"] = r->events.size();
    list.push_back(std::move(entry));
  }
  return list;
}

std::size_t LiveRuns::live_count() const {
  return static_cast<std::size_t>(
      std::count_if(runs_.begin(), runs_.end(), [](const auto& entry) { return entry.second->state == "live"; }));
}

}  // namespace legbench::dashboard
