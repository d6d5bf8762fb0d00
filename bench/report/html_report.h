#pragma once
// report.html: a run's report as one self-contained HTML file — the verdict, each check, the stop
// reason, the figures (the folder's PNGs, embedded as data: URIs), phases, loop timing, events and
// the folder's files — that opens offline, mailed or archived on its own. Made from the run folder
// alone (summary.json, events.log, the PNGs), so `legbench report RUN_DIR` makes it again for any
// folder, and the daemon writes it into every run folder after summary.json.

#include <filesystem>
#include <string>

namespace legbench::bench {

// The HTML of the run folder's report. config::ConfigError naming the file when summary.json is
// missing or not JSON.
std::string html_report(const std::filesystem::path& run_dir);

// Writes html_report(run_dir) into `out` (whole or not at all: through a temporary file);
// std::runtime_error naming the file when it cannot be written.
void write_html_report(const std::filesystem::path& run_dir, const std::filesystem::path& out);

// RFC 4648 base64 of `bytes`.
std::string base64(const std::string& bytes);

}  // namespace legbench::bench
