// Fault specs from text (fault_spec.h): every kind, joints and nodes, times, bus-off durations, and the
// error for each way a spec can be wrong, naming the spec.

#include <legbench/drivers/emulator/fault_spec.h>

#include <gtest/gtest.h>

#include <string>

namespace legbench::emulator {
namespace {

std::string error_of(const std::string& text) {
  try {
    (void)parse_fault_spec(text);
  } catch (const FaultSpecError& error) {
    return error.what();
  }
  return "no error";
}

TEST(FaultSpec, ParsesJointsNodesKindsAndTimes) {
  const FaultSpec a = parse_fault_spec("knee:following-error@1.5");
  EXPECT_EQ(a.joint, 0);
  EXPECT_FALSE(a.node);
  EXPECT_EQ(a.kind, FaultKind::following_error);
  EXPECT_EQ(a.at_s, 1.5);
  const FaultSpec b = parse_fault_spec("2:silent");
  EXPECT_EQ(b.node, 2u);
  EXPECT_FALSE(b.joint);
  EXPECT_FALSE(b.at_s);
  const FaultSpec c = parse_fault_spec("ankle_ie:over-temperature@0.2");
  EXPECT_EQ(c.joint, 2);
  EXPECT_EQ(c.kind, FaultKind::over_temperature);
  const FaultSpec d = parse_fault_spec("3:bus-off=250@0.5");
  EXPECT_EQ(d.kind, FaultKind::bus_off);
  EXPECT_EQ(d.duration, std::chrono::milliseconds(250));
  EXPECT_EQ(d.at_s, 0.5);
  EXPECT_EQ(parse_fault_spec("ankle_pf:bus-off").duration, kDefaultBusOff);
  EXPECT_EQ(parse_fault_spec("knee:host-stall@1").duration, kDefaultHostStall);
  EXPECT_EQ(parse_fault_spec("knee:host-stall=30@1").duration, std::chrono::milliseconds(30));
  EXPECT_THROW(parse_fault_spec("knee:host-stall=10001"), FaultSpecError);
  EXPECT_THROW(parse_fault_spec("knee:silent=5"), FaultSpecError);
  for (const char* kind : {"following-error", "heartbeat-loss", "rpdo-timeout", "over-current", "over-temperature",
                           "silent", "bus-off", "plant-divergence", "host-stall"}) {
    EXPECT_EQ(to_string(parse_fault_spec(std::string("127:") + kind).kind), kind);
  }
}

TEST(FaultSpec, ErrorsNameTheSpecAndTheProblem) {
  EXPECT_EQ(error_of("knee"), "fault spec 'knee': no ':' between the joint or node and the kind "
                              "(JOINT_OR_NODE:KIND[@TIME_s], e.g. knee:following-error@1.5)");
  EXPECT_EQ(error_of(":silent"),
            "fault spec ':silent': no joint or node before ':' (knee, ankle_pf, ankle_ie or a node-id 1..127)");
  EXPECT_EQ(error_of("hip:silent"),
            "fault spec 'hip:silent': 'hip' is neither a joint (knee, ankle_pf, ankle_ie) nor a node-id 1..127");
  EXPECT_EQ(error_of("0:silent"),
            "fault spec '0:silent': '0' is neither a joint (knee, ankle_pf, ankle_ie) nor a node-id 1..127");
  EXPECT_EQ(error_of("128:silent").substr(0, 30), "fault spec '128:silent': '128'");
  EXPECT_EQ(error_of("knee:explode"),
            "fault spec 'knee:explode': unknown kind 'explode' (known: following-error, heartbeat-loss, "
            "rpdo-timeout, over-current, over-temperature, silent, bus-off[=ms], plant-divergence, host-stall[=ms])");
  EXPECT_EQ(error_of("knee:silent@"), "fault spec 'knee:silent@': time '' after '@' is not a number of seconds 0..86400");
  EXPECT_EQ(error_of("knee:silent@-1"),
            "fault spec 'knee:silent@-1': time '-1' after '@' is not a number of seconds 0..86400");
  EXPECT_EQ(error_of("knee:silent@1s"),
            "fault spec 'knee:silent@1s': time '1s' after '@' is not a number of seconds 0..86400");
  // Bounded: not infinite, not a time no run reaches (a day at most).
  EXPECT_EQ(error_of("knee:silent@inf"),
            "fault spec 'knee:silent@inf': time 'inf' after '@' is not a number of seconds 0..86400");
  EXPECT_EQ(error_of("knee:silent@1e300"),
            "fault spec 'knee:silent@1e300': time '1e300' after '@' is not a number of seconds 0..86400");
  EXPECT_EQ(error_of("knee:silent@86400.5"),
            "fault spec 'knee:silent@86400.5': time '86400.5' after '@' is not a number of seconds 0..86400");
  EXPECT_EQ(parse_fault_spec("knee:silent@86400").at_s, 86400.0);
  EXPECT_EQ(error_of("knee:silent=5"), "fault spec 'knee:silent=5': only bus-off and host-stall take a value ('=ms'), not silent");
  EXPECT_EQ(error_of("knee:bus-off=0"),
            "fault spec 'knee:bus-off=0': bus-off duration '0' is not a whole number of milliseconds 1..3600000");
  EXPECT_EQ(error_of("knee:bus-off=1.5").substr(0, 40), "fault spec 'knee:bus-off=1.5': bus-off d");
}

}  // namespace
}  // namespace legbench::emulator
