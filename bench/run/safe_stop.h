#pragma once
// The safe stop every fault ends in: within 2 cycles of the finding, all drives are stopped and their
// power stages off. Cycle 0 (the finding's cycle) sends Quick stop (the drive brakes on its quick-stop
// ramp, 605Ah) to every drive; from cycle 1 on, Disable voltage (the power stage opens; the motor is
// free), whatever state a drive was last heard in (Cia402Drive::disable_voltage: a silent drive is not
// walked down from a stale Operation enabled), and by SDO as well as by RPDO (a drive another master put
// in pre-operational takes no RPDO). The position targets hold the measured pose meanwhile, so that a drive still in Operation
// enabled for one more cycle is not pulled anywhere. A drive in Fault ignores both, which is what
// it should do: it is already disabled.
//
// Pure: the loop asks for the controlword of each cycle.

#include <cstdint>

#include <legbench/bench/run/supervisor.h>
#include <legbench/drivers/cia402/controlword.h>

namespace legbench::bench {

class SafeStop {
 public:
  // The first finding wins; later ones are ignored (the report names the cause, not its echoes).
  void trigger(const Finding& finding, std::uint64_t cycle) noexcept;

  bool triggered() const { return finding_.reason != StopReason::none; }
  // The controlword for `cycle` while triggered: quick stop at the trigger cycle, disable voltage after.
  cia402::Controlword controlword(std::uint64_t cycle) const noexcept;
  // True from 2 cycles after the trigger: the drives have been told to disable; the loop may end.
  bool complete(std::uint64_t cycle) const noexcept;

  const Finding& finding() const { return finding_; }
  std::uint64_t trigger_cycle() const { return cycle_; }

 private:
  Finding finding_{};
  std::uint64_t cycle_ = 0;
};

}  // namespace legbench::bench
