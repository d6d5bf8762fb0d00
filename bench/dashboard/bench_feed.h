#pragma once
// BenchFeed: the dashboard's client of `legbench serve` (bench/service/service_dds.h, the client's
// side): a thread of its own takes the benches' BenchStatus and the RunReply answers as they arrive and
// hands them on, never waiting for the consumer (a slow browser cannot hold up the service's writers);
// requests and cancels are written from whichever thread calls submit() / cancel().

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include <legbench/bench/service/service_messages.h>
#include <legbench/bench/telemetry/security_identity.h>

namespace legbench::service {
class ServiceDds;
}

namespace legbench::dashboard {

class BenchFeed {
 public:
  using StatusSink = std::function<void(service::BenchStatusMessage)>;
  using ReplySink = std::function<void(service::RunReplyMessage)>;
  // TelemetryError when the participant cannot be made.
  // `security`: the dashboard's identity; a viewer only reads (submit and cancel then say so).
  BenchFeed(std::uint32_t domain, const std::optional<telemetry::SecurityIdentity>& security, StatusSink status,
            ReplySink reply);
  BenchFeed(const BenchFeed&) = delete;
  BenchFeed& operator=(const BenchFeed&) = delete;
  ~BenchFeed();

  // Thread-safe (Cyclone's writers are). false: not written, Cyclone's reason in `error`.
  bool submit(const service::RunRequestMessage& request, std::string* error);
  bool cancel(const service::RunCancelMessage& cancel, std::string* error);

 private:
  bool viewer_;  // before dds_: it picks the side
  void run();

  std::unique_ptr<service::ServiceDds> dds_;
  StatusSink status_;
  ReplySink reply_;
  std::atomic<bool> done_{false};
  std::thread thread_;
};

}  // namespace legbench::dashboard
