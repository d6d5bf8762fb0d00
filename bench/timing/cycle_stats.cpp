#include <legbench/bench/timing/cycle_stats.h>

#include <cstdio>

namespace legbench::timing {

namespace {

constexpr double kNanosecondsPerMicrosecond = 1000.0;
constexpr auto kRelaxed = std::memory_order_relaxed;

double to_us(std::int64_t ns) { return static_cast<double>(ns) / kNanosecondsPerMicrosecond; }

void add_relaxed(std::atomic<std::uint64_t>& counter, std::uint64_t amount) {
  counter.store(counter.load(kRelaxed) + amount, kRelaxed);
}

}  // namespace

LatencySummary summarize(const LatencySnapshot& histogram) {
  LatencySummary summary;
  summary.p50_us = to_us(histogram.percentile_ns(50.0));
  summary.p99_us = to_us(histogram.percentile_ns(99.0));
  summary.p999_us = to_us(histogram.percentile_ns(99.9));
  summary.max_us = to_us(histogram.max_ns());
  return summary;
}

std::string describe(const CycleSummary& s) {
  char text[400];
  std::snprintf(text, sizeof(text),
                "%llu cycles; wake-up latency p50 %.1f us, p99 %.1f us, p99.9 %.1f us, max %.1f us; "
                "compute p50 %.1f us, p99 %.1f us, p99.9 %.1f us, max %.1f us; overruns %llu "
                "(longest streak %llu, missed periods %llu)",
                static_cast<unsigned long long>(s.cycles), s.wakeup_latency.p50_us, s.wakeup_latency.p99_us,
                s.wakeup_latency.p999_us, s.wakeup_latency.max_us, s.compute_time.p50_us, s.compute_time.p99_us,
                s.compute_time.p999_us, s.compute_time.max_us, static_cast<unsigned long long>(s.overruns),
                static_cast<unsigned long long>(s.longest_overruns_in_a_row),
                static_cast<unsigned long long>(s.missed_periods));
  return text;
}

void CycleStats::record(const CycleTiming& timing) noexcept {
  wakeup_latency_.record(timing.latency_ns);
  // The clock's first cycle has no predecessor whose compute time could be known.
  if (timing.cycle > 0) {
    compute_time_.record(timing.previous_compute_ns);
  }
  if (timing.overrun) {
    add_relaxed(overruns_, 1);
    add_relaxed(missed_periods_, timing.missed_periods);
    const std::uint64_t streak = streak_.load(kRelaxed) + 1;
    streak_.store(streak, kRelaxed);
    if (streak > longest_streak_.load(kRelaxed)) {
      longest_streak_.store(streak, kRelaxed);
    }
  } else {
    streak_.store(0, kRelaxed);
  }
}

void CycleStats::reset() noexcept {
  wakeup_latency_.reset();
  compute_time_.reset();
  overruns_.store(0, kRelaxed);
  missed_periods_.store(0, kRelaxed);
  streak_.store(0, kRelaxed);
  longest_streak_.store(0, kRelaxed);
}

CycleStatsReader::CycleStatsReader()
    : wakeup_latency_(std::make_unique<LatencySnapshot>()), compute_time_(std::make_unique<LatencySnapshot>()) {}

bool CycleStatsReader::read(const CycleStats& stats, CycleSummary& out) {
  if (!stats.wakeup_latency_.read(*wakeup_latency_) || !stats.compute_time_.read(*compute_time_)) {
    return false;
  }
  out.cycles = wakeup_latency_->count();
  out.wakeup_latency = summarize(*wakeup_latency_);
  out.compute_time = summarize(*compute_time_);
  out.overruns = stats.overruns_.load(kRelaxed);
  out.missed_periods = stats.missed_periods_.load(kRelaxed);
  out.overruns_in_a_row = stats.streak_.load(kRelaxed);
  out.longest_overruns_in_a_row = stats.longest_streak_.load(kRelaxed);
  return true;
}

}  // namespace legbench::timing
