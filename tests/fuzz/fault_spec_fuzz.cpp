// Fault specs (`--fault`, the hub's `emulator fault SPEC`; drivers/emulator/fault_spec.h): any text is a
// FaultSpec naming one joint or node, or a FaultSpecError.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include <legbench/drivers/emulator/fault_spec.h>
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const legbench::emulator::FaultSpec spec = legbench::emulator::parse_fault_spec(legbench::fuzz::as_text(data, size));
    if (spec.joint.has_value() == spec.node.has_value()) std::abort();  // exactly one target
    if (spec.at_s && !(*spec.at_s >= 0.0)) std::abort();                // a time in the past, or NaN
    (void)legbench::emulator::to_string(spec.kind);
  } catch (const legbench::emulator::FaultSpecError&) {
    // the documented answer to bad input
  }
  return 0;
}
