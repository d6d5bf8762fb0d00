#pragma once
// RunRecorder: the run's own recording in its folder, written while the run goes on, so that nothing
// recorded is lost when a run ends badly (a safe stop, a crash of the writer's caller, SIGTERM):
//   samples.csv   one row per loop cycle (header below), flushed every flush_rows rows and at the end
//   events.log    one line per event, "run_time_s severity source: text", flushed at once
// The loop hands rows and events over through lock-free rings (bench/telemetry/spsc_ring.h):
// record() and record_event() never block, never allocate; a full ring drops the row and counts it
// (lost(): an acceptance check). A writer thread of its own drains the rings, writes the files and
// hands each event to on_event (for the log: spdlog is not for the loop). event() is for slow threads.
// Writes go through AppendFile (append_file.h): a write that fails (a full disk, a size limit) is
// reported to the run's RecordingHealth with what it lost, the file keeps its whole lines only and
// takes no more rows; the rows that follow are counted as lost, not written after a gap.

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <mutex>
#include <string>
#include <thread>

#include <legbench/bench/run/append_file.h>
#include <legbench/bench/run/recording_health.h>
#include <legbench/bench/run/run_phase.h>
#include <legbench/bench/telemetry/spsc_ring.h>
#include <legbench/bench/telemetry/telemetry_sample.h>
#include <legbench/plant/leg_parameters.h>

namespace legbench::bench {

struct CycleRecord {
  std::uint64_t cycle = 0;
  double run_time_s = 0.0;
  RunPhase phase = RunPhase::connect;
  double scenario_time_s = 0.0;
  std::array<double, plant::kJointCount> target_rad{};
  std::array<double, plant::kJointCount> actual_rad{};
  std::array<double, plant::kJointCount> velocity_radps{};  // actual (606Ch)
  std::array<double, plant::kJointCount> feedforward_Nm{};  // commanded (joint side)
  std::array<double, plant::kJointCount> torque_Nm{};       // actual (6077h)
  std::array<double, plant::kJointCount> current_A{};
  std::array<std::uint16_t, plant::kJointCount> statusword{};
  // The drive's winding temperature (3201h:02) as last read, degC; NaN before the first reading.
  std::array<double, plant::kJointCount> temperature_C{};
  // Ground forces on the sole (world frame: x anterior, y up, z lateral) when the plant is known
  // (emulated runs, or a force plate), else 0; contact_known says which.
  std::array<double, 3> heel_force_N{};
  std::array<double, 3> toe_force_N{};
  // The hip robot's measured hip centre (world x, y); NaN when none is reported.
  std::array<double, 2> hip_position_m{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  bool contact_known = false;
  double wakeup_latency_us = 0.0;
  double compute_us = 0.0;
  // SYNCs since the oldest of the drives' TPDO1s in this row was sent for: 0 when every drive answered
  // the latest SYNC in time; more when a TPDO came late (its values are of an earlier SYNC).
  int measurement_age_cycles = 0;
};

// The header of samples.csv (units in the names; angles in rad as everywhere inside).
std::string samples_csv_header();

class RunRecorder {
 public:
  // Creates (truncates) dir/samples.csv and dir/events.log and starts the writer; std::runtime_error
  // naming the file if one cannot be opened.
  // on_event runs on the writer thread for every event (from the loop or event()). Write failures go to
  // `health` (none: one of the recorder's own, health()).
  using EventCallback = std::function<void(const telemetry::EventSample&)>;
  explicit RunRecorder(const std::filesystem::path& dir, std::size_t capacity = 16384, std::size_t flush_rows = 500,
                       EventCallback on_event = {}, RecordingHealth* health = nullptr);
  ~RunRecorder();  // finish()
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  // The loop thread only.
  bool record(const CycleRecord& row) noexcept;
  bool record_event(const telemetry::EventSample& event) noexcept;
  // Any other thread.
  void event(double run_time_s, std::string_view severity, std::string_view source, std::string_view text);
  // Drains the ring, flushes and closes both files, stops the writer. Idempotent.
  void finish();

  // Rows on disk in samples.csv (a row handed over is on disk once its batch is written).
  std::uint64_t rows_written() const { return written_.load(std::memory_order_acquire); }
  // Any file of the run's recording failed to take a write (this recorder's, or another writer sharing
  // the health, such as the bus log): one atomic load, for the loop.
  bool recording_failed() const noexcept { return health_->failed(); }
  const RecordingHealth& health() const { return *health_; }
  std::uint64_t lost() const { return ring_.overflow_count() + event_ring_.overflow_count(); }
  const std::filesystem::path& samples_path() const { return samples_path_; }
  const std::filesystem::path& events_path() const { return events_path_; }

 private:
  void writer_main();
  void write_row(const CycleRecord& row);
  void flush_rows();
  void write_event(const telemetry::EventSample& event);
  bool drain();  // true when anything was written

  RecordingHealth own_health_;
  RecordingHealth* health_;
  std::filesystem::path samples_path_;
  std::filesystem::path events_path_;
  AppendFile samples_;
  AppendFile events_;
  std::string batch_;              // rows formatted, not yet written
  std::size_t batch_rows_ = 0;
  std::uint64_t rows_lost_after_failure_ = 0;  // reported at finish()
  std::uint64_t events_lost_ = 0;             // reported at finish()
  bool events_open_ = true;
  std::mutex events_mutex_;
  telemetry::SpscRing<CycleRecord> ring_;
  telemetry::SpscRing<telemetry::EventSample> event_ring_;
  EventCallback on_event_;
  std::size_t flush_rows_;
  std::atomic<std::uint64_t> written_{0};
  std::atomic<bool> stop_{false};
  std::mutex wake_mutex_;
  std::condition_variable wake_;
  std::thread writer_;
  bool finished_ = false;
};

}  // namespace legbench::bench
