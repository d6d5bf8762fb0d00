#pragma once
// RunProgress: while the loop runs, the RunStatus topic twice a second, and the progress on stderr —
// one line rewritten on a terminal, a plain line every 5 s elsewhere, nothing when not wanted.

#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include <legbench/bench/run/bench_loop.h>
#include <legbench/bench/telemetry/telemetry_queue.h>

namespace legbench::engine {

class RunProgress {
 public:
  // `telemetry` may be null (no DDS). Starts its thread; the destructor stops it.
  RunProgress(const bench::BenchLoop& loop, telemetry::TelemetryQueue* telemetry, std::string bench_name,
              std::string scenario, bool print);
  ~RunProgress();
  RunProgress(const RunProgress&) = delete;
  RunProgress& operator=(const RunProgress&) = delete;

 private:
  void run();

  const bench::BenchLoop& loop_;
  telemetry::TelemetryQueue* telemetry_;
  std::string bench_;
  std::string scenario_;
  bool print_;
  bool tty_;
  bool printed_ = false;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  std::thread thread_;
};

}  // namespace legbench::engine
