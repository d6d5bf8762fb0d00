#pragma once
// DdsPublisher: the bench's one DDS participant for telemetry. It owns a writer thread that drains
// a TelemetryQueue and writes every sample to its topic (dds_topics.h: names and QoS); the loop only
// try_pushes into the queue and never waits for DDS.
//
//   TelemetryQueue queue;                                   // made before the loop starts
//   DdsPublisher publisher(queue, {.domain_id = 0, .run_id = "bench1-20261214T0300Z"});
//   publisher.start();
//   ... loop: queue.try_push(JointStateSample{...});   other threads: queue.post(RunStatusSample{...});
//   publisher.stop();                                       // writes what is queued, then joins
//   publisher.stats();                                      // written, overflows, write errors
//
// One publisher is one run: its run id is set at construction and goes into every sample; the
// first JointState it takes from the queue has seq 0, each next one seq + 1. A write that fails
// still uses its seq, so a gap at a subscriber means loss between writer and reader; samples the
// loop could not queue (ring full) never get one and are counted as queue overflows instead.
// Setup failures (Cyclone cannot create the participant, a topic, a writer) throw TelemetryError
// with Cyclone's reason; write failures at run time are counted and never thrown. The header keeps
// Cyclone out of the files that include it.

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include <legbench/bench/telemetry/dds_topics.h>
#include <legbench/bench/telemetry/security_identity.h>
#include <legbench/bench/telemetry/telemetry_queue.h>

namespace legbench::telemetry {

struct DdsPublisherOptions {
  std::uint32_t domain_id = 0;  // --domain N
  std::string run_id;           // required, not empty
  // How long the writer thread sleeps when both rings are empty: the bound on the delay it adds.
  std::chrono::nanoseconds idle_poll_period = std::chrono::milliseconds(1);
  // --security DIR: the participant is secured as this role (dds_security.h); none: a plain one.
  std::optional<SecurityIdentity> security = std::nullopt;
};

struct DdsPublisherStats {
  std::array<std::uint64_t, kTopicCount> written{};  // by topic_index()
  std::uint64_t samples_written = 0;                 // all topics
  std::uint64_t write_errors = 0;                    // dds_write failed (e.g. timed out); sample lost
  int last_write_error = 0;                          // its dds_return_t, 0 if none
  TelemetryQueueCounts queue;                        // pushes and ring overflows
};

// One line for the log at the end of a run, e.g. "telemetry run r1: 15000 samples written
// (JointState 5000, DriveStatus 5000, Contact 5000, Event 2, RunStatus 12, AcceptanceResult 1, RunInfo 1),
// 0 ring overflows, 0 write errors".
std::string summary(const std::string& run_id, const DdsPublisherStats& stats);

class DdsPublisher {
 public:
  DdsPublisher(TelemetryQueue& queue, DdsPublisherOptions options);
  DdsPublisher(const DdsPublisher&) = delete;
  DdsPublisher& operator=(const DdsPublisher&) = delete;
  ~DdsPublisher();  // stop(), then deletes the participant

  const std::string& run_id() const { return options_.run_id; }
  std::uint32_t domain_id() const { return options_.domain_id; }

  // Starts the writer thread. (Idempotent.)
  void start();
  // Lets the writer thread write everything queued so far, then joins it. (Idempotent.)
  void stop();
  // Without a writer thread (it must not be running): drains the queue on the calling thread and
  // writes it; returns the samples taken. For tools and tests that want no thread.
  std::size_t drain_now();

  // Waits until at least `readers` readers match `topic`'s writer; false on timeout.
  bool wait_for_readers(Topic topic, std::size_t readers, std::chrono::nanoseconds timeout) const;
  // Waits until every matched reliable reader has acknowledged every sample written; false on timeout.
  bool wait_for_acks(std::chrono::nanoseconds timeout) const;

  DdsPublisherStats stats() const;

 private:
  struct Dds;  // the Cyclone entities (dds_publisher.cpp)

  void run_writer_thread();
  std::size_t drain_once();
  void write(const LoopSample& sample);
  void write(const StatusSample& sample);
  void count_write(Topic topic, int result);

  TelemetryQueue& queue_;
  DdsPublisherOptions options_;
  std::unique_ptr<Dds> dds_;
  std::uint64_t next_seq_ = 0;  // writer thread only
  std::array<std::atomic<std::uint64_t>, kTopicCount> written_{};
  std::atomic<std::uint64_t> write_errors_{0};
  std::atomic<int> last_write_error_{0};
  std::atomic<bool> stop_requested_{false};
  std::thread writer_;
};

}  // namespace legbench::telemetry
