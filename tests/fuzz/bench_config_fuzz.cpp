// Bench files (bench/config/bench_config.h): any text is a BenchConfig or a ConfigError. A `drives:`
// key names a file relative to base_dir: an empty folder, so that only absolute paths reach files.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include <legbench/bench/config/bench_config.h>
#include <legbench/bench/config/config_error.h>
#include "tests/fuzz/fuzz_input.h"

namespace {

const std::filesystem::path& empty_base_dir() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path path = std::filesystem::temp_directory_path() / "legbench-fuzz-bench-config";
    std::filesystem::create_directories(path);
    return path;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(legbench::fuzz::as_text(data, size));
  try {
    (void)legbench::config::parse_bench_config(text, "fuzz.yaml", empty_base_dir());
  } catch (const legbench::config::ConfigError&) {
    // the documented answer to bad input
  }
  return 0;
}
