// Drive data files (plant/params/drives.yaml, bench/config/drive_data.h): any text is a DriveSet or a
// ConfigError.
#include <cstddef>
#include <cstdint>
#include <string>

#include <legbench/bench/config/config_error.h>
#include <legbench/bench/config/drive_data.h>
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(legbench::fuzz::as_text(data, size));
  try {
    (void)legbench::config::parse_drive_data(text, "fuzz.yaml");
  } catch (const legbench::config::ConfigError&) {
    // the documented answer to bad input
  }
  return 0;
}
