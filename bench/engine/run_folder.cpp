// The run folder: see run_folder.h.

#include <legbench/bench/engine/run_folder.h>

#include <algorithm>
#include <system_error>

#include <legbench/bench/config/config_error.h>
#include <legbench/bench/config/text_checks.h>

namespace legbench::engine {

namespace fs = std::filesystem;

fs::path make_run_folder(const std::string& out, const std::string& name) {
  // The scenario's name was checked at load; this keeps any other name from leaving `out`.
  if (const auto problem = config::plain_name_problem(name)) {
    throw config::ConfigError("the run folder's name " + *problem);
  }
  for (int n = 1;; ++n) {
    const fs::path dir = fs::path(out) / (n == 1 ? name : name + "-" + std::to_string(n));
    std::error_code ec;
    fs::create_directories(dir.parent_path(), ec);
    if (ec) throw config::ConfigError(out + ": cannot create the runs folder: " + ec.message());
    if (fs::create_directory(dir, ec)) return dir;
    if (ec) throw config::ConfigError(dir.string() + ": cannot create the run folder: " + ec.message());
  }
}

std::vector<std::string> run_folder_files(const fs::path& dir) {
  std::vector<std::string> files{"summary.json", "report.md", "report.html"};
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (std::find(files.begin(), files.end(), name) == files.end()) files.push_back(name);
  }
  std::sort(files.begin() + 3, files.end());
  return files;
}

}  // namespace legbench::engine
