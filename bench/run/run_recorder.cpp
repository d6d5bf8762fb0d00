#include "bench/run/run_recorder.h"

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

std::ofstream open_or_throw(const std::filesystem::path& path) {
  std::ofstream file(path, std::ios::trunc);
  if (!file) throw std::runtime_error(path.string() + ": cannot create the run's recording");
  return file;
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
                         EventCallback on_event)
    : samples_path_(dir / "samples.csv"),
      events_path_(dir / "events.log"),
      samples_(open_or_throw(samples_path_)),
      events_(open_or_throw(events_path_)),
      ring_(capacity),
      event_ring_(kEventRingCapacity),
      on_event_(std::move(on_event)),
      flush_rows_(flush_rows == 0 ? 1 : flush_rows) {
  samples_ << samples_csv_header() << '\n';
  samples_.flush();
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
  if (!events_.is_open()) return;
  char time[32];
  std::snprintf(time, sizeof time, "%.6f", run_time_s);
  events_ << time << ' ' << severity << ' ' << source << ": " << text << '\n';
  events_.flush();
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
  samples_ << buffer;
}

bool RunRecorder::drain() {
  bool any = false;
  CycleRecord row;
  while (ring_.try_pop(row)) {
    write_row(row);
    written_.fetch_add(1, std::memory_order_release);
    any = true;
    if (++since_flush_ >= flush_rows_) {
      samples_.flush();
      since_flush_ = 0;
    }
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
      samples_.flush();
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
  samples_.close();
  const std::lock_guard lock(events_mutex_);
  events_.close();
}

}  // namespace legbench::bench
