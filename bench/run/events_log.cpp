#include <legbench/bench/run/events_log.h>

#include <charconv>
#include <cstdio>
#include <fstream>

#include <legbench/bench/config/config_error.h>
#include <legbench/drivers/master/master_event.h>

namespace legbench::bench {

namespace {

constexpr std::string_view kSupervisorSource = "supervisor";
constexpr std::string_view kDriveSourcePrefix = "drive.";

std::optional<telemetry::Severity> severity_from(std::string_view name) {
  for (const telemetry::Severity s : {telemetry::Severity::info, telemetry::Severity::warning, telemetry::Severity::fault}) {
    if (severity_name(s) == name) return s;
  }
  return std::nullopt;
}

// "1.234000 fault drive.knee: emcy: ..." -> the event; nullopt when the line is not one.
std::optional<LoggedEvent> parse_line(std::string_view line) {
  const std::size_t time_end = line.find(' ');
  if (time_end == std::string_view::npos) return std::nullopt;
  LoggedEvent event;
  const auto [end, error] = std::from_chars(line.data(), line.data() + time_end, event.run_time_s);
  if (error != std::errc() || end != line.data() + time_end) return std::nullopt;
  const std::size_t severity_end = line.find(' ', time_end + 1);
  if (severity_end == std::string_view::npos) return std::nullopt;
  const auto severity = severity_from(line.substr(time_end + 1, severity_end - time_end - 1));
  if (!severity) return std::nullopt;
  event.severity = *severity;
  // Sources have no spaces and no ": " ("drive.knee", "master"); the text may have both.
  const std::size_t source_end = line.find(": ", severity_end + 1);
  if (source_end == std::string_view::npos) return std::nullopt;
  event.source = std::string(line.substr(severity_end + 1, source_end - severity_end - 1));
  event.text = std::string(line.substr(source_end + 2));
  return event;
}

bool starts_with_kind(std::string_view text, master::EventKind kind) {
  const std::string_view name = master::to_string(kind);
  return text.size() > name.size() && text.substr(0, name.size()) == name && text[name.size()] == ':';
}

}  // namespace

std::string_view severity_name(telemetry::Severity severity) {
  switch (severity) {
    case telemetry::Severity::info: return "info";
    case telemetry::Severity::warning: return "warning";
    case telemetry::Severity::fault: return "fault";
  }
  return "fault";
}

std::string event_log_line(double run_time_s, telemetry::Severity severity, std::string_view source,
                           std::string_view text) {
  char time[32];
  std::snprintf(time, sizeof time, "%.6f", run_time_s);
  std::string line(time);
  line += ' ';
  line += severity_name(severity);
  line += ' ';
  line += source;
  line += ": ";
  line += text;
  line += '\n';
  return line;
}

std::vector<LoggedEvent> read_events_log(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw config::ConfigError(path.string() + ": cannot read the events");
  std::vector<LoggedEvent> events;
  std::size_t line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    if (line.empty()) continue;
    const std::optional<LoggedEvent> event = parse_line(line);
    if (!event) {
      if (in.peek() == std::char_traits<char>::eof()) break;  // cut off mid-write: the lines before stand
      throw config::ConfigError(path.string() + ":" + std::to_string(line_number) +
                                ": not an event line (\"run_time_s severity source: text\"): \"" + line + "\"");
    }
    events.push_back(*event);
  }
  return events;
}

bool counts_as_fault(const LoggedEvent& event) {
  if (event.severity != telemetry::Severity::fault) return false;
  if (event.source.rfind(kDriveSourcePrefix, 0) != 0) return false;
  return starts_with_kind(event.text, master::EventKind::emcy) || starts_with_kind(event.text, master::EventKind::drive_fault);
}

std::optional<double> safe_stop_time_s(const std::vector<LoggedEvent>& events) {
  for (const LoggedEvent& event : events) {
    if (event.source == kSupervisorSource && event.severity == telemetry::Severity::fault) return event.run_time_s;
  }
  return std::nullopt;
}

}  // namespace legbench::bench
