#pragma once
// ServiceDds: one DDS participant with the service's four topics — the service's side (reads RunRequest
// and RunCancel, writes RunReply and BenchStatus) or a client's (the other way round). All four are
// reliable and transient-local: a request written before the service has discovered the client still
// reaches it, and a client that starts late still gets the bench's status and its request's replies.
// The header keeps Cyclone out of the files that include it. Setup failures: telemetry::TelemetryError.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <legbench/bench/service/service_messages.h>
#include <legbench/bench/telemetry/security_identity.h>

namespace legbench::service {

// service: reads requests, writes replies and status. client: writes requests (operator, ci), reads
// replies, status and progress. observer: reads status only (a viewer may write nothing).
enum class Side : std::uint8_t { service, client, observer };

class ServiceDds {
 public:
  // `security`: the participant is secured as that identity (telemetry/dds_security.h); a topic its
  // permissions refuse is a telemetry::TelemetryError naming it ("Not Allowed By Security").
  ServiceDds(Side side, std::uint32_t domain, const std::optional<telemetry::SecurityIdentity>& security = std::nullopt);
  ~ServiceDds();
  ServiceDds(const ServiceDds&) = delete;
  ServiceDds& operator=(const ServiceDds&) = delete;

  // The client's side. false: the write failed (Cyclone's reason in `error`).
  bool write(const RunRequestMessage& request, std::string* error = nullptr);
  bool write(const RunCancelMessage& cancel, std::string* error = nullptr);
  std::vector<RunReplyMessage> take_replies();
  std::vector<BenchStatusMessage> take_status();
  // A request whose last reply has come (finished, refused): its RunRequest and RunCancel instances
  // are unregistered, so that a long-lived client (the dashboard) keeps no history of them and a
  // service started later, which does not know the id, is not handed the request again to run.
  void forget_request(const std::string& request_id);
  // The runs' progress (the telemetry topic legbench/RunStatus): run id, phase, 0..1.
  struct RunProgressMessage {
    std::string run_id;
    std::string phase;
    double progress = 0.0;
    std::uint32_t cycle = 0, cycles = 0;
  };
  std::vector<RunProgressMessage> take_progress();
  // Whether a service's RunReply writer is matched now, and whether one ever was.
  bool service_matched() const;
  bool service_ever_matched() const { return ever_matched_; }

  // The service's side.
  bool write(const RunReplyMessage& reply);
  bool write(const BenchStatusMessage& status);
  // The replies to a request are kept for late readers until it is forgotten (the service keeps the
  // last kRememberedRequests finished ones).
  void forget(const std::string& request_id);
  // An Event (the telemetry topic legbench/Event) of the bench between runs, under run id `run_id`.
  bool write_event(const std::string& run_id, bool fault, const std::string& source, std::uint32_t code,
                   const std::string& text);
  std::vector<RunRequestMessage> take_requests();
  std::vector<RunCancelMessage> take_cancels();

 private:
  struct Entities;
  std::unique_ptr<Entities> entities_;
  mutable bool ever_matched_ = false;
};

inline constexpr std::size_t kRememberedRequests = 32;

}  // namespace legbench::service
