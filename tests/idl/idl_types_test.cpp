// The telemetry types compiled from idl/legbench.idl: names, keys and sizes that subscribers and
// tools (dashboards, `ddsperf`-style probes) rely on.

#include <cstring>
#include <string_view>

#include <gtest/gtest.h>

#include "legbench.h"

namespace {

TEST(IdlTypes, TopicTypeNamesAreScopedInLegbenchMsg) {
  EXPECT_STREQ(legbench_msg_JointState_desc.m_typename, "legbench::msg::JointState");
  EXPECT_STREQ(legbench_msg_DriveStatus_desc.m_typename, "legbench::msg::DriveStatus");
  EXPECT_STREQ(legbench_msg_Contact_desc.m_typename, "legbench::msg::Contact");
  EXPECT_STREQ(legbench_msg_Event_desc.m_typename, "legbench::msg::Event");
  EXPECT_STREQ(legbench_msg_RunStatus_desc.m_typename, "legbench::msg::RunStatus");
  EXPECT_STREQ(legbench_msg_AcceptanceResult_desc.m_typename, "legbench::msg::AcceptanceResult");
  EXPECT_STREQ(legbench_msg_RunInfo_desc.m_typename, "legbench::msg::RunInfo");
}

TEST(IdlTypes, EveryTopicIsKeyedByRunId) {
  for (const dds_topic_descriptor_t* d :
       {&legbench_msg_JointState_desc, &legbench_msg_DriveStatus_desc, &legbench_msg_Contact_desc,
        &legbench_msg_Event_desc, &legbench_msg_RunStatus_desc, &legbench_msg_AcceptanceResult_desc,
        &legbench_msg_RunInfo_desc}) {
    ASSERT_EQ(d->m_nkeys, 1u) << d->m_typename;
    EXPECT_STREQ(d->m_keys[0].m_name, "run_id") << d->m_typename;
  }
}

TEST(IdlTypes, JointStateCarriesThreeJointsAndASequenceNumber) {
  legbench_msg_JointState sample{};
  EXPECT_EQ(sizeof(sample.joints) / sizeof(sample.joints[0]), 3u);
  sample.seq = 0xFFFFFFFFFFFFFFFFull;  // uint64 in the IDL
  EXPECT_EQ(sample.seq, 0xFFFFFFFFFFFFFFFFull);
  EXPECT_EQ(legbench_msg_kJointCount, 3);
}

TEST(IdlTypes, JointStateCarriesWhatTheRunsSamplesCsvHas) {
  // A recording made from DDS alone rebuilds the daemon's samples.csv: phase, scenario time, and per
  // joint the motor current and the statusword besides the angles and torques.
  legbench_msg_JointState sample{};
  sample.scenario_time_ns = -1;  // signed: the warped clock may start before 0
  EXPECT_LT(sample.scenario_time_ns, 0);
  char phase[] = "gait";
  sample.phase = phase;
  EXPECT_STREQ(sample.phase, "gait");
  sample.joints[2].current_A = -1.5;
  sample.joints[2].statusword = 0xFFFF;  // 16 bits, as 6041h
  EXPECT_EQ(sample.joints[2].statusword, 0xFFFFu);
  EXPECT_EQ(sizeof(sample.joints[0].statusword), 2u);
}

TEST(IdlTypes, RunStatusKnowsThePlannedGaitCyclesAndRunInfoTheScenario) {
  legbench_msg_RunStatus status{};
  status.planned_gait_cycles = 1250;
  EXPECT_EQ(status.planned_gait_cycles, 1250u);
  legbench_msg_RunInfo info{};
  char yaml[] = "name: acceptance_gait\n";
  info.scenario_yaml = yaml;
  info.lockstep = true;
  info.period_s = 0.002;
  EXPECT_STREQ(info.scenario_yaml, "name: acceptance_gait\n");
  EXPECT_TRUE(info.lockstep);
  EXPECT_FALSE(info.scenario_yaml_truncated);
}

}  // namespace
