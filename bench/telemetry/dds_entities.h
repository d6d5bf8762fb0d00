#pragma once
// The Cyclone side shared by DdsPublisher and DdsRecorder (internal to bench/telemetry: it includes
// the C API): the topic descriptor of each Topic, the QoS of dds_topics.h as dds_qos_t, an owning
// handle for Cyclone entities, and errors with Cyclone's reason.

#include <dds/dds.h>

#include <stdexcept>
#include <string>
#include <string_view>

#include <legbench/bench/telemetry/dds_topics.h>

namespace legbench::telemetry {

// A failure to set up DDS (participant, topic, reader, writer): the Cyclone call, the reason.
class TelemetryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws TelemetryError("<what>: <Cyclone's reason>") when `result` is an error code, else returns it.
dds_entity_t check_entity(dds_entity_t result, std::string_view what);

// Owns one Cyclone entity (dds_delete on destruction, which deletes its children too).
class DdsEntity {
 public:
  DdsEntity() = default;
  explicit DdsEntity(dds_entity_t entity) : entity_(entity) {}
  DdsEntity(const DdsEntity&) = delete;
  DdsEntity& operator=(const DdsEntity&) = delete;
  DdsEntity(DdsEntity&& other) noexcept : entity_(other.entity_) { other.entity_ = 0; }
  DdsEntity& operator=(DdsEntity&& other) noexcept;
  ~DdsEntity();
  dds_entity_t get() const { return entity_; }

 private:
  dds_entity_t entity_ = 0;
};

const dds_topic_descriptor_t& topic_descriptor(Topic topic);

// The writer QoS and the recorder's reader QoS of dds_topics.h. The caller owns the result
// (dds_delete_qos).
dds_qos_t* make_writer_qos(Topic topic);
dds_qos_t* make_recorder_reader_qos(Topic topic);

// Creates the topic on the participant (its QoS: reliable, the topic's durability).
dds_entity_t create_topic(dds_entity_t participant, Topic topic);

}  // namespace legbench::telemetry
