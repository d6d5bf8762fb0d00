// The shared Cyclone pieces: see dds_entities.h and, for the QoS, dds_topics.h.

#include <legbench/bench/telemetry/dds_entities.h>

#include <memory>

#include "legbench.h"

namespace legbench::telemetry {
namespace {

using QosPtr = std::unique_ptr<dds_qos_t, decltype(&dds_delete_qos)>;

dds_duration_t to_dds(std::chrono::nanoseconds duration) { return static_cast<dds_duration_t>(duration.count()); }

void set_reliability_and_durability(dds_qos_t* qos, Topic topic) {
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, to_dds(kMaxBlockingTime));
  dds_qset_durability(qos, is_transient_local(topic) ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
}

}  // namespace

dds_entity_t check_entity(dds_entity_t result, std::string_view what) {
  if (result < 0) {
    throw TelemetryError(std::string(what) + ": " + dds_strretcode(result));
  }
  return result;
}

DdsEntity& DdsEntity::operator=(DdsEntity&& other) noexcept {
  if (this != &other) {
    if (entity_ > 0) dds_delete(entity_);
    entity_ = other.entity_;
    other.entity_ = 0;
  }
  return *this;
}

DdsEntity::~DdsEntity() {
  if (entity_ > 0) dds_delete(entity_);
}

const dds_topic_descriptor_t& topic_descriptor(Topic topic) {
  switch (topic) {
    case Topic::joint_state: return legbench_msg_JointState_desc;
    case Topic::drive_status: return legbench_msg_DriveStatus_desc;
    case Topic::contact: return legbench_msg_Contact_desc;
    case Topic::event: return legbench_msg_Event_desc;
    case Topic::run_status: return legbench_msg_RunStatus_desc;
    case Topic::acceptance_result: return legbench_msg_AcceptanceResult_desc;
    case Topic::run_info: return legbench_msg_RunInfo_desc;
  }
  return legbench_msg_JointState_desc;  // unreachable: every enumerator is handled above
}

dds_qos_t* make_writer_qos(Topic topic) {
  dds_qos_t* qos = dds_create_qos();
  set_reliability_and_durability(qos, topic);
  // A stream writer keeps what a reader has not acknowledged (it is throttled, never overtakes a
  // reader silently); the others keep their depth.
  if (is_stream(topic)) {
    dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  } else {
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, writer_history_depth(topic));
  }
  if (is_transient_local(topic)) {
    // Cyclone keeps for late joiners what the durability-service history says (default: the last
    // sample per instance), not the writer's history.
    dds_qset_durability_service(qos, 0, DDS_HISTORY_KEEP_LAST, writer_history_depth(topic), DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  }
  return qos;
}

dds_qos_t* make_recorder_reader_qos(Topic topic) {
  dds_qos_t* qos = dds_create_qos();
  set_reliability_and_durability(qos, topic);
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  return qos;
}

dds_entity_t create_topic(dds_entity_t participant, Topic topic) {
  const QosPtr qos(dds_create_qos(), &dds_delete_qos);
  set_reliability_and_durability(qos.get(), topic);
  const std::string name(topic_name(topic));
  return check_entity(dds_create_topic(participant, &topic_descriptor(topic), name.c_str(), qos.get(), nullptr),
                      "dds_create_topic " + name);
}

}  // namespace legbench::telemetry
