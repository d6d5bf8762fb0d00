#pragma once
// LiveRuns: what the dashboard knows of the runs on its DDS domain, built from the samples its
// subscriber takes (any number of daemons; runs told apart by run id, each with its bench name), and
// the feed messages (JSON text) the page gets:
//
//   {"type":"run", "run", "bench", "scenario", "lockstep", "period_s", "state", "streams": {name: [series]}}
//   {"type":"status", "run", "phase", "progress", "cycle", "cycles", "planned_gait_cycles",
//    "wakeup_latency": {p50_us, p99_us, p999_us, max_us}, "compute_time": {...}, "overruns", "run_time_s"}
//   {"type":"phase", "run", "phase", "run_time_s"}  every phase change, as the JointState samples carry it
//    (RunStatus comes twice a second: a lockstep phase can be shorter)
//   {"type":"series", "run", "stream": "joints"|"contact", "points": [{t: [first, last], n, min, max, last}]}
//   {"type":"event", "run", "time_s", "severity": info|warning|fault, "source", "code", "text"}
//   {"type":"acceptance", "run", "passed", "checks": [{name, measured, limit, unit, state}]}
//    state "passed", "failed" or "not_judged" (bench/telemetry/check_state.h; measured is 0 then)
//
// A run's state: "live" while samples come, "ended" once its AcceptanceResult is in, "lost" when
// nothing came for kSilenceForLost and there is no verdict (the daemon stopped or died). Series
// points are made by flush() (the server calls it ~50 times a second), one envelope point per
// stream per flush (envelope_bucket.h); the recent points are kept so that a page opened in the
// middle of a run starts with them (snapshot()). Single-threaded: the server's thread owns it.

#include <chrono>
#include <cstddef>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <legbench/bench/dashboard/envelope_bucket.h>
#include <legbench/bench/telemetry/dds_recorder.h>

namespace legbench::dashboard {

struct FeedMessage {
  std::string text;
  bool droppable = false;  // plot data and status (outgoing_queue.h)
};

class LiveRuns {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr auto kSilenceForLost = std::chrono::seconds(3);
  static constexpr std::size_t kKeptPoints = 600;    // per stream: 12 s at 50 points/s
  static constexpr std::size_t kKeptEvents = 1000;   // per run
  static constexpr std::size_t kKeptRuns = 20;       // the oldest finished ones are forgotten

  // Takes a batch from the subscriber; appends the messages to send now.
  void take(const telemetry::ReceivedBatch& batch, Clock::time_point now, std::vector<FeedMessage>& out);
  // Makes the series points of what came since the last flush, and notices runs that went silent.
  void flush(Clock::time_point now, std::vector<FeedMessage>& out);
  // Everything a client that connects now needs, in order: each run, its status, events, recent
  // points and verdict.
  std::vector<FeedMessage> snapshot() const;
  // [{run, bench, scenario, state, phase, cycle, cycles, passed, not_judged}] for the API (not_judged:
  // how many of the verdict's checks were not judged; null, as passed, before the verdict).
  nlohmann::json summary() const;
  std::size_t live_count() const;

 private:
  struct Run {
    std::string id;
    std::uint64_t order = 0;  // first seen
    nlohmann::json info = nlohmann::json::object();
    nlohmann::json status;      // the latest "status" message, or null
    nlohmann::json acceptance;  // the "acceptance" message, or null
    std::deque<nlohmann::json> events;
    std::string state = "live";
    Clock::time_point last_sample{};
    double run_time_s = 0;
    std::string phase;  // of the latest JointState
    EnvelopeBucket joints;
    EnvelopeBucket contact;
    std::deque<nlohmann::json> joint_points;
    std::deque<nlohmann::json> contact_points;
    Run();
  };

  Run& run(const std::string& id, Clock::time_point now, std::vector<FeedMessage>& out);
  nlohmann::json run_message(const Run& run) const;
  static nlohmann::json phase_message(const Run& run);
  void forget_old_runs();

  std::map<std::string, std::unique_ptr<Run>> runs_;
  std::uint64_t next_order_ = 0;
};

}  // namespace legbench::dashboard
