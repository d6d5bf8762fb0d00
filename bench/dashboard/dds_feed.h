#pragma once
// DdsFeed: the dashboard's DDS subscriber, an ordinary Cyclone participant on the domain (every
// legbench topic, the recorder's QoS: reliable, keep-all, transient-local for the status topics, so
// a dashboard started in the middle of a run gets its RunInfo, latest RunStatus and events). A
// thread of its own takes what arrives and hands it on in batches, never waiting for the consumer:
// a slow browser cannot hold up the subscriber, and so cannot hold up a daemon's writer.

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <thread>

#include <legbench/bench/telemetry/dds_recorder.h>

namespace legbench::dashboard {

class DdsFeed {
 public:
  using Deliver = std::function<void(telemetry::ReceivedBatch)>;
  using Daemons = std::function<void(std::size_t)>;
  // TelemetryError when the participant cannot be made. `security`: the participant is secured as
  // that role (bench/telemetry/dds_security.h); none: a plain one.
  DdsFeed(std::uint32_t domain, Deliver deliver, Daemons daemons,
          std::optional<telemetry::SecurityIdentity> security = std::nullopt);
  DdsFeed(const DdsFeed&) = delete;
  DdsFeed& operator=(const DdsFeed&) = delete;
  ~DdsFeed();

 private:
  void run();

  telemetry::DdsRecorder recorder_;
  Deliver deliver_;
  Daemons daemons_;
  std::atomic<bool> done_{false};
  std::thread thread_;
};

}  // namespace legbench::dashboard
