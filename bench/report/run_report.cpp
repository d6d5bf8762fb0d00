#include <legbench/bench/report/run_report.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <Eigen/Core>
#include <fmt/format.h>
#include <dds/version.h>
#include <nlohmann/json.hpp>

#include <legbench/bench/run/text_escaping.h>
#include <legbench/bench/report/verdict_text.h>

namespace legbench::bench {

namespace {

// The model check's rows left out for timing, in one line: how many, and where (the first stretches).
std::string timing_exclusion_text(const RunSummary& s) {
  constexpr std::size_t kListed = 10;
  std::string text = "model check: " + std::to_string(s.model_check_timing_excluded_rows) +
                     " gait rows left out for timing (a late TPDO or a late cycle in their window), from";
  const std::vector<double>& from = s.model_check_timing_excluded_from_s;
  for (std::size_t i = 0; i < std::min(from.size(), kListed); ++i) text += (i == 0 ? " " : ", ") + fmt::format("{:.3f} s", from[i]);
  if (from.size() > kListed) text += fmt::format(" and {} more", from.size() - kListed);
  return text;
}

nlohmann::json latency_json(const LatencyFigures& f) {
  return {{"p50_us", f.p50_us}, {"p99_us", f.p99_us}, {"p999_us", f.p999_us}, {"max_us", f.max_us}};
}

// A check's measured value as the text and markdown tables show it: nothing for a check not judged
// (its 0 is no measurement).
std::string measured_text(const AcceptanceCheck& c, const char* format, const char* nothing) {
  if (!c.judged()) return nothing;
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, c.measured);
  return buffer;
}

std::string fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

nlohmann::json bench_json(const config::BenchConfig& b) {
  nlohmann::json drives = nlohmann::json::array();
  for (const plant::DriveParameters& d : b.drives) {
    drives.push_back({{"motor", d.motor.name}, {"ratio", plant::total_ratio(d)}, {"efficiency", plant::total_efficiency(d)}});
  }
  return {{"source", b.source},
          {"bench", b.bench},
          {"bus", b.bus},
          {"sync_period_ms", b.sync_period_ms},
          {"nodes", {{"knee", b.nodes[0]}, {"ankle_pf", b.nodes[1]}, {"ankle_ie", b.nodes[2]}}},
          {"profiles", {{"knee", config::to_string(b.node_settings[0].profile)},
                        {"ankle_pf", config::to_string(b.node_settings[1].profile)},
                        {"ankle_ie", config::to_string(b.node_settings[2].profile)}}},
          {"absolute_encoders", {{"knee", b.node_settings[0].absolute_encoder},
                                 {"ankle_pf", b.node_settings[1].absolute_encoder},
                                 {"ankle_ie", b.node_settings[2].absolute_encoder}}},
          {"hip_node", b.hip_node},
          {"drives_source", b.drives_source},
          {"drives", drives},
          {"limits",
           {{"following_error_stop_rad", b.limits.following_error_stop_rad},
            {"following_error_window_rad", b.limits.following_error_window_rad},
            {"hard_margin_rad", b.limits.hard_margin_rad},
            {"ramp_speed_radps", b.limits.ramp_speed_radps},
            {"missing_tpdo_cycles", b.limits.missing_tpdo_cycles},
            {"overruns_in_a_row", b.limits.overruns_in_a_row}}},
          {"realtime", {{"priority", b.realtime.priority}, {"cpu", b.realtime.cpu}, {"lock_memory", b.realtime.lock_memory}}},
          {"lead_in_s", b.lead_in_s}};
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  const auto fail = [&](const char* what, int error) {
    ::unlink(tmp.c_str());
    throw std::runtime_error(path.string() + ": cannot write the run report (" + what + ": " + std::strerror(error) + ")");
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("create", errno);
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : ENOSPC;
      ::close(fd);
      fail("write", error);
    }
    done += static_cast<std::size_t>(n);
  }
  // A rename before the data are on disk may leave an empty file after a crash: sync first.
  if (::fsync(fd) != 0) {
    const int error = errno;
    ::close(fd);
    fail("fsync", error);
  }
  if (::close(fd) != 0) fail("close", errno);
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail("rename", errno);
}

std::vector<std::pair<std::string, std::string>> run_versions() {
  return {{"legbench", LEGBENCH_VERSION},
          {"cyclonedds", DDS_VERSION},
          {"simbody", LEGBENCH_SIMBODY_VERSION},
          {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                        std::to_string(EIGEN_MINOR_VERSION)}};
}

std::string summary_text(const RunSummary& s) {
  std::string text;
  text += "Run " + plain_line(s.run_id) + ": " + verdict_text(s.verdict) + "\n";
  text += "  scenario " + plain_line(s.scenario) + " (" + plain_line(s.scenario_source) + "), bench " + plain_line(s.bench) +
          ", bus " + plain_line(s.bus) + ", " +
          (s.lockstep ? "lockstep" : "real time") + "\n";
  text += "  " + std::to_string(s.cycles) + " cycles of " + fixed(s.period_s * 1e3, 1) + " ms = " +
          fixed(s.run_time_s, 3) + " s of bus time in " + fixed(s.wall_s, 3) + " s of wall time\n";
  if (!s.stop_reason.empty()) text += "  SAFE STOP: " + plain_line(s.stop_reason) + ": " + plain_line(s.stop_detail) + "\n";
  text += "\nChecks\n";
  for (const AcceptanceCheck& c : s.verdict.checks) {
    char line[256];
    std::snprintf(line, sizeof line, "  %-34s %12s %-8s limit %-10.6g %s\n", c.name.c_str(),
                  measured_text(c, "%.6g", "-").c_str(), c.unit.c_str(), c.limit, check_state_text(c.state));
    text += line;
  }
  text += "\nPhases\n";
  for (const PhaseSpan& p : s.phases) {
    text += "  " + std::string(to_string(p.phase)) + ": cycles " + std::to_string(p.first_cycle) + " .. " +
            std::to_string(p.last_cycle) + "\n";
  }
  const auto latency = [](const LatencyFigures& f) {
    return "p50 " + fixed(f.p50_us, 1) + " us, p99 " + fixed(f.p99_us, 1) + " us, p99.9 " + fixed(f.p999_us, 1) +
           " us, max " + fixed(f.max_us, 1) + " us";
  };
  text += "\nLoop\n";
  text += "  wake-up latency: " + latency(s.wakeup_latency) + "\n";
  text += "  compute time:    " + latency(s.compute_time) + "\n";
  text += "  overruns: " + std::to_string(s.overruns) + "\n";
  text += "  telemetry: " + std::to_string(s.telemetry_samples) + " samples, " + std::to_string(s.telemetry_overflows + s.telemetry_write_errors) +
          " lost; recording: " + std::to_string(s.recorded_rows) + " rows, " + std::to_string(s.recording_lost) + " lost\n";
  for (const RecordingLoss& l : s.recording_losses) {
    text += "  NOT RECORDED: " + l.file + ": " +
            (l.unit == "file" ? std::string("not written") : std::to_string(l.lost) + " " + l.unit + " lost") +
            (l.reason.empty() ? "" : " (" + l.reason + ")") + "\n";
  }
  text += "  bus: " + std::to_string(s.frames_sent) + " frames sent, " + std::to_string(s.frames_received) +
          " received, " + std::to_string(s.tpdos_missed) + " TPDOs missed\n";
  for (const std::string& w : s.realtime_warnings) text += "  warning: " + plain_line(w) + "\n";
  for (const std::string& n : s.fault_notes) text += "  note: " + plain_line(n) + "\n";
  for (const std::string& f : s.features_off) text += "  feature off: " + plain_line(f) + "\n";
  if (s.model_check_timing_excluded_rows > 0) text += "  " + timing_exclusion_text(s) + "\n";
  if (!s.notable_events.empty()) {
    text += "\nEvents\n";
    for (const std::string& e : s.notable_events) text += "  " + plain_line(e) + "\n";
  }
  return text;
}

std::string report_markdown(const RunSummary& s) {
  std::string md;
  md += "# Run " + markdown_escaped(s.run_id) + ": " + verdict_text(s.verdict) + "\n\n";
  md += "Scenario **" + markdown_escaped(s.scenario) + "** (" + markdown_escaped(s.scenario_source) + "), bench **" +
        markdown_escaped(s.bench) + "**, bus " + markdown_escaped(s.bus) + ", " +
        (s.lockstep ? "lockstep (virtual time)" : "real time") + ".  \n";
  md += std::to_string(s.cycles) + " cycles of " + fixed(s.period_s * 1e3, 1) + " ms = " + fixed(s.run_time_s, 3) +
        " s of bus time in " + fixed(s.wall_s, 3) + " s of wall time; started " + s.started_utc + ", ended " + s.ended_utc +
        ".\n\n";
  if (!s.stop_reason.empty()) {
    md += "**Safe stop: " + markdown_escaped(s.stop_reason) + "** — " + markdown_escaped(s.stop_detail) + "\n\n";
  }
  md += "## Checks\n\n| check | measured | limit | unit | result |\n|---|---:|---:|---|---|\n";
  for (const AcceptanceCheck& c : s.verdict.checks) {
    char line[256];
    const char* result = c.state == CheckState::failed ? "**FAILED**" : c.judged() ? "ok" : "*not judged*";
    std::snprintf(line, sizeof line, "| %s | %s | %.6g | %s | %s |\n", c.name.c_str(),
                  measured_text(c, "%.6g", "—").c_str(), c.limit, c.unit.c_str(), result);
    md += line;
  }
  md += "\n## Figures\n\n";
  if (s.figures.empty()) md += s.figures_note.empty() ? "No figures.\n" : markdown_escaped(s.figures_note) + "\n";
  for (const RunFigure& f : s.figures) {
    md += "### " + markdown_escaped(f.title) + "\n\n![" + markdown_escaped(f.title) + "](" + f.file + ")\n\n";
  }
  md += "\n## Phases\n\n| phase | first cycle | last cycle |\n|---|---:|---:|\n";
  for (const PhaseSpan& p : s.phases) {
    md += "| " + std::string(to_string(p.phase)) + " | " + std::to_string(p.first_cycle) + " | " + std::to_string(p.last_cycle) + " |\n";
  }
  const auto latency_row = [](const char* name, const LatencyFigures& f) {
    return std::string("| ") + name + " | " + fixed(f.p50_us, 1) + " | " + fixed(f.p99_us, 1) + " | " + fixed(f.p999_us, 1) + " | " +
           fixed(f.max_us, 1) + " |\n";
  };
  md += "\n## Loop\n\n| us | p50 | p99 | p99.9 | max |\n|---|---:|---:|---:|---:|\n";
  md += latency_row("wake-up latency", s.wakeup_latency);
  md += latency_row("compute time", s.compute_time);
  md += "\nOverruns " + std::to_string(s.overruns) + "; telemetry " + std::to_string(s.telemetry_samples) + " samples, " +
        std::to_string(s.telemetry_overflows + s.telemetry_write_errors) + " lost; recording " + std::to_string(s.recorded_rows) + " rows, " +
        std::to_string(s.recording_lost) + " lost; bus " + std::to_string(s.frames_sent) + " frames sent, " +
        std::to_string(s.frames_received) + " received, " + std::to_string(s.tpdos_missed) + " TPDOs missed.\n";
  if (!s.recording_losses.empty()) {
    md += "\n**The recording is incomplete:**\n\n| file | lost | reason |\n|---|---:|---|\n";
    for (const RecordingLoss& l : s.recording_losses) {
      md += "| " + markdown_escaped(l.file) + " | " +
            (l.unit == "file" ? std::string("the file") : std::to_string(l.lost) + " " + l.unit) + " | " +
            markdown_escaped(l.reason) + " |\n";
    }
  }
  for (const std::string& w : s.realtime_warnings) md += "\n> warning: " + markdown_escaped(w) + "\n";
  for (const std::string& n : s.fault_notes) md += "\n> note: " + markdown_escaped(n) + "\n";
  if (s.model_check_timing_excluded_rows > 0) md += "\n> " + markdown_escaped(timing_exclusion_text(s)) + "\n";
  if (!s.features_off.empty()) {
    // What the drives lack of their profile (docs/drive-profiles.md) and what the run did instead.
    md += "\n## Drive features off\n\n";
    for (const std::string& f : s.features_off) md += "- " + markdown_escaped(f) + "\n";
  }
  if (!s.notable_events.empty()) {
    // An indented code block: no fence for an event's text to close.
    md += "\n## Events\n\n";
    for (const std::string& e : s.notable_events) md += "    " + plain_line(e) + "\n";
  }
  md += "\n## Files\n\n";
  for (const std::string& f : s.files) md += "- [" + markdown_escaped(f) + "](" + f + ")\n";
  md += "\nVersions:";
  for (const auto& [name, version] : run_versions()) md += " " + name + " " + version;
  md += ".\n";
  return md;
}

void write_summary_json(const std::filesystem::path& dir, const RunSummary& s) {
  nlohmann::json checks = nlohmann::json::array();
  for (const AcceptanceCheck& c : s.verdict.checks) {
    // `passed` kept for the readers before `state`: false for a check not judged, never a pass; measured
    // null when nothing was measured.
    checks.push_back({{"name", c.name},
                      {"measured", c.judged() ? nlohmann::json(c.measured) : nlohmann::json(nullptr)},
                      {"limit", c.limit},
                      {"unit", c.unit},
                      {"state", std::string(telemetry::json_name(c.state))},
                      {"passed", c.passed()}});
  }
  nlohmann::json phases = nlohmann::json::array();
  for (const PhaseSpan& p : s.phases) {
    phases.push_back({{"phase", std::string(to_string(p.phase))}, {"first_cycle", p.first_cycle}, {"last_cycle", p.last_cycle}});
  }
  nlohmann::json figures = nlohmann::json::array();
  for (const RunFigure& f : s.figures) figures.push_back({{"file", f.file}, {"title", f.title}});
  nlohmann::json written = nlohmann::json::object();
  for (const auto& [topic, count] : s.telemetry_written) written[topic] = count;
  nlohmann::json versions = nlohmann::json::object();
  for (const auto& [name, version] : run_versions()) versions[name] = version;
  nlohmann::json losses = nlohmann::json::array();
  for (const RecordingLoss& l : s.recording_losses) {
    losses.push_back({{"file", l.file}, {"lost", l.lost}, {"unit", l.unit}, {"reason", l.reason}});
  }
  const nlohmann::json report = {
      {"run_id", s.run_id},
      {"scenario", {{"name", s.scenario}, {"source", s.scenario_source}}},
      {"bench", s.bench},
      {"bus", s.bus},
      {"mode", s.lockstep ? "lockstep" : "real-time"},
      {"started_utc", s.started_utc},
      {"ended_utc", s.ended_utc},
      {"wall_s", s.wall_s},
      {"run_time_s", s.run_time_s},
      {"period_s", s.period_s},
      {"cycles", s.cycles},
      {"planned_gait_cycles", s.planned_gait_cycles},
      {"phases", phases},
      {"stop", s.stop_reason.empty() ? nlohmann::json(nullptr)
                                     : nlohmann::json{{"reason", s.stop_reason}, {"detail", s.stop_detail}}},
      {"verdict", {{"passed", s.verdict.passed}, {"not_judged", s.verdict.not_judged()}, {"checks", checks}}},
      {"loop",
       {{"wakeup_latency", latency_json(s.wakeup_latency)},
        {"compute_time", latency_json(s.compute_time)},
        {"overruns", s.overruns}}},
      {"telemetry",
       {{"published", s.telemetry_published},
        {"samples", s.telemetry_samples},
        {"overflows", s.telemetry_overflows},
        {"write_errors", s.telemetry_write_errors},
        {"written", written}}},
      {"recording", {{"rows", s.recorded_rows}, {"lost", s.recording_lost}, {"losses", losses}}},
      {"files", s.files},
      {"figures", figures},
      {"versions", versions},
      {"bench_config", bench_json(s.bench_config)},
      {"bus_traffic", {{"frames_sent", s.frames_sent}, {"frames_received", s.frames_received}, {"tpdos_missed", s.tpdos_missed}}},
      {"realtime_warnings", s.realtime_warnings},
      {"fault_notes", s.fault_notes},
      {"features_off", s.features_off},
      {"model_check_timing_excluded", {{"rows", s.model_check_timing_excluded_rows},
                                       {"from_s", s.model_check_timing_excluded_from_s}}},
      {"events", s.notable_events},
  };
  write_file_atomically(dir / "summary.json", json_text(report, 2) + "\n");
}

void write_report_markdown(const std::filesystem::path& dir, const RunSummary& s) {
  write_file_atomically(dir / "report.md", report_markdown(s));
}

void write_run_report(const std::filesystem::path& dir, const RunSummary& s) {
  write_summary_json(dir, s);
  write_report_markdown(dir, s);
}

}  // namespace legbench::bench
