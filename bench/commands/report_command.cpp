// `legbench report RUN_DIR [--html OUT.html]`: a run folder's report as one self-contained HTML file
// (bench/report/html_report.h) — the one the daemon writes as report.html, made again for any folder.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <legbench/bench/commands/command.h>
#include <legbench/bench/config/config_error.h>
#include <legbench/bench/report/html_report.h>

namespace legbench::commands {

namespace {

struct ReportOptions {
  std::string run_dir;
  std::string html;  // empty: RUN_DIR/report.html
  bool quiet = false;
};

int run_report(const ReportOptions& options) {
  const std::filesystem::path out =
      options.html.empty() ? std::filesystem::path(options.run_dir) / "report.html" : std::filesystem::path(options.html);
  try {
    bench::write_html_report(options.run_dir, out);
  } catch (const config::ConfigError& error) {
    std::fprintf(stderr, "legbench report: %s\n", error.what());
    return kExitBadInput;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "legbench report: %s\n", error.what());
    return kExitBadInput;
  }
  if (!options.quiet) std::fprintf(stdout, "%s\n", out.c_str());
  return kExitOk;
}

}  // namespace

void register_report_command(CLI::App& app, CommandContext& context) {
  auto options = std::make_shared<ReportOptions>();
  CLI::App* report = app.add_subcommand(
      "report", "Write a run folder's report as one self-contained HTML file (figures embedded; opens offline).");
  report->add_option("RUN_DIR", options->run_dir, "A run folder (runs/<UTC time>-<scenario>/)")->required()->check(CLI::ExistingDirectory);
  report->add_option("--html", options->html, "Where to write it (default: RUN_DIR/report.html)")->type_name("OUT.html");
  report->add_flag("--quiet", options->quiet, "Do not print the file written");
  report->footer(
      "Examples:\n"
      "  legbench report runs/20261218T142613Z-acceptance_gait\n"
      "  legbench report runs/20261218T142613Z-acceptance_gait --html /tmp/acceptance.html\n"
      "The daemon writes report.html into every run folder; this makes it again (e.g. for an older folder).\n"
      "Exit status: 0 written; 2 not a run folder (no readable summary.json) or the file cannot be written.");
  report->callback([options, &context] { context.exit_code = run_report(*options); });
}

}  // namespace legbench::commands
