#pragma once
// The run folder: OUT/<UTC time>-<scenario>, made once nothing can refuse the run any more.

#include <filesystem>
#include <string>
#include <vector>

namespace legbench::engine {

// OUT/NAME, or OUT/NAME-2, -3... when a run of the same second is there already. ConfigError when it
// cannot be made, or NAME is not a plain name.
std::filesystem::path make_run_folder(const std::string& out, const std::string& name);

// The files of a run folder, with the three the report is about to write first.
std::vector<std::string> run_folder_files(const std::filesystem::path& dir);

}  // namespace legbench::engine
