#pragma once
// The DDS topics of legbench telemetry and their QoS — the contract with every subscriber (the
// recorder, the lab dashboard, `ddsperf`-style tools). Types are idl/legbench.idl, module
// legbench::msg; every type is keyed by run_id, so each run is one instance per topic.
//
// | topic                        | type                             | durability      | history (writer)                   |
// |------------------------------|----------------------------------|-----------------|------------------------------------|
// | legbench/JointState          | legbench::msg::JointState        | transient-local | keep-all; late joiners: last 2000  |
// | legbench/DriveStatus         | legbench::msg::DriveStatus       | transient-local | keep-all; late joiners: last 2000  |
// | legbench/Contact             | legbench::msg::Contact           | transient-local | keep-all; late joiners: last 2000  |
// | legbench/Event               | legbench::msg::Event             | transient-local | keep-last 256                      |
// | legbench/RunStatus           | legbench::msg::RunStatus         | transient-local | keep-last 1                        |
// | legbench/AcceptanceResult    | legbench::msg::AcceptanceResult  | transient-local | keep-last 1                        |
// | legbench/RunInfo             | legbench::msg::RunInfo           | transient-local | keep-last 1                        |
//
// All writers: reliable, max-blocking-time 100 ms, one participant, default partition.
// - Every reader gets every sample: the stream topics (JointState, DriveStatus, Contact, up to
//   500 Hz each) are transient-local too, and keep their last 2000 samples per run (4 s at 500 Hz)
//   for a reader that matches late — one started before the daemon, whose discovery completes after
//   the first samples, or one that joins up to 1 s into a run (docs/telemetry.md). A reader must
//   ask for transient-local durability to get them (legbench record and the dashboard do).
// - The stream writers keep all unacknowledged samples (keep-all), so a matched reliable reader is
//   never overtaken silently: when it falls behind, Cyclone throttles the writer; a write that waits
//   longer than the max-blocking-time fails and is counted (DdsPublisherStats::write_errors, part of
//   a run's telemetry_loss). The writer thread is not the loop: in real time the loop's ring takes the
//   wait (and counts what it drops), in lockstep the loop waits for the ring (TelemetryQueueOptions).
// - The status topics: a dashboard that starts in the middle of a run gets the last 256 events,
//   the latest RunStatus, the RunInfo and the AcceptanceResult of each run still published by this
//   process. (Cyclone takes the depth kept for late joiners from the durability-service history,
//   default keep-last 1, not from the writer's history; the writers set it to the depths above. A
//   test proves it with two Events.)
// The recorder's readers (DdsRecorder): reliable, keep-all, transient-local: a recorder wants every
// sample it can get.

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

// Kept for late joiners of a stream topic: 4 s at 500 Hz, 2 s at 1 kHz.
inline constexpr std::int32_t kStreamHistoryDepth = 2000;
inline constexpr std::int32_t kEventHistoryDepth = 256;
inline constexpr std::int32_t kRunStatusHistoryDepth = 1;
inline constexpr std::int32_t kAcceptanceHistoryDepth = 1;
inline constexpr std::int32_t kRunInfoHistoryDepth = 1;
inline constexpr std::chrono::milliseconds kMaxBlockingTime{100};

// The loop's topics, many samples a second; the others say what happens in a run.
constexpr bool is_stream(Topic topic) {
  return topic == Topic::joint_state || topic == Topic::drive_status || topic == Topic::contact;
}

// Every topic: late joiners get the history above.
constexpr bool is_transient_local(Topic) { return true; }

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
