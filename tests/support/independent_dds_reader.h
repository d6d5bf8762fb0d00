#pragma once
// Driving tests/support/independent_dds_reader_main.cpp (a subscriber legbench did not write) from a
// test: its command line, its per-topic tallies, and the check that it got everything a run wrote.

#include <cstdint>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/run_command.h"

namespace legbench::test {

// Transient-local readers of the stream topics on `domain`; they end 3 s after the last sample. The
// reader is configured as any user's tool would be, through CYCLONEDDS_URI: the shipped loopback file.
inline std::string independent_reader_command(std::uint32_t domain) {
  const std::string config = std::string("file://") + LEGBENCH_SOURCE_DIR + "/bench/telemetry/cyclonedds-loopback.xml";
  return "env CYCLONEDDS_URI=" + shell_quote(config) + " " + shell_quote(LEGBENCH_INDEPENDENT_DDS_READER) +
         " --domain " + std::to_string(domain) +
         " --durability transient-local --idle-seconds 3";
}

// The reader's tallies ({"topic", "samples", "distinct_seq", "first_seq", "last_seq",
// "first_run_time_ns"}) by topic name.
inline std::map<std::string, nlohmann::json> independent_reader_tallies(const std::string& out) {
  std::map<std::string, nlohmann::json> tallies;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line.front() != '{') continue;
    const nlohmann::json tally = nlohmann::json::parse(line);
    tallies[tally.at("topic").get<std::string>()] = tally;
  }
  return tallies;
}

// What the daemon wrote (its summary.json) against what the reader got: every sample of every stream
// topic, JointState from seq 0 without a gap, and nothing lost on the daemon's side.
inline void expect_every_sample_received(const nlohmann::json& summary, const std::map<std::string, nlohmann::json>& got) {
  const nlohmann::json& written = summary.at("telemetry").at("written");
  ASSERT_GT(written.at("JointState").get<std::uint64_t>(), 100u);
  for (const char* topic : {"JointState", "DriveStatus", "Contact"}) {
    ASSERT_TRUE(got.count(topic)) << topic;
    EXPECT_EQ(got.at(topic).at("samples"), written.at(topic)) << topic;
  }
  const nlohmann::json& joints = got.at("JointState");
  EXPECT_EQ(joints.at("first_seq"), 0u);
  EXPECT_EQ(joints.at("distinct_seq"), written.at("JointState"));
  EXPECT_EQ(joints.at("last_seq").get<std::uint64_t>() + 1, written.at("JointState").get<std::uint64_t>());
  EXPECT_EQ(joints.at("first_run_time_ns"), 0);
  EXPECT_EQ(got.at("DriveStatus").at("first_run_time_ns"), 0);
  EXPECT_EQ(summary.at("telemetry").at("overflows"), 0u);
  EXPECT_EQ(summary.at("telemetry").at("write_errors"), 0u);
}

}  // namespace legbench::test
