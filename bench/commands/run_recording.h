#pragma once
// RunRecording: one run's folder of a DDS recording (`legbench record`), written as the samples arrive,
// so that `legbench check` can judge the run again without the daemon:
//   samples.csv     the daemon's own samples.csv format (bench::samples_csv_header()), one row per
//                   JointState, merged with the run's contact forces (see below); wake-up latency and
//                   compute time are not on DDS and read 0 (SamplesColumn)
//   events.log      the Event topic, in the daemon's line format (bench/run/events_log.h)
//   run_status.csv  every RunStatus
//   acceptance.json the daemon's AcceptanceResult as it came: passed, the checks not judged, and each
//                   check with its state (passed, failed, not_judged)
//   scenario.yaml   the scenario file's text, from RunInfo
//   recording.json  what the recording holds and what it lost: the seq range, the JointStates that
//                   never came (seq gaps) and the cycles the daemon never published (its ring dropped
//                   them: the cycle numbers jump while the seq does not)
// Everything is flushed at every flush() (the recorder calls it at least ten times a second), the JSON
// files are replaced whole (written aside, then renamed), so an interrupted recording keeps what it has.
//
// The contact forces of a row: the daemon records in each row the latest contact sample it had taken
// from the emulator when it published that cycle's JointState, and publishes every contact sample it
// takes, just before the JointState, from the same writer thread. So the row of JointState k gets the
// latest Contact written before it, by the writers' source timestamps (one writer thread: they order
// samples across topics); contact_known = 0 until the first. A row is written once a Contact written
// after its JointState has come (then none older can still come: each topic arrives in order), or once
// it has waited kMergeWait for one (runs without an emulated plant have no contact at all), or at the end.

#include <chrono>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <legbench/bench/telemetry/dds_recorder.h>

namespace legbench::commands {

// Where each column of samples.csv comes from in a recording. The daemon's header decides the columns
// (bench::samples_csv_header()); the loop's own timing (wake-up latency, compute time) is not on DDS and
// reads 0.000, and so does, as 0, any other column the JointState does not carry (recording.json lists
// them), so that the file stays readable as the daemon's format grows.
enum class SamplesField : std::uint8_t {
  cycle, run_time, phase, scenario_time, target, actual, velocity, feedforward, torque, current, statusword,
  temperature, contact_known, heel_force, toe_force, hip_position, loop_timing, measurement_age, not_on_dds
};

struct SamplesColumn {
  SamplesField field = SamplesField::not_on_dds;
  std::size_t index = 0;  // the joint, or the force's or the hip position's axis
  std::string name;
};

std::vector<SamplesColumn> samples_columns(const std::string& header);

struct RecordingFigures {
  std::uint64_t joint_states = 0;       // received
  std::uint64_t rows_written = 0;
  std::optional<std::uint64_t> first_seq;
  std::optional<std::uint64_t> last_seq;
  std::uint64_t seq_gaps = 0;           // JointStates missing between the first and the last received
  std::uint64_t seq_duplicates = 0;     // a seq not above the last one (not written again)
  std::uint64_t unpublished_cycles = 0; // cycles without a JointState although the seq is unbroken
  std::uint64_t contacts = 0;
  std::uint64_t drive_statuses = 0;
  std::uint64_t events = 0;
  std::uint64_t run_statuses = 0;
  bool run_info = false;
  bool acceptance_result = false;
  // Telemetry lost as the subscriber sees it: what came before the first seq (a late start), the seq
  // gaps, and the cycles the daemon did not publish.
  std::uint64_t telemetry_lost() const {
    return first_seq.value_or(0) + seq_gaps + unpublished_cycles;
  }
};

class RunRecording {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::chrono::milliseconds kMergeWait{1000};

  // Creates dir (and its parents) and the files that grow; std::runtime_error naming what failed.
  RunRecording(std::filesystem::path dir, std::string run_id, std::uint32_t domain_id);
  RunRecording(const RunRecording&) = delete;
  RunRecording& operator=(const RunRecording&) = delete;
  ~RunRecording();  // finish("destroyed")

  void add(const telemetry::Received<telemetry::RunInfoSample>& info);
  void add(const telemetry::Received<telemetry::JointStateSample>& joint_state, Clock::time_point now);
  void add(const telemetry::Received<telemetry::ContactSample>& contact);
  void add(const telemetry::Received<telemetry::DriveStatusSample>& drive_status);
  void add(const telemetry::Received<telemetry::EventSample>& event);
  void add(const telemetry::Received<telemetry::RunStatusSample>& status);
  void add(const telemetry::Received<telemetry::AcceptanceResultSample>& result);

  // Writes the rows that are ready (all of them when `everything`), flushes every file, rewrites
  // recording.json.
  void flush(Clock::time_point now, bool everything = false);
  // flush(everything) and a last recording.json that says why the recording ended. Idempotent.
  void finish(const std::string& ended_by);

  const std::string& run_id() const { return run_id_; }
  const std::filesystem::path& dir() const { return dir_; }
  const RecordingFigures& figures() const { return figures_; }
  bool has_acceptance_result() const { return figures_.acceptance_result; }
  std::optional<bool> passed() const { return passed_; }
  std::size_t not_judged() const { return not_judged_; }  // of the verdict's checks

 private:
  struct PendingRow {
    telemetry::Received<telemetry::JointStateSample> joint_state;
    Clock::time_point arrived;
  };

  void write_row(const PendingRow& row);
  std::optional<double> period_s(bool everything, Clock::time_point now, const PendingRow& oldest) const;
  void write_recording_json(const std::string& ended_by) const;

  std::filesystem::path dir_;
  std::string run_id_;
  std::uint32_t domain_id_;
  std::string started_utc_;
  std::ofstream samples_;
  std::ofstream events_;
  std::ofstream run_status_;
  std::vector<SamplesColumn> columns_;
  std::deque<PendingRow> pending_rows_;
  std::deque<telemetry::Received<telemetry::ContactSample>> pending_contacts_;
  std::optional<telemetry::ContactSample> contact_;  // the latest applied to a row
  std::optional<double> period_from_run_info_s_;
  std::optional<std::int64_t> smallest_step_ns_;     // between consecutive JointStates: the period without RunInfo
  std::optional<std::int64_t> last_arrived_run_time_ns_;
  std::optional<std::uint64_t> last_written_seq_;
  std::optional<std::uint64_t> last_written_cycle_;
  std::optional<bool> passed_;
  std::size_t not_judged_ = 0;
  std::optional<telemetry::RunInfoSample> run_info_;  // all but the scenario's text goes into recording.json
  RecordingFigures figures_;
  bool finished_ = false;
};

}  // namespace legbench::commands
