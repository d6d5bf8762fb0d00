// The real-time set-up returns a report both ways: as root every step works here (the policy,
// priority and affinity are then read back from the kernel); an impossible priority or CPU, or a
// process without the rights (a child that drops root), gets the warning sentence and runs on.
// Each test applies the set-up in a thread of its own, so the policy and affinity die with it and
// the rest of the suite runs normally; munlockall() undoes the process-wide lock.

#include <legbench/bench/timing/realtime_setup.h>

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>

namespace legbench::timing {
namespace {

constexpr bool kBuiltWithShadowSanitizer =
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
    true;
#else
    false;
#endif

struct ThreadOutcome {
  RealtimeReport report;
  int policy = -1;
  int priority = -1;
  int cpu_count = -1;
  bool on_cpu0 = false;
};

ThreadOutcome apply_in_thread(const RealtimeOptions& options) {
  ThreadOutcome outcome;
  std::thread thread([&] {
    outcome.report = apply_realtime_setup(options);
    sched_param param{};
    ::pthread_getschedparam(::pthread_self(), &outcome.policy, &param);
    outcome.priority = param.sched_priority;
    cpu_set_t set;
    CPU_ZERO(&set);
    if (::pthread_getaffinity_np(::pthread_self(), sizeof(set), &set) == 0) {
      outcome.cpu_count = CPU_COUNT(&set);
      outcome.on_cpu0 = CPU_ISSET(0, &set);
    }
  });
  thread.join();
  ::munlockall();
  return outcome;
}

// VmLck of /proc/self/status, in kB.
long locked_kib() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmLck:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

TEST(RealtimeSetup, AsRootEveryStepWorks) {
  if (::geteuid() != 0) GTEST_SKIP() << "not root: the refusal tests cover this machine";
  RealtimeOptions options;
  options.fifo_priority = 10;  // low: it is a test thread that then ends
  options.cpus = {0};
  options.prefault_stack_kib = 256;
  options.lock_memory = !kBuiltWithShadowSanitizer;
  long locked_during = -1;
  long slack_during = -1;
  ThreadOutcome outcome;
  std::thread thread([&] {
    outcome.report = apply_realtime_setup(options);
    locked_during = locked_kib();
    slack_during = ::prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0);
    sched_param param{};
    ::pthread_getschedparam(::pthread_self(), &outcome.policy, &param);
    outcome.priority = param.sched_priority;
    cpu_set_t set;
    CPU_ZERO(&set);
    ::pthread_getaffinity_np(::pthread_self(), sizeof(set), &set);
    outcome.cpu_count = CPU_COUNT(&set);
    outcome.on_cpu0 = CPU_ISSET(0, &set);
  });
  thread.join();
  ::munlockall();

  const RealtimeReport& report = outcome.report;
  EXPECT_TRUE(report.all_ok()) << report.summary();
  EXPECT_TRUE(report.warnings().empty());
  EXPECT_EQ(outcome.policy, SCHED_FIFO);
  EXPECT_EQ(outcome.priority, 10);
  EXPECT_EQ(outcome.cpu_count, 1);
  EXPECT_TRUE(outcome.on_cpu0);
  EXPECT_EQ(report.stack_prefaulted_kib, 256U);
  EXPECT_TRUE(report.timer_slack.ok);
  EXPECT_LE(slack_during, 1);  // 0: newer kernels give a SCHED_FIFO thread no slack at all
  if (options.lock_memory) {
    EXPECT_TRUE(report.memory_lock.ok);
    EXPECT_GT(locked_during, 0) << "VmLck should show locked memory after mlockall";
  }
  EXPECT_NE(report.summary().find("SCHED_FIFO 10"), std::string::npos) << report.summary();
  EXPECT_NE(report.summary().find("CPUs 0"), std::string::npos) << report.summary();
  EXPECT_NE(report.summary().find("stack 256 KiB pre-faulted, timer slack 1 ns; kernel"), std::string::npos)
      << report.summary();
}

TEST(RealtimeSetup, AnImpossiblePriorityIsRefusedWithASentenceAndTheThreadRunsOn) {
  RealtimeOptions options;
  options.lock_memory = false;
  options.prefault_stack_kib = 0;
  options.fifo_priority = 200;
  const ThreadOutcome outcome = apply_in_thread(options);
  const RealtimeReport& report = outcome.report;
  EXPECT_FALSE(report.all_ok());
  EXPECT_TRUE(report.fifo_priority.requested);
  EXPECT_FALSE(report.fifo_priority.ok);
  ASSERT_EQ(report.warnings().size(), 1U);
  // As root the kernel says EINVAL (out of range); without CAP_SYS_NICE it may say EPERM first.
  EXPECT_TRUE(report.warnings()[0] ==
                  "SCHED_FIFO priority 200 refused (EINVAL): the priority must be in 1..99; the loop runs "
                  "without real-time priority" ||
              report.warnings()[0].rfind("SCHED_FIFO priority 200 refused (EPERM)", 0) == 0)
      << report.warnings()[0];
  EXPECT_EQ(outcome.policy, SCHED_OTHER);
  EXPECT_FALSE(report.memory_lock.requested);
  EXPECT_NE(report.summary().find("SCHED_FIFO refused 200"), std::string::npos) << report.summary();
}

TEST(RealtimeSetup, AnAbsentCpuIsRefusedWithASentenceAndTheAffinityIsKept) {
  RealtimeOptions options;
  options.lock_memory = false;
  options.prefault_stack_kib = 0;
  options.fifo_priority.reset();
  options.cpus = {1000};
  const ThreadOutcome outcome = apply_in_thread(options);
  ASSERT_EQ(outcome.report.warnings().size(), 1U);
  const std::string warning = outcome.report.warnings()[0];
  EXPECT_EQ(warning.rfind("CPU affinity 1000 refused (EINVAL): this machine has online CPUs ", 0), 0U) << warning;
  EXPECT_NE(warning.find("; the loop runs on any CPU"), std::string::npos) << warning;
  EXPECT_EQ(outcome.cpu_count, static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN)));
}

TEST(RealtimeSetup, ACpuThatCannotExistIsRefusedBeforeAsking) {
  RealtimeOptions options;
  options.lock_memory = false;
  options.prefault_stack_kib = 0;
  options.fifo_priority.reset();
  options.cpus = {0, -3};
  const ThreadOutcome outcome = apply_in_thread(options);
  ASSERT_EQ(outcome.report.warnings().size(), 1U);
  EXPECT_EQ(outcome.report.warnings()[0].rfind("CPU affinity 0,-3 refused (CPU -3 cannot exist)", 0), 0U)
      << outcome.report.warnings()[0];
}

TEST(RealtimeSetup, AStackPrefaultLargerThanTheStackIsCutAndSaysSo) {
  RealtimeOptions options;
  options.lock_memory = false;
  options.fifo_priority.reset();
  options.prefault_stack_kib = 1024 * 1024;  // 1 GiB: more than any thread's stack here
  const ThreadOutcome outcome = apply_in_thread(options);
  const RealtimeReport& report = outcome.report;
  EXPECT_FALSE(report.stack_prefault.ok);
  EXPECT_LT(report.stack_prefaulted_kib, options.prefault_stack_kib);
  EXPECT_GT(report.stack_prefaulted_kib, 0U);  // what there was, was touched
  EXPECT_EQ(report.stack_prefault.warning.rfind("stack pre-fault of 1048576 KiB cut to ", 0), 0U)
      << report.stack_prefault.warning;
}

TEST(RealtimeSetup, TimerSlackOfANormalThreadIsSet) {
  RealtimeOptions options;
  options.lock_memory = false;
  options.fifo_priority.reset();
  options.prefault_stack_kib = 0;
  options.timer_slack_ns = 12'345;  // a value no environment sets by itself
  long after = -1;
  RealtimeReport report;
  std::thread thread([&] {
    report = apply_realtime_setup(options);
    after = ::prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0);
  });
  thread.join();
  EXPECT_TRUE(report.timer_slack.ok);
  EXPECT_EQ(after, 12'345);
  EXPECT_NE(report.summary().find("timer slack 12345 ns"), std::string::npos) << report.summary();
}

TEST(RealtimeSetup, NothingRequestedIsAllOk) {
  RealtimeOptions options;
  options.timer_slack_ns.reset();
  options.lock_memory = false;
  options.fifo_priority.reset();
  options.prefault_stack_kib = 0;
  const ThreadOutcome outcome = apply_in_thread(options);
  EXPECT_TRUE(outcome.report.all_ok());
  EXPECT_EQ(outcome.report.summary().rfind("real-time set-up: nothing requested; kernel ", 0), 0U)
      << outcome.report.summary();
}

// Without the rights: a child process that gives up root (and with it CAP_SYS_NICE and CAP_IPC_LOCK)
// with no real-time and no locked-memory allowance, as a user service without LimitRTPRIO /
// LimitMEMLOCK would run. Every step is refused, with its sentence, and the set-up returns.
void apply_without_rights_and_print() {
  const rlimit none{0, 0};
  if (::setrlimit(RLIMIT_RTPRIO, &none) != 0 || ::setrlimit(RLIMIT_MEMLOCK, &none) != 0 ||
      ::setgid(65534) != 0 || ::setuid(65534) != 0) {
    std::fprintf(stderr, "could not drop the rights\n");
    std::_Exit(2);
  }
  RealtimeOptions options;
  options.fifo_priority = 80;
  options.prefault_stack_kib = 64;
  options.lock_memory = !kBuiltWithShadowSanitizer;
  const RealtimeReport report = apply_realtime_setup(options);
  for (const std::string& warning : report.warnings()) std::fprintf(stderr, "%s\n", warning.c_str());
  std::fprintf(stderr, "%s\n", report.summary().c_str());
  std::_Exit(report.stack_prefault.ok ? 0 : 1);
}

TEST(RealtimeSetupDeathTest, WithoutTheRightsEveryStepWarnsAndTheSetupReturns) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to drop it; the refusal paths are covered above";
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(apply_without_rights_and_print(), testing::ExitedWithCode(0),
              "SCHED_FIFO priority 80 refused \\(EPERM\\): run as root or set LimitRTPRIO \\(ulimit -r\\); "
              "the loop runs without real-time priority");
  if (!kBuiltWithShadowSanitizer) {
    EXPECT_EXIT(apply_without_rights_and_print(), testing::ExitedWithCode(0),
                "mlockall\\(MCL_CURRENT \\| MCL_FUTURE\\) refused \\(EPERM\\): set LimitMEMLOCK=infinity");
  }
  EXPECT_EXIT(apply_without_rights_and_print(), testing::ExitedWithCode(0),
              "SCHED_FIFO refused 80, stack 64 KiB pre-faulted, timer slack 1 ns; kernel (not )?PREEMPT_RT");
}

}  // namespace
}  // namespace legbench::timing
