#pragma once
// Drives emulated on the daemon's own host (the embedded bench): they answer a SYNC only once the host
// has run their thread, so a loaded or stalled machine makes their TPDO1s late. A drive that withholds
// them (a fault, a rehearsed silence, bus-off, not operational) says so here; one that still answers
// SYNCs was only not run yet, and its late TPDO1 is the host's timing: counted in the timing checks,
// not a drive's fault (supervisor.h: host_stall bounds it). A real bus has no such probe: there every
// missing TPDO1 is the drive's or the bus's, as strict as ever.

namespace legbench::bench {

class HostTimedDrives {
 public:
  virtual ~HostTimedDrives() = default;
  // On the loop's thread, every cycle: never blocks, never allocates.
  virtual bool answers_syncs(int joint) const noexcept = 0;
};

}  // namespace legbench::bench
