#pragma once
// The page's messages of the bench service (feed messages beside live_runs.h's):
//   {"type":"bench", "bench", "state", "run", "detail", "insecure", "bus", "bus_state", "bus_load",
//    "drives":[{"joint","node","seen","nmt","cia402","temperature_C","heartbeat_age_s","emcy_code","emcy"}],
//    "queue":[{"request","requester","scenario"}], "runs_done"}
//   {"type":"reply", "request", "kind" (accepted|refused|started|finished), "queue_position", "reason",
//    "run", "run_folder", "verdict", "exit_code"}
// A temperature or heartbeat age not known (NaN) is null.

#include <nlohmann/json.hpp>

#include <legbench/bench/service/service_messages.h>

namespace legbench::dashboard {

nlohmann::json bench_message(const service::BenchStatusMessage& status);
nlohmann::json reply_message(const service::RunReplyMessage& reply);

}  // namespace legbench::dashboard
