#pragma once
// The DDS topics of legbench telemetry and their QoS — the contract with every subscriber (the
// recorder, the lab dashboard, `ddsperf`-style tools). Types are idl/legbench.idl, module
// legbench::msg; every type is keyed by run_id, so each run is one instance per topic.
//
// | topic                        | type                             | durability      | history (writer)  |
// |------------------------------|----------------------------------|-----------------|-------------------|
// | legbench/JointState          | legbench::msg::JointState        | volatile        | keep-last 1000    |
// | legbench/DriveStatus         | legbench::msg::DriveStatus       | volatile        | keep-last 1000    |
// | legbench/Contact             | legbench::msg::Contact           | volatile        | keep-last 1000    |
// | legbench/Event               | legbench::msg::Event             | transient-local | keep-last 256     |
// | legbench/RunStatus           | legbench::msg::RunStatus         | transient-local | keep-last 1       |
// | legbench/AcceptanceResult    | legbench::msg::AcceptanceResult  | transient-local | keep-last 1       |
// | legbench/RunInfo             | legbench::msg::RunInfo           | transient-local | keep-last 1       |
//
// All writers: reliable, max-blocking-time 100 ms, one participant, default partition.
// - The stream topics (JointState, DriveStatus, Contact, up to 500 Hz each) keep 1000 samples per
//   run (2 s at 500 Hz) for retransmission: a reader that keeps up loses nothing; one that stalls
//   for longer loses the oldest (keep-last), never blocks the loop. Cyclone also throttles a writer
//   whose unacknowledged data passes its high-water mark; a write that waits longer than the
//   max-blocking-time fails and is counted (DdsPublisherStats::write_errors), it is not retried.
// - The status topics are kept by the writer for late joiners (transient-local): a dashboard that
//   starts in the middle of a run gets the last 256 events, the latest RunStatus, the RunInfo and
//   the AcceptanceResult of each run still published by this process. A reader must ask for
//   transient-local durability to get them. (Cyclone takes the depth kept for late joiners from
//   the durability-service history, default keep-last 1, not from the writer's history; the
//   writers set both to the depth above. A test proves it with two Events.)
// The recorder's readers (DdsRecorder): reliable, keep-all, the durability of the topic (volatile /
// transient-local): a recorder wants every sample it can get.

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace legbench::telemetry {

enum class Topic : std::uint8_t { joint_state, drive_status, contact, event, run_status, acceptance_result, run_info };
inline constexpr std::size_t kTopicCount = 7;

inline constexpr std::array<std::string_view, kTopicCount> kTopicNames = {
    "legbench/JointState", "legbench/DriveStatus",       "legbench/Contact", "legbench/Event",
    "legbench/RunStatus",  "legbench/AcceptanceResult", "legbench/RunInfo"};

constexpr std::string_view topic_name(Topic topic) { return kTopicNames[static_cast<std::size_t>(topic)]; }
constexpr std::size_t topic_index(Topic topic) { return static_cast<std::size_t>(topic); }

inline constexpr std::int32_t kStreamHistoryDepth = 1000;
inline constexpr std::int32_t kEventHistoryDepth = 256;
inline constexpr std::int32_t kRunStatusHistoryDepth = 1;
inline constexpr std::int32_t kAcceptanceHistoryDepth = 1;
inline constexpr std::int32_t kRunInfoHistoryDepth = 1;
inline constexpr std::chrono::milliseconds kMaxBlockingTime{100};

constexpr bool is_transient_local(Topic topic) {
  return topic == Topic::event || topic == Topic::run_status || topic == Topic::acceptance_result ||
         topic == Topic::run_info;
}

constexpr std::int32_t writer_history_depth(Topic topic) {
  switch (topic) {
    case Topic::event: return kEventHistoryDepth;
    case Topic::run_status: return kRunStatusHistoryDepth;
    case Topic::acceptance_result: return kAcceptanceHistoryDepth;
    case Topic::run_info: return kRunInfoHistoryDepth;
    default: return kStreamHistoryDepth;
  }
}

}  // namespace legbench::telemetry
