// The supervisor: each finding from its own input, the documented priority, and the safe stop's two
// cycles.
#include <legbench/bench/run/supervisor.h>

#include <limits>

#include <gtest/gtest.h>

#include <legbench/bench/run/safe_stop.h>

namespace {

using namespace legbench::bench;
using legbench::plant::JointVector;

CycleObservation nominal() {
  CycleObservation o;
  o.target_rad = JointVector(0.2, 0.0, 0.0);
  o.actual_rad = JointVector(0.2, 0.001, 0.0);
  o.tracking = true;
  return o;
}

TEST(Supervisor, NominalCycleHasNoFinding) {
  EXPECT_FALSE(supervise(default_supervisor_limits(), nominal()));
}

TEST(Supervisor, EachCheckFindsItsOwnFault) {
  const SupervisorLimits limits = default_supervisor_limits();
  struct Case {
    void (*make)(CycleObservation&);
    StopReason reason;
    int joint;
  };
  const Case cases[] = {
      {[](CycleObservation& o) { o.stop_requested = true; }, StopReason::operator_stop, -1},
      {[](CycleObservation& o) { o.bus = BusCondition::bus_off; }, StopReason::bus_off, -1},
      {[](CycleObservation& o) { o.drives[1].fault = true; }, StopReason::drive_fault, 1},
      {[](CycleObservation& o) { o.drives[2].emcy_code = 0x8611; }, StopReason::drive_emcy, 2},
      {[](CycleObservation& o) { o.drives[0].heartbeat_lost = true; }, StopReason::heartbeat_lost, 0},
      {[](CycleObservation& o) { o.drives[1].cycles_since_tpdo = 3; }, StopReason::tpdo_missing, 1},
      {[](CycleObservation& o) { o.actual_rad[0] = 2.5; o.target_rad[0] = 2.0; }, StopReason::hard_limit, 0},
      {[](CycleObservation& o) { o.actual_rad[2] = std::numeric_limits<double>::quiet_NaN(); }, StopReason::hard_limit, 2},
      {[](CycleObservation& o) { o.actual_rad[1] = 0.06; }, StopReason::following_error, 1},
      // 30.9 deg: beyond the soft limit (30), within the hard one (32.9)
      {[](CycleObservation& o) { o.target_rad[1] = 0.54; o.actual_rad[1] = 0.54; }, StopReason::soft_limit, 1},
      {[](CycleObservation& o) { o.bus = BusCondition::error_passive; }, StopReason::bus_error_passive, -1},
      {[](CycleObservation& o) { o.overruns_in_a_row = 5; }, StopReason::loop_overruns, -1},
      {[](CycleObservation& o) { o.foreign_master = ForeignMasterFrame{0x000, 0x80, 1}; }, StopReason::foreign_master, -1},
      {[](CycleObservation& o) { o.duplicate_master_node = 127; }, StopReason::duplicate_node, -1},
      {[](CycleObservation& o) { o.drives[2].duplicate = true; }, StopReason::duplicate_node, 2},
      {[](CycleObservation& o) { o.drives[1].unexpected_boot_up = true; }, StopReason::unexpected_boot_up, 1},
      {[](CycleObservation& o) { o.drives[0].unexpected_nmt_state = 0x7F; }, StopReason::unexpected_nmt_state, 0},
      {[](CycleObservation& o) { o.drives[0].left_enabled_for = 1; }, StopReason::drive_left_enabled, 0},
      {[](CycleObservation& o) { o.drives[1].tpdo_length_pdo = 1; }, StopReason::tpdo_length, 1},
      {[](CycleObservation& o) { o.drives[2].host_late = true; o.drives[2].cycles_since_tpdo = 250; }, StopReason::host_stall, 2},
  };
  for (const Case& c : cases) {
    CycleObservation o = nominal();
    c.make(o);
    const Finding finding = supervise(limits, o);
    EXPECT_EQ(finding.reason, c.reason) << to_string(c.reason);
    EXPECT_EQ(finding.joint, c.joint) << to_string(c.reason);
    EXPECT_FALSE(describe(finding).empty());
  }
}

TEST(Supervisor, AHostLateEmulatedDriveIsNotBlamedUntilTheHostStallLimit) {
  const SupervisorLimits limits = default_supervisor_limits();
  CycleObservation o = nominal();
  o.tracking = false;  // no reference that old: as the loop has it
  o.drives[0].host_late = true;
  o.drives[0].cycles_since_tpdo = limits.host_stall_cycles - 1;
  o.drives[0].heartbeat_lost = true;
  o.drives[0].duplicate = true;  // two heartbeats in the burst a stall held back
  o.drives[0].duplicate_cob_id = 0x701;
  EXPECT_FALSE(supervise(limits, o)) << describe(supervise(limits, o));
  o.drives[0].cycles_since_tpdo = limits.host_stall_cycles;
  const Finding stalled = supervise(limits, o);
  EXPECT_EQ(stalled.reason, StopReason::host_stall);
  EXPECT_NE(describe(stalled).find("this machine's timing"), std::string::npos) << describe(stalled);
  // The same drive not host-late (a real bus; a drive that withholds its answers): as strict as ever.
  o.drives[0].host_late = false;
  o.drives[0].cycles_since_tpdo = limits.missing_tpdo_cycles;
  o.drives[0].heartbeat_lost = false;
  o.drives[0].duplicate = false;
  EXPECT_EQ(supervise(limits, o).reason, StopReason::tpdo_missing);
  o.drives[0].heartbeat_lost = true;
  EXPECT_EQ(supervise(limits, o).reason, StopReason::heartbeat_lost);
  // A duplicate by its TPDO1s (more answers than SYNCs) stops the run even when host-late.
  o.drives[0].host_late = true;
  o.drives[0].duplicate = true;
  o.drives[0].duplicate_cob_id = 0x181;
  EXPECT_EQ(supervise(limits, o).reason, StopReason::duplicate_node);
}

TEST(Supervisor, APositionBeforeHomingIsNoJointAngleAndNotJudgedAgainstTheHardLimits) {
  // An EPOS4 that was not power-cycled at the home pose reports a count far from it (0.7985 rad at
  // ankle_ie, seen in configure with a foreign slave): until that drive is homed it means nothing.
  CycleObservation o = nominal();
  o.tracking = false;
  o.actual_rad[2] = 0.7985;
  o.position_homed = {true, true, false};
  EXPECT_FALSE(supervise(default_supervisor_limits(), o));
  o.position_homed[2] = true;
  const Finding finding = supervise(default_supervisor_limits(), o);
  EXPECT_EQ(finding.reason, StopReason::hard_limit);
  EXPECT_EQ(finding.joint, 2);
}

// The target before homing is the hold at the raw count (the loop sets it to the measurement): judged
// against the soft limits it stopped a drive whose counter stood at 30 000 at power-on.
TEST(Supervisor, ATargetBeforeHomingIsNoJointAngleAndNotJudgedAgainstTheSoftLimits) {
  CycleObservation o = nominal();
  o.tracking = false;
  o.actual_rad[2] = 0.1;
  o.target_rad[2] = 0.7669;
  o.position_homed = {true, true, false};
  EXPECT_FALSE(supervise(default_supervisor_limits(), o));
  o.position_homed[2] = true;
  const Finding finding = supervise(default_supervisor_limits(), o);
  EXPECT_EQ(finding.reason, StopReason::soft_limit);
  EXPECT_EQ(finding.joint, 2);
}

TEST(Supervisor, CausesComeBeforeTheirSymptoms) {
  CycleObservation o = nominal();
  o.bus = BusCondition::bus_off;
  o.drives[0].cycles_since_tpdo = 10;  // the symptom of the bus-off
  o.actual_rad[0] = 0.5;               // and a following error
  EXPECT_EQ(supervise(default_supervisor_limits(), o).reason, StopReason::bus_off);
  o.bus = BusCondition::error_active;
  o.drives[1].fault = true;
  EXPECT_EQ(supervise(default_supervisor_limits(), o).reason, StopReason::drive_fault);
}

// Someone else on the bus is the cause of what the drives then do (a drive told to stop by another
// master leaves Operation enabled, its TPDOs stop, its following error grows).
TEST(Supervisor, AnotherMasterOrADuplicateNodeComesBeforeWhatTheDrivesDo) {
  CycleObservation o = nominal();
  o.drives[0].left_enabled_for = 1;
  o.drives[0].fault = true;
  o.drives[0].cycles_since_tpdo = 10;
  o.foreign_master = ForeignMasterFrame{0x080, 0, 0};
  EXPECT_EQ(supervise(default_supervisor_limits(), o).reason, StopReason::foreign_master);
  o.foreign_master.reset();
  o.drives[1].duplicate = true;
  EXPECT_EQ(supervise(default_supervisor_limits(), o).reason, StopReason::duplicate_node);
  o.drives[1].duplicate = false;
  EXPECT_EQ(supervise(default_supervisor_limits(), o).reason, StopReason::drive_fault);
  o.drives[0].fault = false;
  EXPECT_EQ(supervise(default_supervisor_limits(), o).reason, StopReason::drive_left_enabled);
}

TEST(Supervisor, NamesForeignNodesAndMasters) {
  EXPECT_EQ(describe(Finding{.reason = StopReason::unexpected_nmt_state, .joint = 0, .code = 0x7F, .node = 1}),
            "unexpected NMT state (pre-operational) from knee (node 1)");
  EXPECT_EQ(describe(Finding{.reason = StopReason::unexpected_boot_up, .joint = 0, .node = 1}),
            "unexpected boot-up of knee (node 1)");
  EXPECT_EQ(describe(Finding{.reason = StopReason::duplicate_node, .joint = 0, .code = 0x701, .node = 1}),
            "duplicate node id 1 on the bus (knee): two heartbeats within half its producer time");
  EXPECT_EQ(describe(Finding{.reason = StopReason::duplicate_node, .joint = 2, .code = 0x183, .node = 3}),
            "duplicate node id 3 on the bus (ankle_ie): two TPDO1 after one SYNC");
  EXPECT_EQ(describe(Finding{.reason = StopReason::duplicate_node, .node = 127}),
            "duplicate node id 127 on the bus: a heartbeat with this daemon's own node-id");
  EXPECT_EQ(describe(Finding{StopReason::foreign_master, -1, 0x000, 0x01, 0.0, 0}),
            "another master on the bus: an NMT command (start remote node, all nodes) that this daemon did not send");
  EXPECT_EQ(describe(Finding{.reason = StopReason::foreign_master, .code = 0x080}),
            "another master on the bus: a SYNC (080h) that this daemon did not send");
  EXPECT_EQ(describe(Finding{.reason = StopReason::foreign_master, .joint = 1, .code = 0x202, .node = 2}),
            "another master on the bus: an RPDO (202h) to ankle_pf (node 2) that this daemon did not send");
  EXPECT_EQ(describe(Finding{.reason = StopReason::drive_left_enabled, .joint = 0, .code = 1}),
            "knee drive left Operation enabled (now Switch on disabled) without the master asking: another master on "
            "the bus?");
  EXPECT_EQ(describe(Finding{StopReason::tpdo_length, 0, 1, 6.0, 8.0, 1}),
            "knee (node 1) sent a TPDO1 of 6 bytes, 8 mapped: not the drive this daemon configured (a duplicate node "
            "id?)");
}

TEST(Supervisor, FollowingErrorOnlyWhileTracking) {
  CycleObservation o = nominal();
  o.actual_rad[0] = 0.5;
  o.tracking = false;
  EXPECT_FALSE(supervise(default_supervisor_limits(), o));
  o.tracking = true;
  EXPECT_EQ(supervise(default_supervisor_limits(), o).reason, StopReason::following_error);
}

TEST(Supervisor, DescribesTheFindingWithItsNumbers) {
  const Finding f{StopReason::following_error, 0, 0, 0.061, 0.05};
  EXPECT_EQ(describe(f), "knee following error 0.061 rad exceeds 0.05 rad");
  EXPECT_EQ(describe(Finding{StopReason::drive_emcy, 1, 0x8611}), "ankle_pf drive sent EMCY 8611h following error");
  EXPECT_EQ(describe(Finding{StopReason::drive_fault, 2}), "ankle_ie drive is in CiA 402 Fault");
  EXPECT_EQ(describe(Finding{StopReason::drive_fault, 0, 0x2310}),
            "knee drive is in CiA 402 Fault: EMCY 2310h continuous over-current");
}

// A drive in Fault is named with the EMCY that says why: the one of this cycle, else its latest.
TEST(Supervisor, ADriveFaultCarriesItsEmcyCode) {
  CycleObservation o = nominal();
  o.drives[1].fault = true;
  EXPECT_EQ(supervise(default_supervisor_limits(), o).code, 0);
  o.drives[1].last_error_code = 0x4210;
  EXPECT_EQ(supervise(default_supervisor_limits(), o).code, 0x4210);
  o.drives[1].emcy_code = 0x8611;
  const Finding f = supervise(default_supervisor_limits(), o);
  EXPECT_EQ(f.reason, StopReason::drive_fault);
  EXPECT_EQ(f.code, 0x8611);
}

TEST(SafeStop, QuickStopThenDisableWithinTwoCycles) {
  SafeStop stop;
  EXPECT_FALSE(stop.triggered());
  stop.trigger(Finding{StopReason::drive_fault, 1}, 100);
  stop.trigger(Finding{StopReason::tpdo_missing, 2}, 101);  // an echo: ignored
  EXPECT_EQ(stop.finding().reason, StopReason::drive_fault);
  EXPECT_EQ(stop.controlword(100), legbench::cia402::controlword::kQuickStop);
  EXPECT_EQ(stop.controlword(101), legbench::cia402::controlword::kDisableVoltage);
  EXPECT_FALSE(stop.complete(101));
  EXPECT_TRUE(stop.complete(102));
}

}  // namespace
