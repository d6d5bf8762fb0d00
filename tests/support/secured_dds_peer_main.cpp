// A DDS participant for the DDS Security tests (tests/bench/security), in a process of its own, as one
// role: Cyclone's access control keeps one set of permissions per domain and process, so each role a
// test needs is one of these. It is made by make_participant (bench/telemetry/dds_security.h), secured
// with --security DIR --role ROLE, plain without. The samples are legbench::msg::Event on any topic
// name: access control goes by the name, not the type. It prints JSON lines:
//
//   secured_dds_peer --domain N [--security DIR --role ROLE] --write TOPIC --count K
//       waits for a matched reader, writes K samples, waits for their acknowledgement:
//       {"written":K,"matched_readers":M}; exit 0, 5 when no reader matched within --match-seconds (60)
//   secured_dds_peer ... --read TOPIC [--expect K] [--seconds S]
//       prints "ready", reads until K samples (if given), S seconds (if given) or SIGTERM:
//       {"received":N,"matched_writers":M}
//   secured_dds_peer ... --discover
//       prints "ready", until SIGTERM watches discovery: {"participants":P,"publications":W,
//       "subscriptions":R} (others than itself), and {"seen_topic":"..."} for each endpoint's topic
//
// A participant, topic, reader or writer Cyclone refuses: {"refused":"participant|topic|reader|writer",
// "reason":"..."} and exit 4.

#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <optional>
#include <set>
#include <string>

#include <dds/dds.h>

#include <legbench/bench/telemetry/cyclone_config.h>
#include <legbench/bench/telemetry/dds_security.h>
#include <legbench/bench/telemetry/security_identity.h>

#include "legbench.h"

namespace {

using namespace legbench::telemetry;

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

enum Exit : int { kOk = 0, kUsage = 2, kRefused = 4, kNoMatch = 5 };

struct Options {
  std::uint32_t domain = 0;
  std::string security;
  std::string role;
  std::string write_topic;
  std::string read_topic;
  bool discover = false;
  long count = 0;
  long expect = -1;
  long match_seconds = 60;
  long read_seconds = -1;  // --seconds: a bound for a test whose reader should have been refused
};

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--discover") {
      o.discover = true;
      continue;
    }
    if (i + 1 >= argc) return false;
    const char* value = argv[++i];
    if (flag == "--domain") o.domain = static_cast<std::uint32_t>(std::strtoul(value, nullptr, 10));
    else if (flag == "--security") o.security = value;
    else if (flag == "--role") o.role = value;
    else if (flag == "--write") o.write_topic = value;
    else if (flag == "--read") o.read_topic = value;
    else if (flag == "--count") o.count = std::strtol(value, nullptr, 10);
    else if (flag == "--expect") o.expect = std::strtol(value, nullptr, 10);
    else if (flag == "--match-seconds") o.match_seconds = std::strtol(value, nullptr, 10);
    else if (flag == "--seconds") o.read_seconds = std::strtol(value, nullptr, 10);
    else return false;
  }
  return (!o.write_topic.empty()) + (!o.read_topic.empty()) + o.discover == 1;
}

int refused(const char* what, dds_return_t code) {
  std::printf("{\"refused\":\"%s\",\"reason\":\"%s\"}\n", what, dds_strretcode(code));
  return kRefused;
}

dds_qos_t* reliable_qos() {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  return qos;
}

int write(dds_entity_t participant, const Options& o) {
  dds_qos_t* qos = reliable_qos();
  const dds_entity_t topic = dds_create_topic(participant, &legbench_msg_Event_desc, o.write_topic.c_str(), qos, nullptr);
  if (topic < 0) return refused("topic", topic);
  const dds_entity_t writer = dds_create_writer(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  if (writer < 0) return refused("writer", writer);
  dds_publication_matched_status_t matched{};
  for (long i = 0; i < o.match_seconds * 10 && matched.current_count == 0 && !g_stop; ++i) {
    dds_sleepfor(DDS_MSECS(100));
    dds_get_publication_matched_status(writer, &matched);
  }
  if (matched.current_count == 0) {
    std::printf("{\"written\":0,\"matched_readers\":0}\n");
    return kNoMatch;
  }
  long written = 0;
  for (long i = 0; i < o.count; ++i) {
    legbench_msg_Event event{};
    event.run_id = const_cast<char*>("security-test");
    event.source = const_cast<char*>("secured_dds_peer");
    event.text = const_cast<char*>("request");
    event.code = static_cast<std::uint32_t>(i);
    if (dds_write(writer, &event) == DDS_RETCODE_OK) ++written;
  }
  dds_wait_for_acks(writer, DDS_SECS(30));
  dds_get_publication_matched_status(writer, &matched);
  std::printf("{\"written\":%ld,\"matched_readers\":%d}\n", written, matched.current_count);
  return kOk;
}

int read(dds_entity_t participant, const Options& o) {
  dds_qos_t* qos = reliable_qos();
  const dds_entity_t topic = dds_create_topic(participant, &legbench_msg_Event_desc, o.read_topic.c_str(), qos, nullptr);
  if (topic < 0) return refused("topic", topic);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  if (reader < 0) return refused("reader", reader);
  std::printf("ready\n");
  std::fflush(stdout);
  long received = 0;
  const auto take = [&] {
    void* samples[64] = {};
    dds_sample_info_t infos[64];
    const dds_return_t n = dds_take(reader, samples, infos, 64, 64);
    for (dds_return_t i = 0; i < n; ++i) received += infos[i].valid_data ? 1 : 0;
    if (n > 0) dds_return_loan(reader, samples, n);
    return n > 0;
  };
  const dds_time_t end = o.read_seconds < 0 ? DDS_NEVER : dds_time() + DDS_SECS(o.read_seconds);
  while (!g_stop && (o.expect < 0 || received < o.expect) && dds_time() < end) {
    if (!take()) dds_sleepfor(DDS_MSECS(10));
  }
  // What a writer saw acknowledged before the SIGTERM is in the reader's cache: take it too.
  while (take()) {
  }
  dds_subscription_matched_status_t matched{};
  dds_get_subscription_matched_status(reader, &matched);
  std::printf("{\"received\":%ld,\"matched_writers\":%u}\n", received, matched.total_count);
  return kOk;
}

// What discovery told this participant of others: participants (SPDP) and endpoints (SEDP).
int discover(dds_entity_t participant) {
  const dds_entity_t participants = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr);
  const dds_entity_t publications = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  const dds_entity_t subscriptions = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr);
  std::printf("ready\n");
  std::fflush(stdout);
  while (!g_stop) dds_sleepfor(DDS_MSECS(50));
  dds_guid_t self{};
  dds_get_guid(participant, &self);
  std::set<std::string> topics;
  const auto count = [&](dds_entity_t reader, bool endpoints) {
    int others = 0;
    void* samples[256] = {};
    dds_sample_info_t infos[256];
    const dds_return_t n = dds_read(reader, samples, infos, 256, 256);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      if (endpoints) {
        const auto* endpoint = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
        if (std::memcmp(&endpoint->participant_key, &self, sizeof self) == 0) continue;
        topics.insert(endpoint->topic_name);
      } else {
        const auto* other = static_cast<const dds_builtintopic_participant_t*>(samples[i]);
        if (std::memcmp(&other->key, &self, sizeof self) == 0) continue;
      }
      ++others;
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    return others;
  };
  const int p = count(participants, false);
  const int w = count(publications, true);
  const int r = count(subscriptions, true);
  std::printf("{\"participants\":%d,\"publications\":%d,\"subscriptions\":%d}\n", p, w, r);
  for (const std::string& topic : topics) std::printf("{\"seen_topic\":\"%s\"}\n", topic.c_str());
  return kOk;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  if (!parse(argc, argv, options)) {
    std::fprintf(stderr, "usage: secured_dds_peer --domain N [--security DIR --role ROLE] "
                         "(--write TOPIC --count K | --read TOPIC [--expect K] | --discover)\n");
    return kUsage;
  }
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  ensure_cyclone_config();
  int exit_code = kOk;
  try {
    std::optional<SecurityIdentity> identity;
    if (!options.security.empty()) identity = load_security_identity(options.security, options.role);
    const dds_entity_t participant = make_participant(options.domain, identity);
    if (!options.write_topic.empty()) exit_code = write(participant, options);
    else if (!options.read_topic.empty()) exit_code = read(participant, options);
    else exit_code = discover(participant);
    dds_delete(participant);
  } catch (const std::exception& error) {
    std::printf("{\"refused\":\"participant\",\"reason\":\"%s\"}\n", error.what());
    exit_code = kRefused;
  }
  std::fflush(stdout);
  return exit_code;
}
