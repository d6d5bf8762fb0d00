// candump logs (drivers/can/candump_log.h): any text is a list of records or a CandumpError, and what
// was read writes back to text that reads as the same records (the codec is lossless both ways).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <legbench/drivers/can/candump_log.h>
#include "tests/fuzz/fuzz_input.h"

using legbench::can::CandumpError;
using legbench::can::CandumpRecord;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(legbench::fuzz::as_text(data, size));
  std::vector<CandumpRecord> records;
  try {
    std::istringstream in(text);
    records = legbench::can::read_candump_log(in);
  } catch (const CandumpError&) {
    return 0;  // the documented answer to bad input
  }
  std::ostringstream out;
  legbench::can::write_candump_log(out, records);
  std::istringstream again(out.str());
  if (legbench::can::read_candump_log(again) != records) std::abort();  // not lossless

  // The single-frame parser, as `legbench bus send` and the hub's tools use it.
  try {
    const legbench::can::CanFrame frame = legbench::can::parse_frame(text);
    if (legbench::can::parse_frame(legbench::can::format_frame(frame)) != frame) std::abort();
  } catch (const CandumpError&) {
  }
  return 0;
}
