// DdsRecorder: see dds_recorder.h; the QoS are dds_topics.h's.

#include <legbench/bench/telemetry/dds_recorder.h>

#include <array>
#include <string_view>
#include <utility>

#include <legbench/bench/telemetry/cyclone_config.h>
#include <legbench/bench/telemetry/dds_conversion.h>
#include <legbench/bench/telemetry/dds_entities.h>
#include <legbench/bench/telemetry/dds_security.h>

namespace legbench::telemetry {
namespace {

using QosPtr = std::unique_ptr<dds_qos_t, decltype(&dds_delete_qos)>;

constexpr std::uint32_t kTakeBatch = 64;  // samples loaned from Cyclone per dds_take

// Takes every sample of `reader`, keeps the valid ones of the wanted run (all when `run_id` is
// empty) as Received<sample>. Loaned buffers: no copy of the C struct, no allocation by Cyclone.
template <typename Msg, typename Sample>
std::size_t take_all(dds_entity_t reader, const std::string& run_id, std::vector<Received<Sample>>& out) {
  std::size_t kept = 0;
  for (;;) {
    std::array<void*, kTakeBatch> samples{};  // samples[0] == nullptr: Cyclone lends its buffers
    std::array<dds_sample_info_t, kTakeBatch> infos{};
    const dds_return_t n = dds_take(reader, samples.data(), infos.data(), kTakeBatch, kTakeBatch);
    if (n <= 0) break;
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;  // dispose / unregister notifications carry no sample
      const Msg& msg = *static_cast<const Msg*>(samples[i]);
      const std::string_view sample_run = msg.run_id == nullptr ? std::string_view() : std::string_view(msg.run_id);
      if (!run_id.empty() && sample_run != run_id) continue;
      Received<Sample> received{std::string(sample_run), 0, from_msg(msg), infos[i].source_timestamp};
      if constexpr (std::is_same_v<Msg, legbench_msg_JointState>) received.seq = msg.seq;
      out.push_back(std::move(received));
      ++kept;
    }
    dds_return_loan(reader, samples.data(), n);
    if (static_cast<std::uint32_t>(n) < kTakeBatch) break;
  }
  return kept;
}

}  // namespace

struct DdsRecorder::Dds {
  DdsEntity participant;
  std::array<dds_entity_t, kTopicCount> readers{};  // children of the participant
  dds_entity_t waitset = 0;                         // also a child: readable when any reader has data
};

DdsRecorder::DdsRecorder(DdsRecorderOptions options) : options_(std::move(options)), dds_(std::make_unique<Dds>()) {
  ensure_cyclone_config();
  dds_->participant = DdsEntity(make_participant(options_.domain_id, options_.security));
  const dds_entity_t participant = dds_->participant.get();
  dds_->waitset = check_entity(dds_create_waitset(participant), "dds_create_waitset");
  for (std::size_t i = 0; i < kTopicCount; ++i) {
    const Topic topic = static_cast<Topic>(i);
    const dds_entity_t dds_topic = create_topic(participant, topic);
    const QosPtr qos(make_recorder_reader_qos(topic), &dds_delete_qos);
    const std::string name(topic_name(topic));
    dds_->readers[i] = check_entity(dds_create_reader(participant, dds_topic, qos.get(), nullptr),
                                    "dds_create_reader " + name);
    // Level-triggered: the condition holds while the reader has any sample, read or not.
    const dds_entity_t condition = check_entity(dds_create_readcondition(dds_->readers[i], DDS_ANY_STATE),
                                                "dds_create_readcondition " + name);
    check_entity(dds_waitset_attach(dds_->waitset, condition, dds_->readers[i]), "dds_waitset_attach " + name);
  }
}

DdsRecorder::~DdsRecorder() = default;

std::size_t DdsRecorder::poll() {
  const auto& r = dds_->readers;
  const std::string& run = options_.run_id;
  std::size_t kept = 0;
  kept += take_all<legbench_msg_JointState>(r[topic_index(Topic::joint_state)], run, kept_.joint_states);
  kept += take_all<legbench_msg_DriveStatus>(r[topic_index(Topic::drive_status)], run, kept_.drive_statuses);
  kept += take_all<legbench_msg_Contact>(r[topic_index(Topic::contact)], run, kept_.contacts);
  kept += take_all<legbench_msg_Event>(r[topic_index(Topic::event)], run, kept_.events);
  kept += take_all<legbench_msg_RunStatus>(r[topic_index(Topic::run_status)], run, kept_.run_statuses);
  kept += take_all<legbench_msg_AcceptanceResult>(r[topic_index(Topic::acceptance_result)], run,
                                                  kept_.acceptance_results);
  kept += take_all<legbench_msg_RunInfo>(r[topic_index(Topic::run_info)], run, kept_.run_infos);
  return kept;
}

bool DdsRecorder::wait_until(const std::function<bool(const DdsRecorder&)>& done, std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    poll();
    if (done(*this)) return true;
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::nanoseconds::zero()) return false;
    dds_waitset_wait(dds_->waitset, nullptr, 0, static_cast<dds_duration_t>(left.count()));
  }
}

bool DdsRecorder::wait_for_writers(Topic topic, std::size_t writers, std::chrono::nanoseconds timeout) {
  const dds_entity_t reader = dds_->readers[topic_index(topic)];
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    dds_subscription_matched_status_t status{};
    if (dds_get_subscription_matched_status(reader, &status) == DDS_RETCODE_OK && status.current_count >= writers) {
      return true;
    }
    if (std::chrono::steady_clock::now() >= deadline) return false;
    // Matching is a discovery event, not data: wait on the data condition in short slices, and
    // take (and keep) what arrives meanwhile so that the condition does not stay true.
    poll();
    dds_waitset_wait(dds_->waitset, nullptr, 0, DDS_MSECS(5));
  }
}

void DdsRecorder::clear() { kept_ = ReceivedBatch{}; }

bool DdsRecorder::has_samples() const { return !kept_.empty(); }

ReceivedBatch DdsRecorder::take_batch() { return std::exchange(kept_, ReceivedBatch{}); }

std::size_t DdsRecorder::matched_writers(Topic topic) const {
  dds_subscription_matched_status_t status{};
  if (dds_get_subscription_matched_status(dds_->readers[topic_index(topic)], &status) != DDS_RETCODE_OK) return 0;
  return status.current_count;
}

}  // namespace legbench::telemetry
