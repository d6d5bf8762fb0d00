// BenchFeed: see bench_feed.h.

#include <legbench/bench/dashboard/bench_feed.h>

#include <chrono>

#include <legbench/bench/service/service_dds.h>

namespace legbench::dashboard {

namespace {
// How often the thread looks for status and replies: BenchStatus comes at 1 Hz and on changes, so this
// is well below what a person notices, and costs nothing between.
constexpr auto kPollPeriod = std::chrono::milliseconds(50);
}  // namespace

BenchFeed::BenchFeed(std::uint32_t domain, const std::optional<telemetry::SecurityIdentity>& security, StatusSink status,
                     ReplySink reply)
    : viewer_(security && security->role == "viewer"),
      dds_(std::make_unique<service::ServiceDds>(viewer_ ? service::Side::observer : service::Side::client, domain, security)),
      status_(std::move(status)), reply_(std::move(reply)) {
  thread_ = std::thread([this] { run(); });
}

BenchFeed::~BenchFeed() {
  done_.store(true);
  thread_.join();
}

bool BenchFeed::submit(const service::RunRequestMessage& request, std::string* error) {
  if (viewer_) {
    if (error != nullptr) *error = "not permitted: the dashboard's DDS identity is the lab's viewer (--role operator)";
    return false;
  }
  return dds_->write(request, error);
}

bool BenchFeed::cancel(const service::RunCancelMessage& cancel, std::string* error) {
  if (viewer_) {
    if (error != nullptr) *error = "not permitted: the dashboard's DDS identity is the lab's viewer (--role operator)";
    return false;
  }
  return dds_->write(cancel, error);
}

void BenchFeed::run() {
  while (!done_.load()) {
    for (service::BenchStatusMessage& status : dds_->take_status()) status_(std::move(status));
    for (service::RunReplyMessage& reply : dds_->take_replies()) {
      // Its last reply: the request is not kept in this long-lived writer's history (service_dds.h).
      if (reply.kind == service::ReplyKind::finished || reply.kind == service::ReplyKind::refused) {
        dds_->forget_request(reply.request_id);
      }
      reply_(std::move(reply));
    }
    dds_->take_progress();  // the runs' progress comes to the page through DdsFeed, as for any run
    std::this_thread::sleep_for(kPollPeriod);
  }
}

}  // namespace legbench::dashboard
