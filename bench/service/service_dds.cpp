// ServiceDds: see service_dds.h.

#include <legbench/bench/service/service_dds.h>

#include <dds/dds.h>

#include <algorithm>
#include <cstring>

#include <legbench/bench/telemetry/cyclone_config.h>
#include <legbench/bench/telemetry/dds_entities.h>
#include <legbench/bench/telemetry/dds_security.h>

#include "legbench.h"

namespace legbench::service {

namespace {

using telemetry::check_entity;
using telemetry::DdsEntity;

constexpr std::int32_t kReplyHistoryDepth = 4;  // accepted, started, finished (or refused)
constexpr std::size_t kTakeBatch = 16;

char* writable(const std::string& s) { return const_cast<char*>(s.c_str()); }

std::string text(const char* s, std::size_t limit) {
  if (s == nullptr) return {};
  return std::string(s, strnlen(s, limit));
}

dds_qos_t* service_qos(std::int32_t depth) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, depth);
  return qos;
}

struct Endpoint {
  DdsEntity entity;
  const dds_topic_descriptor_t* descriptor = nullptr;
};

dds_entity_t make_topic(dds_entity_t participant, const dds_topic_descriptor_t& descriptor, const char* name,
                        std::int32_t depth) {
  dds_qos_t* qos = service_qos(depth);
  const dds_entity_t topic = dds_create_topic(participant, &descriptor, name, qos, nullptr);
  dds_delete_qos(qos);
  return check_entity(topic, std::string("topic ") + name);
}

dds_entity_t make_writer(dds_entity_t participant, dds_entity_t topic, std::int32_t depth) {
  dds_qos_t* qos = service_qos(depth);
  // An instance a writer has written stays until unregistered: forget() does, for finished requests.
  dds_qset_writer_data_lifecycle(qos, false);
  const dds_entity_t writer = dds_create_writer(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  return check_entity(writer, "writer");
}

dds_entity_t make_reader(dds_entity_t participant, dds_entity_t topic, std::int32_t depth) {
  dds_qos_t* qos = service_qos(depth);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  return check_entity(reader, "reader");
}

// Takes every valid sample of `reader` into `out` through `convert`.
template <typename Msg, typename Value, typename Convert>
void take_all(dds_entity_t reader, std::vector<Value>& out, Convert convert) {
  for (;;) {
    void* samples[kTakeBatch] = {};
    dds_sample_info_t infos[kTakeBatch];
    const dds_return_t n = dds_take(reader, samples, infos, kTakeBatch, kTakeBatch);
    if (n <= 0) return;
    for (dds_return_t i = 0; i < n; ++i) {
      if (infos[i].valid_data) out.push_back(convert(*static_cast<const Msg*>(samples[i])));
    }
    dds_return_loan(reader, samples, n);
    if (n < static_cast<dds_return_t>(kTakeBatch)) return;
  }
}

legbench_msg_RunReplyKind to_msg(ReplyKind kind) {
  switch (kind) {
    case ReplyKind::accepted: return legbench_msg_ACCEPTED;
    case ReplyKind::refused: return legbench_msg_REFUSED;
    case ReplyKind::started: return legbench_msg_STARTED;
    case ReplyKind::finished: return legbench_msg_FINISHED;
  }
  return legbench_msg_REFUSED;
}

ReplyKind from_msg(legbench_msg_RunReplyKind kind) {
  switch (kind) {
    case legbench_msg_ACCEPTED: return ReplyKind::accepted;
    case legbench_msg_STARTED: return ReplyKind::started;
    case legbench_msg_FINISHED: return ReplyKind::finished;
    default: return ReplyKind::refused;
  }
}

}  // namespace

const char* to_string(ReplyKind kind) {
  switch (kind) {
    case ReplyKind::accepted: return "accepted";
    case ReplyKind::refused: return "refused";
    case ReplyKind::started: return "started";
    case ReplyKind::finished: return "finished";
  }
  return "?";
}

struct ServiceDds::Entities {
  DdsEntity participant;
  dds_entity_t request_topic = 0, cancel_topic = 0, reply_topic = 0, status_topic = 0;
  dds_entity_t request = 0, cancel = 0, reply = 0, status = 0;  // writers or readers, by side
  dds_entity_t event = 0;                                          // the service's Event writer
  dds_entity_t run_status = 0;                                     // a client's RunStatus reader
};

ServiceDds::ServiceDds(Side side, std::uint32_t domain, const std::optional<telemetry::SecurityIdentity>& security)
    : entities_(std::make_unique<Entities>()) {
  telemetry::ensure_cyclone_config();
  Entities& e = *entities_;
  e.participant = DdsEntity(telemetry::make_participant(domain, security));
  const dds_entity_t p = e.participant.get();
  e.status_topic = make_topic(p, legbench_msg_BenchStatus_desc, "legbench/BenchStatus", 1);
  if (side == Side::observer) {
    e.status = make_reader(p, e.status_topic, 1);
    return;
  }
  e.request_topic = make_topic(p, legbench_msg_RunRequest_desc, "legbench/RunRequest", 1);
  e.cancel_topic = make_topic(p, legbench_msg_RunCancel_desc, "legbench/RunCancel", 1);
  e.reply_topic = make_topic(p, legbench_msg_RunReply_desc, "legbench/RunReply", kReplyHistoryDepth);
  if (side == Side::service) {
    e.request = make_reader(p, e.request_topic, 1);
    e.cancel = make_reader(p, e.cancel_topic, 1);
    e.reply = make_writer(p, e.reply_topic, kReplyHistoryDepth);
    e.status = make_writer(p, e.status_topic, 1);
    dds_qos_t* qos = telemetry::make_writer_qos(telemetry::Topic::event);
    e.event = check_entity(dds_create_writer(p, telemetry::create_topic(p, telemetry::Topic::event), qos, nullptr), "Event writer");
    dds_delete_qos(qos);
  } else {
    e.request = make_writer(p, e.request_topic, 1);
    e.cancel = make_writer(p, e.cancel_topic, 1);
    e.reply = make_reader(p, e.reply_topic, kReplyHistoryDepth);
    e.status = make_reader(p, e.status_topic, 1);
    dds_qos_t* qos = telemetry::make_recorder_reader_qos(telemetry::Topic::run_status);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 4);  // the latest is what a progress line shows
    e.run_status = check_entity(dds_create_reader(p, telemetry::create_topic(p, telemetry::Topic::run_status), qos, nullptr),
                                "RunStatus reader");
    dds_delete_qos(qos);
  }
}

ServiceDds::~ServiceDds() = default;

bool ServiceDds::write(const RunRequestMessage& r, std::string* error) {
  std::vector<char*> faults;
  for (const std::string& f : r.faults) faults.push_back(writable(f));
  legbench_msg_RunRequest msg{};
  msg.request_id = writable(r.request_id);
  msg.requester = writable(r.requester);
  msg.scenario_name = writable(r.scenario_name);
  msg.scenario_yaml = writable(r.scenario_yaml);
  msg.cycles = r.cycles;
  msg.lockstep = r.lockstep;
  msg.faults._maximum = msg.faults._length = static_cast<std::uint32_t>(faults.size());
  msg.faults._buffer = faults.data();
  msg.faults._release = false;
  msg.plant_yaml = writable(r.plant_yaml);
  const dds_return_t rc = dds_write(entities_->request, &msg);
  if (rc < 0 && error != nullptr) *error = dds_strretcode(rc);
  return rc >= 0;
}

bool ServiceDds::write(const RunCancelMessage& c, std::string* error) {
  legbench_msg_RunCancel msg{writable(c.request_id), writable(c.requester)};
  const dds_return_t rc = dds_write(entities_->cancel, &msg);
  if (rc < 0 && error != nullptr) *error = dds_strretcode(rc);
  return rc >= 0;
}

bool ServiceDds::write(const RunReplyMessage& r) {
  legbench_msg_RunReply msg{};
  msg.request_id = writable(r.request_id);
  msg.kind = to_msg(r.kind);
  msg.queue_position = r.queue_position;
  msg.reason = writable(r.reason);
  msg.run_id = writable(r.run_id);
  msg.run_folder = writable(r.run_folder);
  msg.verdict = writable(r.verdict);
  msg.exit_code = r.exit_code;
  msg.summary_text = writable(r.summary_text);
  return dds_write(entities_->reply, &msg) >= 0;
}

bool ServiceDds::write(const BenchStatusMessage& s) {
  legbench_msg_BenchStatus msg{};
  msg.bench = writable(s.bench);
  msg.state = writable(s.state);
  msg.run_id = writable(s.run_id);
  msg.detail = writable(s.detail);
  msg.insecure = s.insecure;
  msg.bus = writable(s.bus);
  msg.bus_state = writable(s.bus_state);
  msg.bus_load = s.bus_load;
  msg.tx_error_count = s.tx_error_count;
  msg.rx_error_count = s.rx_error_count;
  for (std::size_t j = 0; j < s.drives.size(); ++j) {
    const DriveWatchState& d = s.drives[j];
    msg.drives[j] = {writable(d.joint), d.node, d.seen, writable(d.nmt_state), writable(d.cia402_state),
                     d.last_emcy_code, writable(d.last_emcy), d.temperature_C, d.heartbeat_age_s};
  }
  std::vector<legbench_msg_QueuedRequest> queue;
  for (const QueuedRequestState& q : s.queue) {
    queue.push_back({writable(q.request_id), writable(q.requester), writable(q.scenario), writable(q.state)});
  }
  msg.queue._maximum = msg.queue._length = static_cast<std::uint32_t>(queue.size());
  msg.queue._buffer = queue.data();
  msg.queue._release = false;
  msg.wall_time_ns = s.wall_time_ns;
  msg.runs_done = s.runs_done;
  return dds_write(entities_->status, &msg) >= 0;
}

bool ServiceDds::write_event(const std::string& run_id, bool fault, const std::string& source, std::uint32_t code,
                             const std::string& text) {
  legbench_msg_Event msg{};
  msg.run_id = writable(run_id);
  msg.run_time_ns = 0;
  msg.severity = fault ? legbench_msg_FAULT : legbench_msg_INFO;
  msg.source = writable(source);
  msg.code = code;
  msg.text = writable(text);
  return dds_write(entities_->event, &msg) >= 0;
}

void ServiceDds::forget(const std::string& request_id) {
  legbench_msg_RunReply key{};
  key.request_id = writable(request_id);
  key.reason = key.run_id = key.run_folder = key.verdict = key.summary_text = writable(std::string());
  (void)dds_unregister_instance(entities_->reply, &key);
}

void ServiceDds::forget_request(const std::string& request_id) {
  const std::string none;
  legbench_msg_RunRequest request{};
  request.request_id = writable(request_id);
  request.requester = request.scenario_name = request.scenario_yaml = request.plant_yaml = writable(none);
  (void)dds_unregister_instance(entities_->request, &request);  // not this writer's: an error, ignored
  legbench_msg_RunCancel cancel{writable(request_id), writable(none)};
  (void)dds_unregister_instance(entities_->cancel, &cancel);
}

std::vector<RunRequestMessage> ServiceDds::take_requests() {
  std::vector<RunRequestMessage> out;
  take_all<legbench_msg_RunRequest>(entities_->request, out, [](const legbench_msg_RunRequest& m) {
    RunRequestMessage r;
    r.request_id = text(m.request_id, kMaxIdBytes + 1);
    r.requester = text(m.requester, kMaxIdBytes + 1);
    r.scenario_name = text(m.scenario_name, kMaxIdBytes + 1);
    r.scenario_yaml = text(m.scenario_yaml, kMaxScenarioBytes + 1);
    r.cycles = m.cycles;
    r.lockstep = m.lockstep;
    for (std::uint32_t i = 0; i < m.faults._length && i <= kMaxFaults; ++i) r.faults.push_back(text(m.faults._buffer[i], 256));
    r.plant_yaml = text(m.plant_yaml, kMaxPlantBytes + 1);
    return r;
  });
  return out;
}

std::vector<RunCancelMessage> ServiceDds::take_cancels() {
  std::vector<RunCancelMessage> out;
  take_all<legbench_msg_RunCancel>(entities_->cancel, out, [](const legbench_msg_RunCancel& m) {
    return RunCancelMessage{text(m.request_id, kMaxIdBytes + 1), text(m.requester, kMaxIdBytes + 1)};
  });
  return out;
}

std::vector<RunReplyMessage> ServiceDds::take_replies() {
  std::vector<RunReplyMessage> out;
  take_all<legbench_msg_RunReply>(entities_->reply, out, [](const legbench_msg_RunReply& m) {
    RunReplyMessage r;
    r.request_id = text(m.request_id, kMaxIdBytes + 1);
    r.kind = from_msg(m.kind);
    r.queue_position = m.queue_position;
    r.reason = text(m.reason, 64 << 10);
    r.run_id = text(m.run_id, 1024);
    r.run_folder = text(m.run_folder, 4096);
    r.verdict = text(m.verdict, 256);
    r.exit_code = m.exit_code;
    r.summary_text = text(m.summary_text, 1 << 20);
    return r;
  });
  return out;
}

std::vector<BenchStatusMessage> ServiceDds::take_status() {
  std::vector<BenchStatusMessage> out;
  take_all<legbench_msg_BenchStatus>(entities_->status, out, [](const legbench_msg_BenchStatus& m) {
    BenchStatusMessage s;
    s.bench = text(m.bench, 256);
    s.state = text(m.state, 64);
    s.run_id = text(m.run_id, 1024);
    s.detail = text(m.detail, 64 << 10);
    s.insecure = m.insecure;
    s.bus = text(m.bus, 1024);
    s.bus_state = text(m.bus_state, 64);
    s.bus_load = m.bus_load;
    s.tx_error_count = m.tx_error_count;
    s.rx_error_count = m.rx_error_count;
    for (std::size_t j = 0; j < s.drives.size(); ++j) {
      const legbench_msg_DriveWatch& d = m.drives[j];
      s.drives[j] = {text(d.joint, 64), d.node, d.seen, text(d.nmt_state, 64), text(d.cia402_state, 64),
                     d.last_emcy_code, text(d.last_emcy, 1024), d.temperature_C, d.heartbeat_age_s};
    }
    for (std::uint32_t i = 0; i < m.queue._length && i < 1000; ++i) {
      const legbench_msg_QueuedRequest& q = m.queue._buffer[i];
      s.queue.push_back({text(q.request_id, kMaxIdBytes + 1), text(q.requester, kMaxIdBytes + 1), text(q.scenario, 256),
                         text(q.state, 64)});
    }
    s.wall_time_ns = m.wall_time_ns;
    s.runs_done = m.runs_done;
    return s;
  });
  return out;
}

std::vector<ServiceDds::RunProgressMessage> ServiceDds::take_progress() {
  std::vector<RunProgressMessage> out;
  take_all<legbench_msg_RunStatus>(entities_->run_status, out, [](const legbench_msg_RunStatus& m) {
    return RunProgressMessage{text(m.run_id, 1024), text(m.phase, 64), m.progress, m.cycle, m.cycles};
  });
  return out;
}

bool ServiceDds::service_matched() const {
  dds_subscription_matched_status_t status{};
  if (dds_get_subscription_matched_status(entities_->reply, &status) < 0) return false;
  if (status.current_count > 0) ever_matched_ = true;
  return status.current_count > 0;
}

}  // namespace legbench::service
