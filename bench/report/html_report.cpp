// report.html: see html_report.h.

#include <legbench/bench/report/html_report.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <legbench/bench/config/config_error.h>
#include <legbench/bench/report/check_state_json.h>
#include <legbench/bench/run/text_escaping.h>
#include <legbench/bench/report/verdict_text.h>

namespace legbench::bench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

std::string escape(const std::string& text) { return html_escaped(text); }

std::string text_of(const json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_null()) return "–";
  if (value.is_number_float()) {
    const double v = value.get<double>();
    return std::isfinite(v) ? fmt::format("{:.4g}", v) : "–";
  }
  return json_text(value);
}

const json& field(const json& object, const char* key) {
  static const json kNull;
  if (!object.is_object()) return kNull;
  const auto it = object.find(key);
  return it == object.end() ? kNull : *it;
}

// The field when it is an array, else an empty one (an older or damaged summary still renders).
const json& array_field(const json& object, const char* key) {
  static const json kEmpty = json::array();
  const json& value = field(object, key);
  return value.is_array() ? value : kEmpty;
}

constexpr const char* kStyle = R"(
body { font: 14px/1.45 system-ui, sans-serif; color: #222; max-width: 1100px; margin: 1em auto; padding: 0 1em; }
h1 { font-size: 1.5em; margin-bottom: 0.2em; }
.verdict { display: inline-block; color: #fff; padding: 0.1em 0.6em; border-radius: 4px; font-weight: bold; }
.pass { background: #2e7d32; } .fail { background: #c62828; }
table { border-collapse: collapse; margin: 0.5em 0 1em; }
td, th { padding: 0.15em 0.7em; border-bottom: 1px solid #e4e4e4; text-align: left; }
td.n { text-align: right; font-variant-numeric: tabular-nums; }
tr.failed td { color: #c62828; font-weight: bold; }
tr.not-judged td { color: #777; font-style: italic; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
.fault { color: #c62828; font-weight: bold; } .warning { color: #b26a00; }
pre { background: #f5f5f5; padding: 0.5em; overflow: auto; font-size: 12px; }
)";

}  // namespace

std::string base64(const std::string& bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const auto n = (static_cast<unsigned>(static_cast<unsigned char>(bytes[i])) << 16) |
                   (static_cast<unsigned>(static_cast<unsigned char>(bytes[i + 1])) << 8) |
                   static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += kAlphabet[(n >> 6) & 63];
    out += kAlphabet[n & 63];
  }
  if (i < bytes.size()) {
    unsigned n = static_cast<unsigned>(static_cast<unsigned char>(bytes[i])) << 16;
    const bool two = i + 1 < bytes.size();
    if (two) n |= static_cast<unsigned>(static_cast<unsigned char>(bytes[i + 1])) << 8;
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += two ? kAlphabet[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string html_report(const fs::path& run_dir) {
  const fs::path summary_path = run_dir / "summary.json";
  std::ifstream summary_in(summary_path);
  if (!summary_in) throw config::ConfigError(summary_path.string() + ": cannot be read (is this a run folder?)");
  const json s = json::parse(summary_in, nullptr, /*allow_exceptions=*/false);
  if (s.is_discarded() || !s.is_object()) throw config::ConfigError(summary_path.string() + ": not a JSON object");

  const json& verdict = field(s, "verdict");
  const json& stop = field(s, "stop");
  const bool stopped = stop.is_object();
  const bool passed = field(verdict, "passed") == true && !stopped;
  const std::string verdict_shown = verdict_text(passed, not_judged_in_json(field(verdict, "checks")));
  const std::string scenario = text_of(field(field(s, "scenario"), "name"));
  const std::string run_id = text_of(field(s, "run_id"));

  std::string h;
  h += "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n";
  h += "<title>" + escape("legbench report: " + run_id) + "</title>\n<style>" + std::string(kStyle) + "</style></head><body>\n";
  h += "<h1>" + escape(scenario) + " <span id=\"verdict\" class=\"verdict " + (passed ? "pass\">" : "fail\">") +
       escape(verdict_shown) + "</span></h1>\n";
  h += "<p>run <code>" + escape(run_id) + "</code> on bench <b>" + escape(text_of(field(s, "bench"))) + "</b>, " +
       escape(text_of(field(s, "mode"))) + ", " + escape(text_of(field(s, "started_utc"))) + " to " +
       escape(text_of(field(s, "ended_utc"))) + "; " + escape(text_of(field(s, "cycles"))) + " cycles, " +
       escape(text_of(field(s, "run_time_s"))) + " s bus time, " + escape(text_of(field(s, "wall_s"))) + " s wall</p>\n";
  if (stopped) {
    h += "<p class=\"fault\" id=\"stop\">Safe stop: " + escape(text_of(field(stop, "reason"))) + ": " +
         escape(text_of(field(stop, "detail"))) + "</p>\n";
  }

  h += "<h2>Checks</h2>\n<table id=\"checks\"><tr><th>check</th><th>measured</th><th>limit</th><th>unit</th><th></th></tr>\n";
  for (const json& c : array_field(verdict, "checks")) {
    const CheckState state = check_state_in_json(c);
    const char* row = state == CheckState::passed ? "passed" : state == CheckState::failed ? "failed" : "not-judged";
    const char* mark = state == CheckState::passed ? "✓" : state == CheckState::failed ? "✗" : "not judged";
    const std::string measured = state == CheckState::not_judged ? "–" : text_of(field(c, "measured"));
    h += std::string("<tr class=\"") + row + "\"><td>" + escape(text_of(field(c, "name"))) + "</td><td class=\"n\">" +
         escape(measured) + "</td><td class=\"n\">" + escape(text_of(field(c, "limit"))) + "</td><td>" +
         escape(text_of(field(c, "unit"))) + "</td><td>" + mark + "</td></tr>\n";
  }
  h += "</table>\n";

  h += "<h2>Figures</h2>\n";
  std::size_t embedded = 0;
  for (const json& f : array_field(s, "figures")) {
    const std::string file = text_of(field(f, "file"));
    if (file.find('/') != std::string::npos || !fs::exists(run_dir / file)) continue;
    h += "<figure><img alt=\"" + escape(text_of(field(f, "title"))) + "\" src=\"data:image/png;base64," +
         base64(read_bytes(run_dir / file)) + "\"><figcaption>" + escape(text_of(field(f, "title"))) +
         "</figcaption></figure>\n";
    ++embedded;
  }
  if (embedded == 0) h += "<p>No figures in this folder (gnuplot draws them; Debian package gnuplot-nox).</p>\n";

  h += "<h2>Phases</h2>\n<table><tr><th>phase</th><th>first cycle</th><th>last cycle</th></tr>\n";
  for (const json& p : array_field(s, "phases")) {
    h += "<tr><td>" + escape(text_of(field(p, "phase"))) + "</td><td class=\"n\">" + escape(text_of(field(p, "first_cycle"))) +
         "</td><td class=\"n\">" + escape(text_of(field(p, "last_cycle"))) + "</td></tr>\n";
  }
  h += "</table>\n";

  const json& loop = field(s, "loop");
  h += "<h2>Loop</h2>\n<table><tr><th></th><th>p50 µs</th><th>p99 µs</th><th>p99.9 µs</th><th>max µs</th></tr>\n";
  for (const auto& [key, label] : {std::pair{"wakeup_latency", "wake-up latency"}, std::pair{"compute_time", "compute time"}}) {
    const json& l = field(loop, key);
    h += std::string("<tr><td>") + label + "</td>";
    for (const char* p : {"p50_us", "p99_us", "p999_us", "max_us"}) h += "<td class=\"n\">" + escape(text_of(field(l, p))) + "</td>";
    h += "</tr>\n";
  }
  h += "</table>\n<p>overruns " + escape(text_of(field(loop, "overruns"))) + "; telemetry lost " +
       escape(text_of(field(field(s, "recording"), "lost"))) + "</p>\n";

  h += "<h2>Events</h2>\n<pre id=\"events\">";
  std::ifstream events(run_dir / "events.log");
  for (std::string line; std::getline(events, line);) {
    const bool fault = line.find(" fault ") != std::string::npos;
    const bool warning = line.find(" warning ") != std::string::npos;
    h += fault ? "<span class=\"fault\">" + escape(line) + "</span>\n"
               : warning ? "<span class=\"warning\">" + escape(line) + "</span>\n" : escape(line) + "\n";
  }
  h += "</pre>\n";

  h += "<h2>Files</h2>\n<ul>\n";
  for (const json& f : array_field(s, "files")) {
    const std::string name = text_of(f);
    h += "<li><a href=\"" + escape(name) + "\">" + escape(name) + "</a></li>\n";
  }
  h += "</ul>\n<h2>Versions</h2>\n<p>";
  const json& versions = field(s, "versions");
  if (versions.is_object()) {
    for (const auto& [name, version] : versions.items()) h += escape(name) + " " + escape(text_of(version)) + "; ";
  }
  h += "</p>\n</body></html>\n";
  return h;
}

void write_html_report(const fs::path& run_dir, const fs::path& out) {
  const std::string html = html_report(run_dir);
  const fs::path tmp = out.string() + ".tmp";
  {
    std::ofstream file(tmp, std::ios::binary);
    file << html;
    if (!file) throw std::runtime_error(tmp.string() + ": cannot be written");
  }
  std::error_code error;
  fs::rename(tmp, out, error);
  if (error) throw std::runtime_error(out.string() + ": cannot be written: " + error.message());
}

}  // namespace legbench::bench
