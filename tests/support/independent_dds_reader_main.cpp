// An independent subscriber of legbench's stream topics, for tests that check what a reader legbench did
// not write receives: its own code on Cyclone's C API and the IDL's generated types only (none of
// bench/telemetry). It prints "ready" once its readers exist, reads until SIGTERM or --seconds, then
// prints one JSON line per topic:
//   {"topic":"JointState","samples":N,"distinct_seq":D,"first_seq":F,"last_seq":L,"first_run_time_ns":T}
//
//   independent_dds_reader --domain N [--durability volatile|transient-local] [--seconds S] [--idle-seconds I]
// --idle-seconds: end I s after the last sample (once there was one).

#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <type_traits>

#include <dds/dds.h>

#include "legbench.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

struct TopicTally {
  explicit TopicTally(const char* topic) : name(topic) {}
  const char* name;
  std::uint64_t samples = 0;
  std::set<std::uint64_t> seqs;  // JointState only
  std::int64_t first_run_time_ns = std::numeric_limits<std::int64_t>::max();
};

template <typename Msg>
void take(dds_entity_t reader, TopicTally& tally) {
  for (;;) {
    void* samples[64] = {};
    dds_sample_info_t infos[64];
    const dds_return_t n = dds_take(reader, samples, infos, 64, 64);
    if (n <= 0) return;
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const Msg* msg = static_cast<const Msg*>(samples[i]);
      ++tally.samples;
      if (msg->run_time_ns < tally.first_run_time_ns) tally.first_run_time_ns = msg->run_time_ns;
      if constexpr (std::is_same_v<Msg, legbench_msg_JointState>) tally.seqs.insert(msg->seq);
    }
    dds_return_loan(reader, samples, n);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::uint32_t domain = 0;
  bool transient_local = true;
  double seconds = 120.0;
  double idle_seconds = 0.0;  // 0: never end for idleness
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const std::string value = argv[i + 1];
    if (key == "--domain") {
      domain = static_cast<std::uint32_t>(std::strtoul(value.c_str(), nullptr, 10));
    } else if (key == "--durability") {
      transient_local = value == "transient-local";
    } else if (key == "--seconds") {
      seconds = std::strtod(value.c_str(), nullptr);
    } else if (key == "--idle-seconds") {
      idle_seconds = std::strtod(value.c_str(), nullptr);
    } else {
      std::fprintf(stderr, "unknown option %s\n", key.c_str());
      return 2;
    }
  }
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);

  const dds_entity_t participant = dds_create_participant(domain, nullptr, nullptr);
  if (participant < 0) {
    std::fprintf(stderr, "dds_create_participant: %s\n", dds_strretcode(participant));
    return 1;
  }
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(qos, transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  const auto reader_of = [&](const dds_topic_descriptor_t* descriptor, const char* name) {
    const dds_entity_t topic = dds_create_topic(participant, descriptor, name, nullptr, nullptr);
    return dds_create_reader(participant, topic, qos, nullptr);
  };
  const dds_entity_t joints = reader_of(&legbench_msg_JointState_desc, "legbench/JointState");
  const dds_entity_t drives = reader_of(&legbench_msg_DriveStatus_desc, "legbench/DriveStatus");
  const dds_entity_t contact = reader_of(&legbench_msg_Contact_desc, "legbench/Contact");
  dds_delete_qos(qos);
  if (joints < 0 || drives < 0 || contact < 0) {
    std::fprintf(stderr, "dds_create_reader failed\n");
    return 1;
  }
  std::printf("ready\n");
  std::fflush(stdout);

  TopicTally tallies[3] = {TopicTally("JointState"), TopicTally("DriveStatus"), TopicTally("Contact")};
  const dds_time_t end = dds_time() + static_cast<dds_time_t>(seconds * 1e9);
  dds_time_t last_sample = 0;
  while (g_stop == 0 && dds_time() < end) {
    const std::uint64_t before = tallies[0].samples + tallies[1].samples + tallies[2].samples;
    take<legbench_msg_JointState>(joints, tallies[0]);
    take<legbench_msg_DriveStatus>(drives, tallies[1]);
    take<legbench_msg_Contact>(contact, tallies[2]);
    if (tallies[0].samples + tallies[1].samples + tallies[2].samples != before) last_sample = dds_time();
    if (idle_seconds > 0 && last_sample != 0 && dds_time() - last_sample > static_cast<dds_time_t>(idle_seconds * 1e9)) break;
    dds_sleepfor(DDS_MSECS(5));
  }
  take<legbench_msg_JointState>(joints, tallies[0]);
  take<legbench_msg_DriveStatus>(drives, tallies[1]);
  take<legbench_msg_Contact>(contact, tallies[2]);
  for (const TopicTally& t : tallies) {
    const bool any = !t.seqs.empty();
    std::printf("{\"topic\":\"%s\",\"samples\":%llu,\"distinct_seq\":%zu,\"first_seq\":%llu,\"last_seq\":%llu,"
                "\"first_run_time_ns\":%lld}\n",
                t.name, static_cast<unsigned long long>(t.samples), t.seqs.size(),
                static_cast<unsigned long long>(any ? *t.seqs.begin() : 0),
                static_cast<unsigned long long>(any ? *t.seqs.rbegin() : 0),
                static_cast<long long>(t.samples > 0 ? t.first_run_time_ns : -1));
  }
  dds_delete(participant);
  return 0;
}
