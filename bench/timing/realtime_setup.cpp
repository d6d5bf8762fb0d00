#include <legbench/bench/timing/realtime_setup.h>

#include <alloca.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

namespace legbench::timing {

namespace {

constexpr std::size_t kBytesPerKib = 1024;
// Stack left untouched below the pre-faulted part: the guard page, and the calls the loop makes
// from below the point where apply_realtime_setup() was called.
constexpr std::size_t kStackMarginKib = 64;

// "EPERM" rather than "Operation not permitted": the sentence already says what it means, the
// name is what one searches for.
std::string errno_name(int error) {
  if (const char* name = ::strerrorname_np(error)) {
    return name;
  }
  return "errno " + std::to_string(error);
}

// Whether this binary was built with a sanitizer that maps terabytes of shadow memory:
// mlockall(MCL_CURRENT) would try to make all of it resident.
constexpr bool kBuiltWithShadowSanitizer =
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
    true;
#else
    false;
#endif

RealtimeStep lock_memory() {
  RealtimeStep step;
  step.requested = true;
  if (kBuiltWithShadowSanitizer) {
    step.warning =
        "mlockall skipped: this build has a sanitizer whose shadow memory cannot be locked; "
        "pages may fault inside the loop";
    return step;
  }
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    step.ok = true;
    return step;
  }
  const int error = errno;
  step.warning = "mlockall(MCL_CURRENT | MCL_FUTURE) refused (" + errno_name(error) +
                 "): set LimitMEMLOCK=infinity (ulimit -l unlimited) or run as root; pages may fault "
                 "inside the loop";
  return step;
}

RealtimeStep set_fifo_priority(int priority) {
  RealtimeStep step;
  step.requested = true;
  sched_param param{};
  param.sched_priority = priority;
  const int error = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &param);
  if (error == 0) {
    step.ok = true;
    return step;
  }
  std::ostringstream out;
  out << "SCHED_FIFO priority " << priority << " refused (" << errno_name(error) << "): ";
  if (error == EPERM) {
    out << "run as root or set LimitRTPRIO (ulimit -r)";
  } else if (error == EINVAL) {
    out << "the priority must be in " << ::sched_get_priority_min(SCHED_FIFO) << ".."
        << ::sched_get_priority_max(SCHED_FIFO);
  } else {
    out << std::strerror(error);
  }
  out << "; the loop runs without real-time priority";
  step.warning = out.str();
  return step;
}

std::string online_cpus() {
  std::ifstream file("/sys/devices/system/cpu/online");
  std::string cpus;
  if (file && std::getline(file, cpus) && !cpus.empty()) {
    return cpus;
  }
  return "0-" + std::to_string(::sysconf(_SC_NPROCESSORS_ONLN) - 1);
}

std::string cpu_list(const std::vector<int>& cpus) {
  std::string text;
  for (const int cpu : cpus) {
    if (!text.empty()) {
      text += ',';
    }
    text += std::to_string(cpu);
  }
  return text;
}

RealtimeStep set_cpu_affinity(const std::vector<int>& cpus) {
  RealtimeStep step;
  step.requested = true;
  const std::string tail = ": this machine has online CPUs " + online_cpus() + "; the loop runs on any CPU";
  cpu_set_t set;
  CPU_ZERO(&set);
  for (const int cpu : cpus) {
    if (cpu < 0 || cpu >= CPU_SETSIZE) {
      step.warning = "CPU affinity " + cpu_list(cpus) + " refused (CPU " + std::to_string(cpu) +
                     " cannot exist)" + tail;
      return step;
    }
    CPU_SET(cpu, &set);
  }
  const int error = ::pthread_setaffinity_np(::pthread_self(), sizeof(set), &set);
  if (error == 0) {
    step.ok = true;
    return step;
  }
  step.warning = "CPU affinity " + cpu_list(cpus) + " refused (" + errno_name(error) + ")" + tail;
  return step;
}

// The bytes of stack between the caller's frame and the lowest usable address of this thread's
// stack; 0 when unknown.
std::size_t stack_left_bytes() {
  pthread_attr_t attr;
  if (::pthread_getattr_np(::pthread_self(), &attr) != 0) {
    return 0;
  }
  void* low = nullptr;
  std::size_t size = 0;
  const int error = ::pthread_attr_getstack(&attr, &low, &size);
  ::pthread_attr_destroy(&attr);
  if (error != 0) {
    return 0;
  }
  const volatile char here = 0;
  const auto here_address = reinterpret_cast<std::uintptr_t>(&here);
  const auto low_address = reinterpret_cast<std::uintptr_t>(low);
  return here_address > low_address ? here_address - low_address : 0;
}

// Touches `bytes` of stack below this frame, one write per page, from the top down (the order in
// which a growing main-thread stack must be extended). noinline: the alloca must be in a frame of
// its own, freed on return, and never merged into the caller's.
[[gnu::noinline]] void touch_stack(std::size_t bytes) {
  auto* area = static_cast<volatile unsigned char*>(alloca(bytes));
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  for (std::size_t offset = bytes; offset >= page; offset -= page) {
    area[offset - 1] = 0;
  }
  area[0] = 0;
}

RealtimeStep prefault_stack(std::size_t kib, std::size_t& done_kib) {
  RealtimeStep step;
  step.requested = true;
  const std::size_t left_kib = stack_left_bytes() / kBytesPerKib;
  const std::size_t usable_kib = left_kib > kStackMarginKib ? left_kib - kStackMarginKib : 0;
  done_kib = kib <= usable_kib ? kib : usable_kib;
  if (done_kib > 0) {
    touch_stack(done_kib * kBytesPerKib);
  }
  if (done_kib == kib) {
    step.ok = true;
    return step;
  }
  step.warning = "stack pre-fault of " + std::to_string(kib) + " KiB cut to " + std::to_string(done_kib) +
                 " KiB: only " + std::to_string(left_kib) +
                 " KiB of stack are left below the caller (ulimit -s, or the thread's stack size)";
  return step;
}

RealtimeStep set_timer_slack(long slack_ns) {
  RealtimeStep step;
  step.requested = true;
  if (::prctl(PR_SET_TIMERSLACK, static_cast<unsigned long>(slack_ns), 0, 0, 0) == 0) {
    step.ok = true;
    return step;
  }
  const int error = errno;
  step.warning = "timer slack of " + std::to_string(slack_ns) + " ns refused (" + errno_name(error) +
                 "); without SCHED_FIFO the loop may wake up to the default 50 us late";
  return step;
}

bool kernel_is_preempt_rt() {
  std::ifstream file("/sys/kernel/realtime");
  int flag = 0;
  return file && (file >> flag) && flag == 1;
}

}  // namespace

bool RealtimeReport::all_ok() const {
  for (const RealtimeStep* step : {&memory_lock, &fifo_priority, &cpu_affinity, &stack_prefault, &timer_slack}) {
    if (step->requested && !step->ok) {
      return false;
    }
  }
  return true;
}

std::vector<std::string> RealtimeReport::warnings() const {
  std::vector<std::string> sentences;
  for (const RealtimeStep* step : {&memory_lock, &fifo_priority, &cpu_affinity, &stack_prefault, &timer_slack}) {
    if (step->requested && !step->ok) {
      sentences.push_back(step->warning);
    }
  }
  return sentences;
}

std::string RealtimeReport::summary() const {
  std::string text = "real-time set-up:";
  const auto add = [&text](const std::string& part) { text += (text.back() == ':' ? " " : ", ") + part; };
  if (memory_lock.requested) {
    add(memory_lock.ok ? "memory locked" : "memory NOT locked");
  }
  if (fifo_priority.requested) {
    add((fifo_priority.ok ? "SCHED_FIFO " : "SCHED_FIFO refused ") + std::to_string(priority));
  }
  if (cpu_affinity.requested) {
    add((cpu_affinity.ok ? "CPUs " : "CPUs refused ") + cpus);
  }
  if (stack_prefault.requested) {
    add("stack " + std::to_string(stack_prefaulted_kib) + " KiB pre-faulted");
  }
  if (timer_slack.requested) {
    add(timer_slack.ok ? "timer slack " + std::to_string(timer_slack_ns) + " ns"
                       : "timer slack refused " + std::to_string(timer_slack_ns) + " ns");
  }
  if (text.back() == ':') {
    add("nothing requested");
  }
  text += kernel_preempt_rt ? "; kernel PREEMPT_RT" : "; kernel not PREEMPT_RT";
  return text;
}

RealtimeReport apply_realtime_setup(const RealtimeOptions& options) {
  RealtimeReport report;
  report.kernel_preempt_rt = kernel_is_preempt_rt();
  // Affinity first: the pages that mlockall and the pre-fault touch are then allocated on the
  // loop's own NUMA node.
  report.priority = options.fifo_priority.value_or(0);
  report.cpus = cpu_list(options.cpus);
  if (!options.cpus.empty()) {
    report.cpu_affinity = set_cpu_affinity(options.cpus);
  }
  if (options.lock_memory) {
    report.memory_lock = lock_memory();
  }
  if (options.prefault_stack_kib > 0) {
    report.stack_prefault = prefault_stack(options.prefault_stack_kib, report.stack_prefaulted_kib);
  }
  if (options.fifo_priority) {
    report.fifo_priority = set_fifo_priority(*options.fifo_priority);
  }
  if (options.timer_slack_ns) {
    report.timer_slack_ns = *options.timer_slack_ns;
    report.timer_slack = set_timer_slack(*options.timer_slack_ns);
  }
  return report;
}

}  // namespace legbench::timing
