// DdsPublisher: see dds_publisher.h; the QoS are dds_topics.h's.

#include <legbench/bench/telemetry/dds_publisher.h>

#include <algorithm>
#include <memory>
#include <string_view>
#include <type_traits>
#include <variant>

#include <legbench/bench/telemetry/cyclone_config.h>
#include <legbench/bench/telemetry/dds_conversion.h>
#include <legbench/bench/telemetry/dds_entities.h>
#include <legbench/bench/telemetry/dds_security.h>

namespace legbench::telemetry {
namespace {

using QosPtr = std::unique_ptr<dds_qos_t, decltype(&dds_delete_qos)>;

// The writer thread takes at most this many samples from each ring before looking at the other, so
// a flood of loop samples cannot hold back an Event or a RunStatus for long.
constexpr std::size_t kBatch = 256;

// Waits on a status of `entity` (in slices, re-reading the condition) until `done()` or timeout.
template <typename Done>
bool wait_for_status(dds_entity_t entity, std::uint32_t status_mask, std::chrono::nanoseconds timeout, Done done) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const DdsEntity waitset(dds_create_waitset(dds_get_participant(entity)));
  if (waitset.get() < 0) return done();
  dds_set_status_mask(entity, status_mask);
  dds_waitset_attach(waitset.get(), entity, entity);
  while (!done()) {
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::nanoseconds::zero()) return false;
    // Slices of 10 ms: a status change between the check and the wait is seen at the next slice.
    dds_waitset_wait(waitset.get(), nullptr, 0, std::min<dds_duration_t>(left.count(), DDS_MSECS(10)));
  }
  dds_waitset_detach(waitset.get(), entity);
  return true;
}

}  // namespace

struct DdsPublisher::Dds {
  DdsEntity participant;
  std::array<dds_entity_t, kTopicCount> writers{};  // children of the participant
};

DdsPublisher::DdsPublisher(TelemetryQueue& queue, DdsPublisherOptions options)
    : queue_(queue), options_(std::move(options)), dds_(std::make_unique<Dds>()) {
  if (options_.run_id.empty()) throw TelemetryError("DdsPublisher: the run id must not be empty");
  ensure_cyclone_config();
  dds_->participant = DdsEntity(make_participant(options_.domain_id, options_.security));
  for (std::size_t i = 0; i < kTopicCount; ++i) {
    const Topic topic = static_cast<Topic>(i);
    const dds_entity_t dds_topic = create_topic(dds_->participant.get(), topic);
    const QosPtr qos(make_writer_qos(topic), &dds_delete_qos);
    dds_->writers[i] = check_entity(dds_create_writer(dds_->participant.get(), dds_topic, qos.get(), nullptr),
                                    "dds_create_writer " + std::string(topic_name(topic)));
  }
}

DdsPublisher::~DdsPublisher() { stop(); }

void DdsPublisher::start() {
  if (writer_.joinable()) return;
  stop_requested_.store(false, std::memory_order_relaxed);
  writer_ = std::thread([this] { run_writer_thread(); });
}

void DdsPublisher::stop() {
  if (!writer_.joinable()) return;
  stop_requested_.store(true, std::memory_order_release);
  writer_.join();
}

std::size_t DdsPublisher::drain_now() {
  std::size_t taken = 0;
  while (const std::size_t n = drain_once()) taken += n;
  return taken;
}

void DdsPublisher::run_writer_thread() {
  for (;;) {
    // Read the request before draining: whatever was queued before stop() is then written.
    const bool stopping = stop_requested_.load(std::memory_order_acquire);
    if (drain_once() != 0) continue;
    if (stopping) return;
    std::this_thread::sleep_for(options_.idle_poll_period);
  }
}

std::size_t DdsPublisher::drain_once() {
  std::size_t taken = 0;
  LoopSample loop_sample;
  while (taken < kBatch && queue_.try_pop(loop_sample)) {
    write(loop_sample);
    ++taken;
  }
  StatusSample status_sample;
  for (std::size_t n = 0; n < kBatch && queue_.try_pop(status_sample); ++n) {
    write(status_sample);
    ++taken;
  }
  return taken;
}

void DdsPublisher::write(const LoopSample& sample) {
  const char* run_id = options_.run_id.c_str();
  std::visit(
      [&](const auto& s) {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, JointStateSample>) {
          legbench_msg_JointState msg;
          to_msg(s, run_id, next_seq_++, msg);
          count_write(Topic::joint_state, dds_write(dds_->writers[topic_index(Topic::joint_state)], &msg));
        } else if constexpr (std::is_same_v<S, DriveStatusSample>) {
          legbench_msg_DriveStatus msg;
          to_msg(s, run_id, msg);
          count_write(Topic::drive_status, dds_write(dds_->writers[topic_index(Topic::drive_status)], &msg));
        } else if constexpr (std::is_same_v<S, ContactSample>) {
          legbench_msg_Contact msg;
          to_msg(s, run_id, msg);
          count_write(Topic::contact, dds_write(dds_->writers[topic_index(Topic::contact)], &msg));
        } else {
          static_assert(std::is_same_v<S, EventSample>);
          legbench_msg_Event msg;
          to_msg(s, run_id, msg);
          count_write(Topic::event, dds_write(dds_->writers[topic_index(Topic::event)], &msg));
        }
      },
      sample);
}

void DdsPublisher::write(const StatusSample& sample) {
  const char* run_id = options_.run_id.c_str();
  std::visit(
      [&](const auto& s) {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, EventSample>) {
          legbench_msg_Event msg;
          to_msg(s, run_id, msg);
          count_write(Topic::event, dds_write(dds_->writers[topic_index(Topic::event)], &msg));
        } else if constexpr (std::is_same_v<S, RunStatusSample>) {
          legbench_msg_RunStatus msg;
          to_msg(s, run_id, msg);
          count_write(Topic::run_status, dds_write(dds_->writers[topic_index(Topic::run_status)], &msg));
        } else if constexpr (std::is_same_v<S, AcceptanceResultSample>) {
          std::array<legbench_msg_AcceptanceCheck, kMaxAcceptanceChecks> checks;
          legbench_msg_AcceptanceResult msg;
          to_msg(s, run_id, checks.data(), msg);
          count_write(Topic::acceptance_result,
                      dds_write(dds_->writers[topic_index(Topic::acceptance_result)], &msg));
        } else {
          static_assert(std::is_same_v<S, RunInfoSample>);
          legbench_msg_RunInfo msg;
          to_msg(s, run_id, msg);
          count_write(Topic::run_info, dds_write(dds_->writers[topic_index(Topic::run_info)], &msg));
        }
      },
      sample);
}

void DdsPublisher::count_write(Topic topic, int result) {
  if (result == DDS_RETCODE_OK) {
    written_[topic_index(topic)].fetch_add(1, std::memory_order_relaxed);
  } else {
    write_errors_.fetch_add(1, std::memory_order_relaxed);
    last_write_error_.store(result, std::memory_order_relaxed);
  }
}

bool DdsPublisher::wait_for_readers(Topic topic, std::size_t readers, std::chrono::nanoseconds timeout) const {
  const dds_entity_t writer = dds_->writers[topic_index(topic)];
  return wait_for_status(writer, DDS_PUBLICATION_MATCHED_STATUS, timeout, [&] {
    dds_publication_matched_status_t status{};
    return dds_get_publication_matched_status(writer, &status) == DDS_RETCODE_OK && status.current_count >= readers;
  });
}

bool DdsPublisher::wait_for_acks(std::chrono::nanoseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (const dds_entity_t writer : dds_->writers) {
    const auto left = std::max(deadline - std::chrono::steady_clock::now(), std::chrono::nanoseconds::zero());
    if (dds_wait_for_acks(writer, static_cast<dds_duration_t>(left.count())) != DDS_RETCODE_OK) return false;
  }
  return true;
}

std::string summary(const std::string& run_id, const DdsPublisherStats& stats) {
  std::string text = "telemetry run " + run_id + ": " + std::to_string(stats.samples_written) + " samples written (";
  for (std::size_t i = 0; i < kTopicCount; ++i) {
    std::string_view name = kTopicNames[i];
    name.remove_prefix(name.find('/') + 1);  // "legbench/JointState" -> "JointState"
    text += (i == 0 ? "" : ", ") + std::string(name) + " " + std::to_string(stats.written[i]);
  }
  text += "), " + std::to_string(stats.queue.loop_overflows + stats.queue.status_overflows) + " ring overflows, " +
          std::to_string(stats.write_errors) + " write errors";
  if (stats.write_errors != 0) text += std::string(" (last: ") + dds_strretcode(stats.last_write_error) + ")";
  return text;
}

DdsPublisherStats DdsPublisher::stats() const {
  DdsPublisherStats stats;
  for (std::size_t i = 0; i < kTopicCount; ++i) {
    stats.written[i] = written_[i].load(std::memory_order_relaxed);
    stats.samples_written += stats.written[i];
  }
  stats.write_errors = write_errors_.load(std::memory_order_relaxed);
  stats.last_write_error = last_write_error_.load(std::memory_order_relaxed);
  stats.queue = queue_.counts();
  return stats;
}

}  // namespace legbench::telemetry
