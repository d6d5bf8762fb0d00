// The virtual hub's control packets (drivers/can/hub_command.h) and the `stats` reply a tool reads back
// (hub_stats.h): any text is a command or a HubCommandError, figures or std::invalid_argument.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>

#include <legbench/drivers/can/hub_command.h>
#include <legbench/drivers/can/hub_stats.h>
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = legbench::fuzz::as_text(data, size);
  try {
    (void)legbench::can::parse_hub_command(text);
  } catch (const legbench::can::HubCommandError&) {
    // the documented answer to bad input
  }
  try {
    const legbench::can::HubStats stats = legbench::can::parse_hub_stats(text);
    (void)stats.load();
    (void)stats.bits_per_second();
    if (legbench::can::parse_hub_stats(legbench::can::format_hub_stats(stats)) != stats) std::abort();
  } catch (const std::invalid_argument&) {
    // the documented answer to bad input
  }
  return 0;
}
