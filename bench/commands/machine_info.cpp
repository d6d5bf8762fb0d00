#include <legbench/bench/commands/machine_info.h>

#include <sched.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

namespace legbench::commands {

namespace {

int available_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0) return CPU_COUNT(&set);
  return static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN));
}

std::string cpu_model() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  const std::string key = "model name";
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.compare(0, key.size(), key) != 0) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const auto start = line.find_first_not_of(" \t", colon + 1);
    if (start != std::string::npos) return line.substr(start);
  }
  return "unknown";  // e.g. some ARM kernels name no model
}

}  // namespace

MachineInfo read_machine_info() {
  MachineInfo machine;
  utsname names{};
  machine.kernel_release = ::uname(&names) == 0 ? names.release : "unknown";
  machine.cpus = available_cpus();
  machine.cpu_model = cpu_model();
  if (::getloadavg(machine.load_average.data(), static_cast<int>(machine.load_average.size())) < 0) {
    machine.load_average = {-1, -1, -1};
  }
  return machine;
}

std::string describe(const MachineInfo& machine) {
  char load[96];
  std::snprintf(load, sizeof load, "%.2f %.2f %.2f", machine.load_average[0], machine.load_average[1],
                machine.load_average[2]);
  return "machine: Linux " + machine.kernel_release + ", nproc " + std::to_string(machine.cpus) + ", " +
         machine.cpu_model + ", load average " + (machine.load_average[0] < 0 ? "unknown" : load) + " at start";
}

}  // namespace legbench::commands
