// Scenario files (bench/config/scenario.h): any text is a Scenario or a ConfigError.
#include <cstddef>
#include <cstdint>
#include <string>

#include <legbench/bench/config/config_error.h>
#include <legbench/bench/config/drive_data.h>
#include <legbench/bench/config/scenario.h>
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(legbench::fuzz::as_text(data, size));
  try {
    const legbench::config::Scenario scenario =
        legbench::config::parse_scenario(text, "fuzz.yaml", legbench::config::default_drive_data());
    // What every command asks of a scenario it has read: its samples and their times.
    (void)scenario.sample_count();
    (void)scenario.sample_time(scenario.sample_count());
  } catch (const legbench::config::ConfigError&) {
    // the documented answer to bad input
  }
  return 0;
}
