#pragma once
// Putting the loop thread into real-time shape, as ros2_control's controller_manager node does
// (lock memory, SCHED_FIFO, optional CPU affinity), plus a pre-faulted stack, each step degrading
// gracefully: a bench on a laptop, in CI or in a container without the rights still runs, only
// with worse latency, and the report says exactly what did not work and how to fix it.
//
//   - mlockall(MCL_CURRENT | MCL_FUTURE): no page of the process is ever paged out, and pages mapped
//     later are faulted in when mapped instead of at first touch inside the loop. Process-wide.
//   - SCHED_FIFO at a priority: the loop thread preempts every normal thread. Calling thread only
//     (the DDS and logging threads must stay below it).
//   - CPU affinity: keeps the loop on CPUs that can be isolated (isolcpus, systemd CPUAffinity of
//     the rest). Calling thread only.
//   - Pre-faulted stack: touches N KiB below the current stack pointer, so the loop's deepest calls
//     do not page-fault the first time (with mlockall they then stay resident).
//   - Timer slack (prctl PR_SET_TIMERSLACK): a normal thread's timers may fire up to 50 us late by
//     default so that the kernel can batch wake-ups; 1 ns makes clock_nanosleep wake on time when
//     SCHED_FIFO is refused (a real-time thread has no slack anyway). Calling thread only.
//
// Call apply_realtime_setup() from the loop thread itself, before its first cycle. Nothing is
// thrown; every outcome is in the report, and the caller decides (log the warnings and run on, or
// refuse when the scenario demands real time).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace legbench::timing {

struct RealtimeOptions {
  bool lock_memory = true;
  // SCHED_FIFO priority (1..99 on Linux); nullopt keeps the thread's policy (SCHED_OTHER).
  // 80: above the threaded interrupt handlers of a PREEMPT_RT kernel (50), so unrelated devices do
  // not delay the loop, and below the LimitRTPRIO=90 of bench/systemd/legbench-bench.service.
  std::optional<int> fifo_priority = 80;
  // CPUs the loop thread may run on; empty leaves the affinity as it is.
  std::vector<int> cpus;
  // Stack to pre-fault, in KiB; 0 for none. Bounded by what is left of the thread's stack.
  std::size_t prefault_stack_kib = 256;
  // The thread's timer slack; nullopt leaves it (50 us by default).
  std::optional<long> timer_slack_ns = 1;
};

// One step's outcome.
struct RealtimeStep {
  bool requested = false;
  bool ok = false;      // meaningful when requested
  std::string warning;  // one sentence when requested and not ok (or only partly ok)
};

struct RealtimeReport {
  RealtimeStep memory_lock;
  RealtimeStep fifo_priority;
  RealtimeStep cpu_affinity;
  RealtimeStep stack_prefault;
  RealtimeStep timer_slack;
  int priority = 0;                      // the SCHED_FIFO priority asked for
  std::string cpus;                      // the CPUs asked for, e.g. "1" or "2,3"
  std::size_t stack_prefaulted_kib = 0;  // what was touched (may be less than asked, see warning)
  long timer_slack_ns = 0;               // the timer slack asked for
  // Whether the kernel is PREEMPT_RT (/sys/kernel/realtime is 1): without it, wake-up latencies of
  // hundreds of microseconds are normal under load, whatever the priority.
  bool kernel_preempt_rt = false;

  // Every requested step worked.
  bool all_ok() const;
  // The warning sentences of the steps that failed, in the order above (memory, priority, CPUs,
  // stack, timer slack).
  std::vector<std::string> warnings() const;
  // One line for the log, e.g.
  // "real-time set-up: memory locked, SCHED_FIFO 80, CPUs 1, stack 256 KiB pre-faulted, timer slack 1 ns;
  // kernel not PREEMPT_RT".
  std::string summary() const;
};

// Applies the options to the calling thread (and, for mlockall, the process).
RealtimeReport apply_realtime_setup(const RealtimeOptions& options);

}  // namespace legbench::timing
