#pragma once
// The machine a benchmark ran on, as `legbench bench` prints it next to its figures: latency and
// speed mean little without the kernel, the CPUs and how busy the machine was when it started.

#include <array>
#include <string>

namespace legbench::commands {

struct MachineInfo {
  std::string kernel_release;  // uname -r
  int cpus = 0;                // the CPUs this process may run on, as nproc counts them
  std::string cpu_model;       // "model name" of /proc/cpuinfo; "unknown" when it has none
  std::array<double, 3> load_average{};  // 1, 5 and 15 min
};

// Reads it now (call it before the measurement: the load average is "at start").
MachineInfo read_machine_info();

// One line, e.g. "machine: Linux 6.1.0-18-amd64, nproc 2, AMD EPYC 7B13, load average 0.49 0.93 0.62 at start".
std::string describe(const MachineInfo& machine);

}  // namespace legbench::commands
