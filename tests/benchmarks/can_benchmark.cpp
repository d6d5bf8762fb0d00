// The CAN layer's costs: frames per second through the virtual hub between two clients (pacing off,
// as in CI), one frame's round trip through it, and encoding / decoding candump lines (what a
// recorder pays per frame).

#include <benchmark/benchmark.h>
#include <poll.h>

#include <array>
#include <string>
#include <vector>

#include <legbench/drivers/can/candump_log.h>
#include <legbench/drivers/can/virtual_bus.h>
#include <legbench/drivers/can/virtual_hub.h>

namespace {

using legbench::can::CanFrame;
using legbench::can::IdFormat;
using legbench::can::SendStatus;
using legbench::can::VirtualBus;
using legbench::can::VirtualHub;
using legbench::can::VirtualHubOptions;
using namespace std::chrono_literals;

VirtualHubOptions unpaced_hub(const char* tag) {
  VirtualHubOptions options;
  options.socket_path = "/tmp/lb-bench-" + std::string(tag) + "-" + std::to_string(::getpid()) + ".sock";
  options.pacing = false;
  return options;
}

CanFrame pdo_like_frame(std::uint32_t index) {
  return CanFrame::data(0x181, IdFormat::standard,
                        {static_cast<std::uint8_t>(index), static_cast<std::uint8_t>(index >> 8), 0x10, 0x20, 0x30,
                         0x40, 0x50, 0x60});
}

// Streaming: the sender keeps up to `window` frames in flight; one thread sends and receives.
void BM_HubThroughput(benchmark::State& state) {
  const auto window = static_cast<std::uint64_t>(state.range(0));
  VirtualHub hub(unpaced_hub("throughput"));
  hub.start();
  VirtualBus sender(hub.socket_path());
  VirtualBus receiver(hub.socket_path());
  constexpr std::uint64_t kFramesPerIteration = 4096;
  CanFrame frame;
  for (auto _ : state) {
    std::uint64_t sent = 0;
    std::uint64_t received = 0;
    while (received < kFramesPerIteration) {
      while (sent < kFramesPerIteration && sent - received < window) {
        if (sender.send(pdo_like_frame(static_cast<std::uint32_t>(sent))).status == SendStatus::would_block) break;
        ++sent;
      }
      if (receiver.receive(frame, 0ns).ok()) {
        ++received;
        continue;
      }
      pollfd ready{receiver.poll_fd(), POLLIN, 0};
      ::poll(&ready, 1, 1000);
    }
    benchmark::DoNotOptimize(frame);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kFramesPerIteration));
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * kFramesPerIteration), benchmark::Counter::kIsRate);
  const auto stats = hub.stop();
  state.counters["dropped"] = static_cast<double>(stats.dropped_slow_receiver);
}
BENCHMARK(BM_HubThroughput)->Arg(64)->Arg(1024)->UseRealTime()->Unit(benchmark::kMillisecond);

// One frame out and back in before the next: the hub's latency, as a lockstep SYNC exchange sees it.
void BM_HubRoundTrip(benchmark::State& state) {
  VirtualHub hub(unpaced_hub("roundtrip"));
  hub.start();
  VirtualBus sender(hub.socket_path());
  VirtualBus receiver(hub.socket_path());
  CanFrame frame;
  std::uint32_t index = 0;
  for (auto _ : state) {
    sender.send(pdo_like_frame(index++));
    receiver.receive(frame, 1s);
    benchmark::DoNotOptimize(frame);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_HubRoundTrip)->UseRealTime()->Unit(benchmark::kMicrosecond);

void BM_CandumpFormat(benchmark::State& state) {
  std::vector<std::uint8_t> payload(static_cast<std::size_t>(state.range(0)), 0xA5);
  CanFrame frame = payload.size() <= 8 ? CanFrame::data(0x181, IdFormat::standard, payload)
                                       : CanFrame::fd(0x181, IdFormat::standard, payload, {.bit_rate_switch = true});
  frame.set_timestamp(std::chrono::seconds(1'700'000'000) + std::chrono::microseconds(123'456));
  std::array<char, legbench::can::kCandumpLineCapacity> line;
  for (auto _ : state) {
    benchmark::DoNotOptimize(legbench::can::format_candump_line(frame, "can0", line));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CandumpFormat)->Arg(8)->Arg(64);

void BM_CandumpParse(benchmark::State& state) {
  std::vector<std::uint8_t> payload(static_cast<std::size_t>(state.range(0)), 0xA5);
  CanFrame frame = payload.size() <= 8 ? CanFrame::data(0x181, IdFormat::standard, payload)
                                       : CanFrame::fd(0x181, IdFormat::standard, payload, {.bit_rate_switch = true});
  frame.set_timestamp(std::chrono::seconds(1'700'000'000));
  const std::string line = legbench::can::format_candump_line({"can0", frame});
  for (auto _ : state) {
    benchmark::DoNotOptimize(legbench::can::parse_candump_line(line));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CandumpParse)->Arg(8)->Arg(64);

}  // namespace
