#pragma once
// Reading files a user hands to legbench. Only regular files are read (a FIFO would block, a device
// like /dev/zero never ends), and only up to a size cap, so that bad input is an error in bounded time
// and memory. Errors are ConfigError ("NAME: ..."), exit 2 at the CLI.

#include <cstddef>
#include <filesystem>
#include <string>

namespace legbench::config {

// Scenario, bench, plant and drive-data files: YAML written by people.
inline constexpr std::size_t kMaxConfigFileBytes = std::size_t{4} << 20;  // 4 MiB
// Recordings and logs (samples.csv, bus.log, events.log, summary.json): a long run's rows.
inline constexpr std::size_t kMaxRecordingFileBytes = std::size_t{4} << 30;  // 4 GiB

// The whole file; "NAME: cannot open: reason", "NAME: not a regular file (a FIFO)", "NAME: too large
// (N bytes; at most M)".
std::string read_input_file(const std::filesystem::path& path, const std::string& display_name, std::size_t max_bytes);

// The same checks for a file that is then read as a stream (the caller opens it by path afterwards).
void check_input_file(const std::filesystem::path& path, const std::string& display_name, std::size_t max_bytes);

}  // namespace legbench::config
