#include <legbench/bench/run/run_recorder.h>

#include <chrono>
#include <cstdio>
#include <stdexcept>

namespace legbench::bench {

namespace {

constexpr auto kWriterPoll = std::chrono::milliseconds(20);  // the writer's idle wake-up
constexpr std::size_t kEventRingCapacity = 1024;

std::string_view severity_name(telemetry::Severity severity) {
  switch (severity) {
    case telemetry::Severity::info: return "info";
    case telemetry::Severity::warning: return "warning";
    case telemetry::Severity::fault: return "fault";
  }
  return "info";
}

}  // namespace

std::string samples_csv_header() {
  std::string header = "cycle,run_time_s,phase,scenario_time_s";
  for (const char* column :
       {"target_rad", "actual_rad", "velocity_radps", "feedforward_Nm", "torque_Nm", "current_A", "statusword",
        "temperature_C"}) {
    for (const char* joint : plant::kJointNames) header += std::string(",") + joint + "_" + column;
  }
  header += ",contact_known,heel_force_x_N,heel_force_y_N,heel_force_z_N,toe_force_x_N,toe_force_y_N,toe_force_z_N";
  header += ",hip_x_m,hip_y_m";
  header += ",wakeup_latency_us,compute_us,measurement_age_cycles";
  return header;
}

RunRecorder::RunRecorder(const std::filesystem::path& dir, std::size_t capacity, std::size_t flush_rows,
                         EventCallback on_event, RecordingHealth* health)
    : health_(health != nullptr ? health : &own_health_),
      samples_path_(dir / "samples.csv"),
      events_path_(dir / "events.log"),
      samples_(samples_path_),
      events_(events_path_),
      ring_(capacity),
      event_ring_(kEventRingCapacity),
      on_event_(std::move(on_event)),
      flush_rows_(flush_rows == 0 ? 1 : flush_rows) {
  batch_.reserve(flush_rows_ * 512);
  // A header that cannot be written: no row can be either. Reported, so that the loop stops the run
  // before anything moves.
  if (!samples_.append(samples_csv_header() + "\n")) health_->report("samples.csv", 0, "rows", samples_.error_text());
  writer_ = std::thread([this] { writer_main(); });
}

RunRecorder::~RunRecorder() { finish(); }

bool RunRecorder::record(const CycleRecord& row) noexcept { return ring_.try_push(row); }

bool RunRecorder::record_event(const telemetry::EventSample& event) noexcept { return event_ring_.try_push(event); }

void RunRecorder::write_event(const telemetry::EventSample& e) {
  event(static_cast<double>(e.run_time_ns) * 1e-9, severity_name(e.severity), e.source.view(), e.text.view());
  if (on_event_) on_event_(e);
}

void RunRecorder::event(double run_time_s, std::string_view severity, std::string_view source, std::string_view text) {
  const std::lock_guard lock(events_mutex_);
  if (!events_open_) return;
  char time[32];
  std::snprintf(time, sizeof time, "%.6f", run_time_s);
  std::string line(time);
  line.append(" ").append(severity).append(" ").append(source).append(": ").append(text).append("\n");
  if (events_.append(line)) return;
  if (events_lost_++ == 0) health_->report("events.log", 1, "lines", events_.error_text());
}

void RunRecorder::write_row(const CycleRecord& r) {
  char buffer[1024];
  int n = std::snprintf(buffer, sizeof buffer, "%llu,%.6f,%s,%.6f", static_cast<unsigned long long>(r.cycle),
                        r.run_time_s, std::string(to_string(r.phase)).c_str(), r.scenario_time_s);
  const auto columns = [&](const std::array<double, plant::kJointCount>& values) {
    for (double v : values) n += std::snprintf(buffer + n, sizeof buffer - n, ",%.9g", v);
  };
  columns(r.target_rad);
  columns(r.actual_rad);
  columns(r.velocity_radps);
  columns(r.feedforward_Nm);
  columns(r.torque_Nm);
  columns(r.current_A);
  for (std::uint16_t s : r.statusword) n += std::snprintf(buffer + n, sizeof buffer - n, ",%u", static_cast<unsigned>(s));
  for (double t : r.temperature_C) n += std::snprintf(buffer + n, sizeof buffer - n, ",%.9g", t);
  n += std::snprintf(buffer + n, sizeof buffer - n, ",%d", r.contact_known ? 1 : 0);
  for (const auto* force : {&r.heel_force_N, &r.toe_force_N}) {
    for (double f : *force) n += std::snprintf(buffer + n, sizeof buffer - n, ",%.6g", f);
  }
  for (double p : r.hip_position_m) n += std::snprintf(buffer + n, sizeof buffer - n, ",%.9g", p);
  std::snprintf(buffer + n, sizeof buffer - n, ",%.3f,%.3f,%d\n", r.wakeup_latency_us, r.compute_us,
                r.measurement_age_cycles);
  if (samples_.failed()) {
    ++rows_lost_after_failure_;
    return;
  }
  batch_ += buffer;
  ++batch_rows_;
}

void RunRecorder::flush_rows() {
  if (batch_rows_ == 0) return;
  if (samples_.append(batch_)) {
    written_.fetch_add(batch_rows_, std::memory_order_release);
  } else {
    health_->report("samples.csv", batch_rows_, "rows", samples_.error_text());
  }
  batch_.clear();
  batch_rows_ = 0;
}

bool RunRecorder::drain() {
  bool any = false;
  CycleRecord row;
  while (ring_.try_pop(row)) {
    write_row(row);
    any = true;
    if (batch_rows_ >= flush_rows_) flush_rows();
  }
  telemetry::EventSample e;
  while (event_ring_.try_pop(e)) {
    write_event(e);
    any = true;
  }
  return any;
}

void RunRecorder::writer_main() {
  for (;;) {
    const bool any = drain();
    if (stop_.load(std::memory_order_acquire)) {
      drain();  // what came in after the last look
      flush_rows();
      return;
    }
    if (!any) {
      std::unique_lock lock(wake_mutex_);
      wake_.wait_for(lock, kWriterPoll);
    }
  }
}

void RunRecorder::finish() {
  if (finished_) return;
  finished_ = true;
  stop_.store(true, std::memory_order_release);
  wake_.notify_all();
  if (writer_.joinable()) writer_.join();
  const bool samples_failed_before = samples_.failed();
  if (!samples_.finish() && !samples_failed_before) health_->report("samples.csv", 0, "rows", samples_.error_text());
  if (rows_lost_after_failure_ > 0) health_->report("samples.csv", rows_lost_after_failure_, "rows", "");
  const std::lock_guard lock(events_mutex_);
  events_open_ = false;
  const bool events_failed_before = events_.failed();
  if (!events_.finish() && !events_failed_before) health_->report("events.log", 0, "lines", events_.error_text());
  if (events_lost_ > 1) health_->report("events.log", events_lost_ - 1, "lines", "");
}

}  // namespace legbench::bench
