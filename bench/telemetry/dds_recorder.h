#pragma once
// DdsRecorder: subscribes to every legbench telemetry topic (dds_topics.h) on a domain and turns
// what arrives back into the C++ samples of telemetry_sample.h, kept in memory in arrival order.
// Tests and `legbench record` use it; the dashboard builds on it later.
//
//   DdsRecorder recorder({.domain_id = 0, .run_id = "bench1-20261214T0300Z"});  // "" = every run
//   recorder.wait_until([](const DdsRecorder& r) { return r.joint_states().size() >= 5000; }, 10s);
//   for (const auto& js : recorder.joint_states()) use(js.seq, js.sample.joints[0]);
//
// Its readers are reliable and keep-all, with the topic's durability: transient-local for Event,
// RunStatus, AcceptanceResult and RunInfo, so a recorder started late still gets what the writers
// keep. It does not own a thread: poll() (or wait_until(), which polls) takes the samples on the
// caller's thread, which must call it often enough — Cyclone holds what arrives in between (keep-all).
// `legbench record` (bench/commands/record_command.cpp) polls, writes and clear()s.
// Setup failures throw TelemetryError (dds_entities.h) with Cyclone's reason.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <legbench/bench/telemetry/dds_topics.h>
#include <legbench/bench/telemetry/security_identity.h>
#include <legbench/bench/telemetry/telemetry_sample.h>

namespace legbench::telemetry {

template <typename T>
struct Received {
  std::string run_id;
  std::uint64_t seq = 0;  // JointState's sequence number; 0 for the other topics
  T sample;
  // When the writer wrote it (the DDS source timestamp, CLOCK_REALTIME of the writer's host). One
  // writer thread writes every topic of a run, so these order samples across topics as written.
  std::int64_t source_time_ns = 0;
};

struct DdsRecorderOptions {
  std::uint32_t domain_id = 0;
  std::string run_id;  // keep only this run's samples; empty: every run's
  // --security DIR: the participant is secured as this role (dds_security.h); none: a plain one.
  std::optional<SecurityIdentity> security = std::nullopt;
};

// What a recorder kept, moved out in one piece (DdsRecorder::take_batch), for a consumer on another
// thread (the dashboard hands it from its DDS thread to its server thread).
struct ReceivedBatch {
  std::vector<Received<JointStateSample>> joint_states;
  std::vector<Received<DriveStatusSample>> drive_statuses;
  std::vector<Received<ContactSample>> contacts;
  std::vector<Received<EventSample>> events;
  std::vector<Received<RunStatusSample>> run_statuses;
  std::vector<Received<AcceptanceResultSample>> acceptance_results;
  std::vector<Received<RunInfoSample>> run_infos;
  bool empty() const {
    return joint_states.empty() && drive_statuses.empty() && contacts.empty() && events.empty() &&
           run_statuses.empty() && acceptance_results.empty() && run_infos.empty();
  }
};

class DdsRecorder {
 public:
  explicit DdsRecorder(DdsRecorderOptions options);
  DdsRecorder(const DdsRecorder&) = delete;
  DdsRecorder& operator=(const DdsRecorder&) = delete;
  ~DdsRecorder();

  // Takes everything that has arrived, without waiting. Returns how many samples it kept.
  std::size_t poll();
  // Polls, waiting for data in between, until done(*this) or the timeout; false on timeout.
  bool wait_until(const std::function<bool(const DdsRecorder&)>& done, std::chrono::nanoseconds timeout);
  // Waits until at least `writers` writers match the reader of `topic`; false on timeout.
  bool wait_for_writers(Topic topic, std::size_t writers, std::chrono::nanoseconds timeout);

  const std::vector<Received<JointStateSample>>& joint_states() const { return kept_.joint_states; }
  const std::vector<Received<DriveStatusSample>>& drive_statuses() const { return kept_.drive_statuses; }
  const std::vector<Received<ContactSample>>& contacts() const { return kept_.contacts; }
  const std::vector<Received<EventSample>>& events() const { return kept_.events; }
  const std::vector<Received<RunStatusSample>>& run_statuses() const { return kept_.run_statuses; }
  const std::vector<Received<AcceptanceResultSample>>& acceptance_results() const { return kept_.acceptance_results; }
  const std::vector<Received<RunInfoSample>>& run_infos() const { return kept_.run_infos; }
  // Anything kept, of any topic.
  bool has_samples() const;
  // Forgets what was kept (a long recording takes, uses and clears, so memory stays bounded).
  void clear();
  // Moves out what was kept; the recorder is empty after, as after clear().
  ReceivedBatch take_batch();
  // How many writers (daemons) the reader of `topic` is matched with now.
  std::size_t matched_writers(Topic topic) const;

 private:
  struct Dds;  // the Cyclone entities (dds_recorder.cpp)

  DdsRecorderOptions options_;
  std::unique_ptr<Dds> dds_;
  ReceivedBatch kept_;  // what poll() took, until clear() or take_batch()
};

}  // namespace legbench::telemetry
