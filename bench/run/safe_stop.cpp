#include <legbench/bench/run/safe_stop.h>

namespace legbench::bench {

void SafeStop::trigger(const Finding& finding, std::uint64_t cycle) noexcept {
  if (triggered() || !finding) return;
  finding_ = finding;
  cycle_ = cycle;
}

cia402::Controlword SafeStop::controlword(std::uint64_t cycle) const noexcept {
  return cycle <= cycle_ ? cia402::controlword::kQuickStop : cia402::controlword::kDisableVoltage;
}

bool SafeStop::complete(std::uint64_t cycle) const noexcept { return triggered() && cycle >= cycle_ + 2; }

}  // namespace legbench::bench
