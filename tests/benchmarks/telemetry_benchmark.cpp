// Telemetry costs: what the loop pays per sample (TelemetryQueue::try_push, lock-free), and how many
// JointState samples per second the DDS side writes — with no reader, and end to end into a
// DdsRecorder in the same process (Cyclone's local delivery: serialisation, reader history, take
// and conversion back; no UDP). At 500 Hz the bench needs 500 JointStates/s (1500 samples/s with
// DriveStatus and Contact).

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <string>

#include <legbench/bench/telemetry/dds_publisher.h>
#include <legbench/bench/telemetry/dds_recorder.h>
#include <legbench/bench/telemetry/telemetry_queue.h>

namespace {

using namespace legbench::telemetry;
using namespace std::chrono_literals;

JointStateSample sample(std::int64_t i) {
  JointStateSample s;
  s.run_time_ns = i * 2'000'000;
  for (std::size_t j = 0; j < kJointCount; ++j) s.joints[j].actual_position_rad = 1e-3 * static_cast<double>(i);
  return s;
}

std::uint32_t benchmark_domain() { return 201 + static_cast<std::uint32_t>(::getpid()) % 30; }

// The loop's side: one try_push of a JointState into a ring with room (drained, untimed, when full).
void BM_TelemetryQueueTryPush(benchmark::State& state) {
  TelemetryQueue queue({.loop_capacity = 4096, .status_capacity = 2});
  const LoopSample s = sample(1);
  LoopSample out;
  std::size_t pushed = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(queue.try_push(s));
    if (++pushed == queue.loop_capacity()) {
      state.PauseTiming();
      while (queue.try_pop(out)) {
      }
      pushed = 0;
      state.ResumeTiming();
    }
  }
  state.counters["overflows"] = static_cast<double>(queue.counts().loop_overflows);
}
BENCHMARK(BM_TelemetryQueueTryPush);

// The writer side without a reader: pop, convert, dds_write (serialise; nobody to send to).
void BM_JointStateWriteNoReader(benchmark::State& state) {
  constexpr std::int64_t kBatch = 4000;
  TelemetryQueue queue({.loop_capacity = 4096, .status_capacity = 2});
  DdsPublisher publisher(queue, {.domain_id = benchmark_domain(), .run_id = "bench-noreader-" + std::to_string(::getpid())});
  std::int64_t i = 0;
  for (auto _ : state) {
    state.PauseTiming();
    for (std::int64_t k = 0; k < kBatch; ++k) queue.try_push(sample(i++));
    state.ResumeTiming();
    benchmark::DoNotOptimize(publisher.drain_now());
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
  state.counters["write_errors"] = static_cast<double>(publisher.stats().write_errors);
}
BENCHMARK(BM_JointStateWriteNoReader)->Unit(benchmark::kMillisecond);

// End to end: the loop pushes 4000 JointStates at full speed, the writer thread writes them, a
// recorder in this process takes them all (reliable, keep-all).
void BM_JointStateEndToEnd(benchmark::State& state) {
  constexpr std::size_t kBatch = 4000;
  const std::uint32_t domain = benchmark_domain();
  const std::string run = "bench-e2e-" + std::to_string(::getpid());
  DdsRecorder recorder({.domain_id = domain, .run_id = run});
  TelemetryQueue queue({.loop_capacity = 8192, .status_capacity = 2});
  DdsPublisher publisher(queue, {.domain_id = domain, .run_id = run, .idle_poll_period = 100us});
  if (!publisher.wait_for_readers(Topic::joint_state, 1, 10s)) {
    state.SkipWithError("the recorder did not match");
    return;
  }
  publisher.start();
  std::int64_t i = 0;
  bool complete = true;
  for (auto _ : state) {
    recorder.clear();
    for (std::size_t k = 0; k < kBatch; ++k) queue.try_push(sample(i++));
    complete = complete && recorder.wait_until([&](const DdsRecorder& r) { return r.joint_states().size() >= kBatch; }, 30s);
  }
  publisher.stop();
  const DdsPublisherStats stats = publisher.stats();
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kBatch));
  state.counters["overflows"] = static_cast<double>(stats.queue.loop_overflows);
  state.counters["write_errors"] = static_cast<double>(stats.write_errors);
  state.counters["complete"] = complete ? 1 : 0;
}
BENCHMARK(BM_JointStateEndToEnd)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
