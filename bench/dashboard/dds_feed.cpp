// DdsFeed: see dds_feed.h.

#include <legbench/bench/dashboard/dds_feed.h>

#include <chrono>

namespace legbench::dashboard {

namespace {
// How long the thread collects before it hands a batch on and looks at the daemons and done_ again.
constexpr auto kWakeUp = std::chrono::milliseconds(20);
}  // namespace

DdsFeed::DdsFeed(std::uint32_t domain, Deliver deliver, Daemons daemons,
                 std::optional<telemetry::SecurityIdentity> security)
    : recorder_({.domain_id = domain, .run_id = "", .security = std::move(security)}), deliver_(std::move(deliver)), daemons_(std::move(daemons)) {
  thread_ = std::thread([this] { run(); });
}

DdsFeed::~DdsFeed() {
  done_.store(true);
  thread_.join();
}

void DdsFeed::run() {
  std::size_t daemons = static_cast<std::size_t>(-1);
  while (!done_.load()) {
    // Collects for kWakeUp (the predicate never ends it early): one batch per period, not one per
    // sample, for the server's thread.
    recorder_.wait_until([](const telemetry::DdsRecorder&) { return false; }, kWakeUp);
    telemetry::ReceivedBatch batch = recorder_.take_batch();
    if (!batch.empty()) deliver_(std::move(batch));
    const std::size_t now = recorder_.matched_writers(telemetry::Topic::run_status);
    if (now != daemons) daemons_(daemons = now);
  }
}

}  // namespace legbench::dashboard
