// DDS latency of one JointState in the same process: from the moment the DDS side is handed a
// sample (DdsPublisher::drain_now(): pop from the ring, convert to legbench::msg::JointState,
// dds_write, as the daemon's writer thread does) until a reader has taken it (a waitset on a read
// condition, dds_take with Cyclone's loaned buffers). One sample in flight at a time, so each
// iteration is one latency; the loop's own histogram (bench/timing/latency_histogram.h) gives p50 and
// p99 as counters. Local delivery only: no UDP, no wire — the floor under what a dashboard on this
// machine sees, not a network figure. The writer thread's own poll period (1 ms by default, see
// DdsPublisherOptions) comes on top of it in the daemon.

#include <benchmark/benchmark.h>
#include <dds/dds.h>
#include <unistd.h>

#include <chrono>
#include <memory>
#include <string>

#include <legbench/bench/timing/latency_histogram.h>
#include <legbench/bench/telemetry/cyclone_config.h>
#include <legbench/bench/telemetry/dds_entities.h>
#include <legbench/bench/telemetry/dds_publisher.h>
#include <legbench/bench/telemetry/telemetry_queue.h>

namespace {

using namespace legbench::telemetry;
using namespace std::chrono_literals;
using QosPtr = std::unique_ptr<dds_qos_t, decltype(&dds_delete_qos)>;

constexpr double kNanosecondsPerMicrosecond = 1000.0;
constexpr dds_duration_t kTakeTimeout = DDS_SECS(1);

// Its own domain per process, so that concurrent benchmark runs on one machine do not meet.
std::uint32_t benchmark_domain() { return 201 + static_cast<std::uint32_t>(::getpid()) % 30; }

JointStateSample sample(std::int64_t i) {
  JointStateSample s;
  s.run_time_ns = i * 2'000'000;
  for (std::size_t j = 0; j < kJointCount; ++j) s.joints[j].actual_position_rad = 1e-3 * static_cast<double>(i);
  return s;
}

// A JointState reader on a participant of its own, with the recorder's QoS (dds_topics.h: reliable,
// keep-all, volatile), woken by a waitset when a sample is there.
class JointStateReader {
 public:
  explicit JointStateReader(std::uint32_t domain)
      : participant_(check_entity(dds_create_participant(domain, nullptr, nullptr), "dds_create_participant")) {
    const dds_entity_t topic = create_topic(participant_.get(), Topic::joint_state);
    const QosPtr qos(make_recorder_reader_qos(Topic::joint_state), &dds_delete_qos);
    reader_ = check_entity(dds_create_reader(participant_.get(), topic, qos.get(), nullptr), "dds_create_reader");
    waitset_ = check_entity(dds_create_waitset(participant_.get()), "dds_create_waitset");
    const dds_entity_t condition = check_entity(dds_create_readcondition(reader_, DDS_ANY_STATE), "dds_create_readcondition");
    check_entity(dds_waitset_attach(waitset_, condition, reader_), "dds_waitset_attach");
  }

  // Takes one JointState, waiting for it at most `timeout`; false when none came. Take first, wait
  // only when there was nothing: Cyclone may have delivered it inside dds_write already.
  bool take_one(dds_duration_t timeout) {
    for (;;) {
      void* samples[1] = {nullptr};  // nullptr: Cyclone lends its buffer, nothing is copied
      dds_sample_info_t infos[1];
      const dds_return_t taken = dds_take(reader_, samples, infos, 1, 1);
      if (taken > 0) {
        const bool valid = infos[0].valid_data;  // not a dispose or unregister notification
        dds_return_loan(reader_, samples, taken);
        if (valid) return true;
        continue;
      }
      if (dds_waitset_wait(waitset_, nullptr, 0, timeout) <= 0) return false;
    }
  }

 private:
  DdsEntity participant_;     // deletes the reader and the waitset with it
  dds_entity_t reader_ = 0;
  dds_entity_t waitset_ = 0;
};

void BM_JointStateWriteToTakeLatency(benchmark::State& state) {
  ensure_cyclone_config();  // this machine's loopback has no multicast
  const std::uint32_t domain = benchmark_domain();
  JointStateReader reader(domain);
  TelemetryQueue queue({.loop_capacity = 16, .status_capacity = 2});
  DdsPublisher publisher(queue, {.domain_id = domain, .run_id = "bench-latency-" + std::to_string(::getpid())});
  if (!publisher.wait_for_readers(Topic::joint_state, 1, 10s)) {
    state.SkipWithError("the reader did not match the JointState writer");
    return;
  }
  const auto latency = std::make_unique<legbench::timing::LatencySnapshot>();  // 28 KiB of buckets
  std::int64_t i = 0;
  std::int64_t lost = 0;
  for (auto _ : state) {
    queue.try_push(sample(i++));
    const auto handed_over = std::chrono::steady_clock::now();
    publisher.drain_now();
    const bool taken = reader.take_one(kTakeTimeout);
    const auto arrived = std::chrono::steady_clock::now();
    if (taken) {
      latency->record(std::chrono::duration_cast<std::chrono::nanoseconds>(arrived - handed_over).count());
    } else {
      ++lost;
    }
  }
  const auto us = [&](double percentile) {
    return static_cast<double>(latency->percentile_ns(percentile)) / kNanosecondsPerMicrosecond;
  };
  state.counters["p50_us"] = us(50.0);
  state.counters["p99_us"] = us(99.0);
  state.counters["max_us"] = static_cast<double>(latency->max_ns()) / kNanosecondsPerMicrosecond;
  state.counters["lost"] = static_cast<double>(lost);
  state.counters["write_errors"] = static_cast<double>(publisher.stats().write_errors);
}
BENCHMARK(BM_JointStateWriteToTakeLatency)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace
