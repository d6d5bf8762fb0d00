#include <legbench/bench/commands/cyclictest_run.h>

#include <algorithm>
#include <charconv>
#include <stdexcept>

namespace legbench::commands {

namespace {

constexpr std::int64_t kNanosecondsPerMicrosecond = 1000;
constexpr std::int64_t kHistogramPeriods = 10;
constexpr std::int64_t kMinHistogramLimitUs = 10'000;
constexpr std::int64_t kMaxHistogramLimitUs = 100'000;

std::string_view trim(std::string_view text) {
  const auto start = text.find_first_not_of(" \t\r");
  if (start == std::string_view::npos) return {};
  const auto end = text.find_last_not_of(" \t\r");
  return text.substr(start, end - start + 1);
}

std::optional<std::uint64_t> number(std::string_view text) {
  text = trim(text);
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

// The number after "# <key>:" on a summary line, if the line is that one.
std::optional<std::uint64_t> summary_value(std::string_view line, std::string_view key) {
  const std::string prefix = "# " + std::string(key) + ":";
  if (line.substr(0, prefix.size()) != prefix) return std::nullopt;
  return number(line.substr(prefix.size()));
}

}  // namespace

std::int64_t cyclictest_histogram_limit_us(std::chrono::microseconds interval) {
  return std::clamp<std::int64_t>(kHistogramPeriods * interval.count(), kMinHistogramLimitUs, kMaxHistogramLimitUs);
}

std::vector<std::string> cyclictest_arguments(const CyclictestSettings& settings) {
  std::vector<std::string> argv = {kCyclictestProgram};
  if (settings.lock_memory) argv.push_back("-m");
  argv.insert(argv.end(), {"-p", std::to_string(settings.fifo_priority)});
  argv.insert(argv.end(), {"-i", std::to_string(settings.interval.count())});
  argv.insert(argv.end(), {"-l", std::to_string(settings.loops)});
  if (settings.cpu) argv.insert(argv.end(), {"-a", std::to_string(*settings.cpu)});
  argv.insert(argv.end(), {"-q", "-h", std::to_string(cyclictest_histogram_limit_us(settings.interval))});
  return argv;
}

CyclictestResult parse_cyclictest_output(std::string_view output) {
  CyclictestResult result;
  std::optional<std::uint64_t> max_us;
  std::optional<std::uint64_t> overflows;
  bool in_histogram = false;
  while (!output.empty()) {
    const auto newline = output.find('\n');
    const std::string_view line = trim(output.substr(0, newline));
    output.remove_prefix(newline == std::string_view::npos ? output.size() : newline + 1);
    if (line == "# Histogram") {
      in_histogram = true;
      continue;
    }
    if (const auto value = summary_value(line, "Max Latencies")) max_us = value;
    if (const auto value = summary_value(line, "Histogram Overflows")) overflows = value;
    if (!in_histogram || line.empty() || line.front() == '#') continue;
    // "<latency us> <count>" (one count column per thread; one thread here).
    const auto space = line.find_first_of(" \t");
    const auto latency_us = number(line.substr(0, space));
    const auto count = space == std::string_view::npos ? std::nullopt : number(line.substr(space));
    if (!latency_us || !count) continue;
    for (std::uint64_t i = 0; i < *count; ++i) {
      result.latency->record(static_cast<std::int64_t>(*latency_us) * kNanosecondsPerMicrosecond);
    }
  }
  if (!in_histogram || !max_us) {
    throw std::runtime_error("cyclictest printed no histogram (no \"# Histogram\" and \"# Max Latencies\" lines)");
  }
  result.overflows = overflows.value_or(0);
  for (std::uint64_t i = 0; i < result.overflows; ++i) {
    result.latency->record(static_cast<std::int64_t>(*max_us) * kNanosecondsPerMicrosecond);
  }
  return result;
}

}  // namespace legbench::commands
