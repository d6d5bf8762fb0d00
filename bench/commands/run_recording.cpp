// RunRecording: see run_recording.h.

#include <legbench/bench/commands/run_recording.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>

#include <nlohmann/json.hpp>

#include <legbench/bench/run/events_log.h>
#include <legbench/bench/run/run_recorder.h>
#include <legbench/bench/run/text_escaping.h>

namespace legbench::commands {

namespace {

namespace fs = std::filesystem;
using telemetry::kJointCount;

std::string utc_now() {
  char text[32];
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

std::ofstream open_or_throw(const fs::path& path) {
  std::ofstream file(path, std::ios::trunc);
  if (!file) throw std::runtime_error(path.string() + ": cannot create the recording's file");
  return file;
}

// Written aside and renamed: a reader (or an interruption) never sees half a file.
void replace_file(const fs::path& path, const std::string& text) {
  const fs::path aside = path.string() + ".part";
  {
    std::ofstream out(aside, std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error(aside.string() + ": cannot write the recording's file");
  }
  std::error_code ec;
  fs::rename(aside, path, ec);
  if (ec) throw std::runtime_error(path.string() + ": cannot replace the recording's file: " + ec.message());
}

// A CSV field: text with a comma, a quote or a line break is quoted (RFC 4180).
std::string csv_text(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::vector<std::string> split_header(const std::string& header) {
  std::vector<std::string> names(1);
  for (const char c : header) {
    if (c == ',') {
      names.emplace_back();
    } else {
      names.back() += c;
    }
  }
  return names;
}

}  // namespace

std::vector<SamplesColumn> samples_columns(const std::string& header) {
  // Per joint "<joint>_<suffix>"; no joint name is another's prefix followed by '_'.
  constexpr std::array<std::pair<std::string_view, SamplesField>, 8> kJointColumns{{
      {"target_rad", SamplesField::target},
      {"actual_rad", SamplesField::actual},
      {"velocity_radps", SamplesField::velocity},
      {"feedforward_Nm", SamplesField::feedforward},
      {"torque_Nm", SamplesField::torque},
      {"current_A", SamplesField::current},
      {"statusword", SamplesField::statusword},
      {"temperature_C", SamplesField::temperature},
  }};
  constexpr std::array<std::string_view, 3> kAxes{"x", "y", "z"};
  std::vector<SamplesColumn> columns;
  for (const std::string& name : split_header(header)) {
    SamplesColumn column{SamplesField::not_on_dds, 0, name};
    if (name == "cycle") column.field = SamplesField::cycle;
    if (name == "run_time_s") column.field = SamplesField::run_time;
    if (name == "phase") column.field = SamplesField::phase;
    if (name == "scenario_time_s") column.field = SamplesField::scenario_time;
    if (name == "contact_known") column.field = SamplesField::contact_known;
    if (name == "measurement_age_cycles") column.field = SamplesField::measurement_age;
    if (name == "wakeup_latency_us" || name == "compute_us") column.field = SamplesField::loop_timing;
    for (std::size_t axis = 0; axis < kAxes.size(); ++axis) {
      if (name == "heel_force_" + std::string(kAxes[axis]) + "_N") column = {SamplesField::heel_force, axis, name};
      if (name == "toe_force_" + std::string(kAxes[axis]) + "_N") column = {SamplesField::toe_force, axis, name};
      if (axis < 2 && name == "hip_" + std::string(kAxes[axis]) + "_m") column = {SamplesField::hip_position, axis, name};
    }
    for (std::size_t j = 0; j < kJointCount; ++j) {
      for (const auto& [suffix, field] : kJointColumns) {
        if (name == std::string(plant::kJointNames[j]) + "_" + std::string(suffix)) column = {field, j, name};
      }
    }
    columns.push_back(column);
  }
  return columns;
}

namespace {

constexpr const char* kRunStatusHeader =
    "phase,progress,cycle,cycles,planned_gait_cycles,wakeup_p50_us,wakeup_p99_us,wakeup_p999_us,wakeup_max_us,"
    "compute_p50_us,compute_p99_us,compute_p999_us,compute_max_us,overruns,source_time_ns,bench,scenario";

}  // namespace

RunRecording::RunRecording(fs::path dir, std::string run_id, std::uint32_t domain_id)
    : dir_(std::move(dir)), run_id_(std::move(run_id)), domain_id_(domain_id), started_utc_(utc_now()) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw std::runtime_error(dir_.string() + ": cannot create the recording's folder: " + ec.message());
  samples_ = open_or_throw(dir_ / "samples.csv");
  events_ = open_or_throw(dir_ / "events.log");
  run_status_ = open_or_throw(dir_ / "run_status.csv");
  const std::string header = bench::samples_csv_header();
  columns_ = samples_columns(header);
  samples_ << header << '\n';
  run_status_ << kRunStatusHeader << '\n';
  write_recording_json("");
}

RunRecording::~RunRecording() {
  try {
    finish("the recorder ended");
  } catch (...) {  // NOLINT(bugprone-empty-catch): a destructor must not throw; finish() was the caller's to call
  }
}

void RunRecording::add(const telemetry::Received<telemetry::RunInfoSample>& info) {
  figures_.run_info = true;
  if (info.sample.period_s > 0.0) period_from_run_info_s_ = info.sample.period_s;
  run_info_ = info.sample;
  replace_file(dir_ / "scenario.yaml", std::string(info.sample.scenario_yaml.view()));
}

void RunRecording::add(const telemetry::Received<telemetry::JointStateSample>& joint_state, Clock::time_point now) {
  ++figures_.joint_states;
  if (figures_.last_seq && joint_state.seq <= *figures_.last_seq) {
    ++figures_.seq_duplicates;
    return;
  }
  if (figures_.last_seq) figures_.seq_gaps += joint_state.seq - *figures_.last_seq - 1;
  if (!figures_.first_seq) figures_.first_seq = joint_state.seq;
  figures_.last_seq = joint_state.seq;
  if (last_arrived_run_time_ns_) {
    const std::int64_t step = joint_state.sample.run_time_ns - *last_arrived_run_time_ns_;
    if (step > 0 && (!smallest_step_ns_ || step < *smallest_step_ns_)) smallest_step_ns_ = step;
  }
  last_arrived_run_time_ns_ = joint_state.sample.run_time_ns;
  pending_rows_.push_back({joint_state, now});
}

void RunRecording::add(const telemetry::Received<telemetry::ContactSample>& contact) {
  ++figures_.contacts;
  pending_contacts_.push_back(contact);
}

void RunRecording::add(const telemetry::Received<telemetry::DriveStatusSample>&) {
  // Not part of samples.csv (the JointState carries the statusword and current of every cycle);
  // counted, so that recording.json says the topic was seen.
  ++figures_.drive_statuses;
}

void RunRecording::add(const telemetry::Received<telemetry::EventSample>& event) {
  ++figures_.events;
  const telemetry::EventSample& e = event.sample;
  events_ << bench::event_log_line(static_cast<double>(e.run_time_ns) * 1e-9, e.severity, e.source.view(), e.text.view());
}

void RunRecording::add(const telemetry::Received<telemetry::RunStatusSample>& status) {
  ++figures_.run_statuses;
  const telemetry::RunStatusSample& s = status.sample;
  char numbers[512];
  std::snprintf(numbers, sizeof numbers, ",%.17g,%u,%u,%u,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%llu,%lld,",
                s.progress, s.cycle, s.cycles, s.planned_gait_cycles, s.wakeup_latency.p50_us, s.wakeup_latency.p99_us,
                s.wakeup_latency.p999_us, s.wakeup_latency.max_us, s.compute_time.p50_us, s.compute_time.p99_us,
                s.compute_time.p999_us, s.compute_time.max_us, static_cast<unsigned long long>(s.overruns),
                static_cast<long long>(status.source_time_ns));
  run_status_ << csv_text(s.phase.view()) << numbers << csv_text(s.bench.view()) << ',' << csv_text(s.scenario.view())
              << '\n';
}

void RunRecording::add(const telemetry::Received<telemetry::AcceptanceResultSample>& result) {
  figures_.acceptance_result = true;
  passed_ = result.sample.passed;
  not_judged_ = 0;
  nlohmann::json checks = nlohmann::json::array();
  for (std::uint32_t i = 0; i < result.sample.check_count; ++i) {
    const telemetry::AcceptanceCheckSample& c = result.sample.checks[i];
    const bool judged = c.state != telemetry::CheckState::not_judged;
    not_judged_ += judged ? 0 : 1;
    // As summary.json has them (bench/report/run_report.cpp): measured null when not judged, `passed`
    // for the readers before `state`.
    checks.push_back({{"name", std::string(c.name.view())},
                      {"measured", judged ? nlohmann::json(c.measured) : nlohmann::json(nullptr)},
                      {"limit", c.limit},
                      {"unit", std::string(c.unit.view())},
                      {"state", std::string(telemetry::json_name(c.state))},
                      {"passed", c.state == telemetry::CheckState::passed}});
  }
  const nlohmann::json json = {
      {"run_id", run_id_}, {"passed", result.sample.passed}, {"not_judged", not_judged_}, {"checks", checks}};
  replace_file(dir_ / "acceptance.json", bench::json_text(json, 2) + "\n");
}

std::optional<double> RunRecording::period_s(bool everything, Clock::time_point now, const PendingRow& oldest) const {
  if (period_from_run_info_s_) return period_from_run_info_s_;
  // No RunInfo (yet): wait for it as long as for a contact, then take the smallest step between
  // consecutive JointStates, which is one period unless every cycle so far was lost.
  if (!everything && now - oldest.arrived < kMergeWait) return std::nullopt;
  if (smallest_step_ns_) return static_cast<double>(*smallest_step_ns_) * 1e-9;
  return std::nullopt;
}

void RunRecording::flush(Clock::time_point now, bool everything) {
  while (!pending_rows_.empty()) {
    const PendingRow& row = pending_rows_.front();
    const bool contact_after = !pending_contacts_.empty() &&
                               pending_contacts_.back().source_time_ns > row.joint_state.source_time_ns;
    if (!everything && !contact_after && now - row.arrived < kMergeWait) break;
    if (!period_s(everything, now, row) && !everything) break;
    while (!pending_contacts_.empty() && pending_contacts_.front().source_time_ns <= row.joint_state.source_time_ns) {
      contact_ = pending_contacts_.front().sample;
      pending_contacts_.pop_front();
    }
    write_row(row);
    pending_rows_.pop_front();
  }
  samples_.flush();
  events_.flush();
  run_status_.flush();
  write_recording_json("");
}

void RunRecording::write_row(const PendingRow& row) {
  const telemetry::JointStateSample& s = row.joint_state.sample;
  const std::optional<double> period = period_s(true, row.arrived, row);
  // Without any period (a single JointState and no RunInfo) the seq stands in for the cycle.
  const std::uint64_t cycle = period ? static_cast<std::uint64_t>(std::llround(static_cast<double>(s.run_time_ns) * 1e-9 / *period))
                                     : row.joint_state.seq;
  if (last_written_seq_ && last_written_cycle_ && cycle > *last_written_cycle_) {
    const std::uint64_t seq_step = row.joint_state.seq - *last_written_seq_;
    const std::uint64_t cycle_step = cycle - *last_written_cycle_;
    if (cycle_step > seq_step) figures_.unpublished_cycles += cycle_step - seq_step;
  }
  last_written_seq_ = row.joint_state.seq;
  last_written_cycle_ = cycle;

  // The daemon's formats (bench/run/run_recorder.cpp, RunRecorder::write_row), column by column of
  // the header: angles, torques and currents with 9 significant digits, forces with 6, times with 6
  // decimals, the loop's timing with 3.
  const telemetry::ContactSample contact = contact_.value_or(telemetry::ContactSample{});
  std::string line;
  char cell[64];
  for (const SamplesColumn& column : columns_) {
    const telemetry::JointValues& joint = s.joints[column.index];
    switch (column.field) {
      case SamplesField::cycle:
        std::snprintf(cell, sizeof cell, "%llu", static_cast<unsigned long long>(cycle));
        break;
      case SamplesField::run_time: std::snprintf(cell, sizeof cell, "%.6f", static_cast<double>(s.run_time_ns) * 1e-9); break;
      case SamplesField::phase: std::snprintf(cell, sizeof cell, "%s", s.phase.c_str()); break;
      case SamplesField::measurement_age:
        std::snprintf(cell, sizeof cell, "%u", static_cast<unsigned>(s.measurement_age_cycles));
        break;
      case SamplesField::scenario_time:
        std::snprintf(cell, sizeof cell, "%.6f", static_cast<double>(s.scenario_time_ns) * 1e-9);
        break;
      case SamplesField::target: std::snprintf(cell, sizeof cell, "%.9g", joint.target_position_rad); break;
      case SamplesField::actual: std::snprintf(cell, sizeof cell, "%.9g", joint.actual_position_rad); break;
      case SamplesField::velocity: std::snprintf(cell, sizeof cell, "%.9g", joint.actual_velocity_radps); break;
      case SamplesField::feedforward: std::snprintf(cell, sizeof cell, "%.9g", joint.commanded_torque_Nm); break;
      case SamplesField::torque: std::snprintf(cell, sizeof cell, "%.9g", joint.actual_torque_Nm); break;
      case SamplesField::current: std::snprintf(cell, sizeof cell, "%.9g", joint.current_A); break;
      case SamplesField::statusword: std::snprintf(cell, sizeof cell, "%u", static_cast<unsigned>(joint.statusword)); break;
      case SamplesField::temperature: std::snprintf(cell, sizeof cell, "%.9g", joint.temperature_C); break;
      case SamplesField::contact_known: std::snprintf(cell, sizeof cell, "%d", contact_ ? 1 : 0); break;
      case SamplesField::heel_force: std::snprintf(cell, sizeof cell, "%.6g", contact.heel_force_N[column.index]); break;
      case SamplesField::toe_force: std::snprintf(cell, sizeof cell, "%.6g", contact.toe_force_N[column.index]); break;
      case SamplesField::hip_position:
        std::snprintf(cell, sizeof cell, "%.9g",
                      contact_ && contact.hip_measured ? contact.hip_position_m[column.index]
                                                       : std::numeric_limits<double>::quiet_NaN());
        break;
      case SamplesField::loop_timing: std::snprintf(cell, sizeof cell, "%.3f", 0.0); break;
      case SamplesField::not_on_dds: std::snprintf(cell, sizeof cell, "0"); break;
    }
    if (!line.empty()) line += ',';
    line += cell;
  }
  line += '\n';
  samples_ << line;
  ++figures_.rows_written;
}

void RunRecording::write_recording_json(const std::string& ended_by) const {
  const RecordingFigures& f = figures_;
  nlohmann::json json = {
      {"run_id", run_id_},
      {"domain", domain_id_},
      {"started_utc", started_utc_},
      {"updated_utc", utc_now()},
      {"complete", !ended_by.empty() && f.acceptance_result},
      {"ended_by", ended_by.empty() ? nlohmann::json(nullptr) : nlohmann::json(ended_by)},
      {"first_seq", f.first_seq ? nlohmann::json(*f.first_seq) : nlohmann::json(nullptr)},
      {"last_seq", f.last_seq ? nlohmann::json(*f.last_seq) : nlohmann::json(nullptr)},
      {"joint_states_received", f.joint_states},
      {"rows_written", f.rows_written},
      {"seq_gaps", f.seq_gaps},
      {"seq_duplicates", f.seq_duplicates},
      {"unpublished_cycles", f.unpublished_cycles},
      {"telemetry_lost", f.telemetry_lost()},
      {"contacts_received", f.contacts},
      {"drive_statuses_received", f.drive_statuses},
      {"events_received", f.events},
      {"run_statuses_received", f.run_statuses},
      {"run_info_received", f.run_info},
      {"acceptance_result_received", f.acceptance_result},
      {"recorder_version", LEGBENCH_VERSION},
  };
  nlohmann::json not_on_dds = nlohmann::json::array();
  for (const SamplesColumn& column : columns_) {
    if (column.field == SamplesField::loop_timing || column.field == SamplesField::not_on_dds) not_on_dds.push_back(column.name);
  }
  json["columns_not_on_dds"] = not_on_dds;
  if (run_info_) {
    const telemetry::RunInfoSample& i = *run_info_;
    json["run_info"] = {{"bench", std::string(i.bench.view())},
                        {"scenario", std::string(i.scenario.view())},
                        {"scenario_yaml_bytes", i.scenario_yaml.view().size()},
                        {"scenario_yaml_truncated", i.scenario_yaml_truncated},
                        {"lockstep", i.lockstep},
                        {"period_s", i.period_s},
                        {"legbench_version", std::string(i.legbench_version.view())}};
  } else {
    json["run_info"] = nullptr;
  }
  replace_file(dir_ / "recording.json", bench::json_text(json, 2) + "\n");
}

void RunRecording::finish(const std::string& ended_by) {
  if (finished_) return;
  finished_ = true;
  flush(Clock::now(), true);
  samples_.close();
  events_.close();
  run_status_.close();
  write_recording_json(ended_by);
}

}  // namespace legbench::commands
