#pragma once
// RecordingHealth: what a run could not record. Every writer of the run folder (the recorder's
// samples.csv and events.log, the bus log, the model check, the figures, the reports) reports here
// what it lost — which file, how many of what, and why — so that the verdict (`recording_complete`),
// the report and the supervisor all see it. failed() is one atomic load, for the loop: a bench that
// cannot record what it does stops the leg (supervisor.h, recording_failed).

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace legbench::bench {

struct RecordingLoss {
  std::string file;       // e.g. "samples.csv"
  std::uint64_t lost = 0;  // items not recorded (0: unknown, e.g. a figure that was never drawn)
  std::string unit;       // "rows", "lines", "frames", "file"
  std::string reason;     // the first failure, e.g. "No space left on device"
};

class RecordingHealth {
 public:
  // Any thread but the loop's (locks). A second report for the same file adds to its count.
  void report(std::string_view file, std::uint64_t lost, std::string_view unit, std::string_view reason);

  bool failed() const noexcept { return failed_.load(std::memory_order_acquire); }
  std::vector<RecordingLoss> losses() const;
  std::uint64_t items_lost() const;  // the sum of every file's count
  // "samples.csv: 6746 rows not recorded (File too large); bus.log: ..."; empty when nothing was lost.
  std::string describe() const;

 private:
  mutable std::mutex mutex_;
  std::vector<RecordingLoss> losses_;
  std::atomic<bool> failed_{false};
};

}  // namespace legbench::bench
