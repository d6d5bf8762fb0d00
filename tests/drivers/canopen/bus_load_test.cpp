// The worst-case bus-load calculator: bits per frame against bit_timing.h and a hand count, the
// legbench default at 2 ms and 1 ms SYNC computed by hand, the budget check and its explanation,
// the SYNC-cycle burst (with staggered SYNC start values, interference and blocking), refused
// configurations, and the calculator against the virtual hub's own accounting of the same frames.

#include <legbench/drivers/canopen/bus_load.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <legbench/drivers/can/bit_timing.h>
#include <legbench/drivers/can/virtual_bus.h>
#include <legbench/drivers/can/virtual_hub.h>
#include <legbench/drivers/canopen/heartbeat.h>
#include <legbench/drivers/canopen/nmt.h>
#include <legbench/drivers/canopen/sync.h>

namespace legbench::canopen {
namespace {

using namespace std::chrono_literals;

// ---- hand counts (ISO 11898-1, worst-case stuffing) --------------------------------------------
// A classic standard data frame with s bytes:
//   stuffed region: SOF 1 + ID 11 + RTR 1 + IDE 1 + r0 1 + DLC 4 + CRC 15 = 34, plus 8s data bits;
//   at most floor((34 + 8s - 1) / 4) stuff bits in it;
//   not stuffed: CRC delimiter 1 + ACK 1 + ACK delimiter 1 + EOF 7 + intermission (IFS) 3 = 13.
// 34 + 13 = 47 fixed bits. bit_timing.h counts the intermission, so nothing is added on top.
constexpr std::uint32_t hand_bits(std::uint32_t bytes) {
  const std::uint32_t stuffed = 34 + 8 * bytes;
  return 47 + 8 * bytes + (stuffed - 1) / 4;
}
static_assert(hand_bits(8) == 47 + 64 + 24);  // = 135
static_assert(hand_bits(1) == 47 + 8 + 10);   // = 65: heartbeat, SYNC with counter
static_assert(hand_bits(0) == 47 + 0 + 8);    // = 55: SYNC

constexpr double kPdo = 135;
constexpr double kHeartbeat = 65;
constexpr double kSync = 55;
constexpr double kSyncWithCounter = 65;

const BusLoadRow& row(const BusLoadReport& report, const std::string& frame) {
  const auto found =
      std::find_if(report.rows.begin(), report.rows.end(), [&](const BusLoadRow& r) { return r.frame == frame; });
  if (found == report.rows.end()) throw std::runtime_error("no row " + frame);
  return *found;
}

double sum_bits_per_s(const BusLoadReport& report, LoadSource source) {
  double sum = 0;
  for (const BusLoadRow& r : report.rows) {
    if (r.source == source) sum += r.bits_per_s;
  }
  return sum;
}

TEST(BusLoad, AnEightByteStandardFrameCostsWhatBitTimingCounts) {
  const std::vector<std::uint8_t> eight(8, 0);
  const CanFrame frame = CanFrame::data(0x181, IdFormat::standard, eight);
  EXPECT_EQ(can::worst_case_frame_bits(frame).total(), hand_bits(8));
  EXPECT_EQ(hand_bits(8), 135U);
  EXPECT_EQ(can::worst_case_frame_bits(encode_sync()).total(), hand_bits(0));
  EXPECT_EQ(can::worst_case_frame_bits(encode_sync(1)).total(), hand_bits(1));
  EXPECT_EQ(can::worst_case_frame_bits(encode_heartbeat(1, NmtState::operational)).total(), hand_bits(1));

  const BusLoadReport report = calculate_bus_load(legbench_default_config());
  EXPECT_EQ(row(report, "TPDO1 node 1").bits_per_frame, can::worst_case_frame_bits(frame).total());
  EXPECT_EQ(row(report, "RPDO1 node 2").bits_per_frame, 135U);
  EXPECT_EQ(row(report, "SYNC").bits_per_frame, 55U);
  EXPECT_EQ(row(report, "heartbeat node 3").bits_per_frame, 65U);
  EXPECT_EQ(row(report, "heartbeat master").bits_per_frame, 65U);
  EXPECT_EQ(row(report, "heartbeat master").can_id, 0x77FU);

  // Every length 0..8, and an extended identifier, through the calculator.
  for (std::uint32_t bytes = 0; bytes <= 8; ++bytes) {
    BusLoadConfig config{.sync_period = 1ms};
    config.nodes.push_back({.node = 1, .pdos = {{.number = 1, .data_bytes = bytes}}});
    EXPECT_EQ(row(calculate_bus_load(config), "TPDO1 node 1").bits_per_frame, hand_bits(bytes)) << bytes;
  }
  BusLoadConfig extended{.sync_period = 1ms};
  extended.nodes.push_back(
      {.node = 1, .pdos = {{.number = 1, .cob_id = PdoCobId{.can_id = 0x1234567, .extended = true}}}});
  EXPECT_EQ(row(calculate_bus_load(extended), "TPDO1 node 1").bits_per_frame, 160U);  // bit_timing.h's example
}

TEST(BusLoad, TheDefaultIsThreeDrivesWithTpdo2EveryFifthSync) {
  const BusLoadConfig config = legbench_default_config();
  EXPECT_EQ(config.bitrate_bps, 1'000'000U);
  EXPECT_EQ(config.sync_period, 2ms);
  EXPECT_EQ(config.sync_counter_overflow, 0);
  EXPECT_EQ(config.master_heartbeat_period, 100ms);
  ASSERT_EQ(config.nodes.size(), 3U);
  for (const NodeLoad& node : config.nodes) {
    EXPECT_EQ(node.heartbeat_period, 100ms);
    ASSERT_EQ(node.pdos.size(), 3U);
    EXPECT_EQ(node.pdos[0].direction, PdoDirection::receive);
    EXPECT_EQ(node.pdos[2].transmission, PdoTransmission{SyncEvery{5}});
  }
  EXPECT_EQ(kDefaultTpdo2EveryN, 5U);
  EXPECT_THROW((void)legbench_default_config({1, 2, 3}, 2ms, 0), std::invalid_argument);
  EXPECT_THROW((void)legbench_default_config({1, 2, 3}, 2ms, 241), std::invalid_argument);
}

TEST(BusLoad, DefaultConfigAtTwoMillisecondSync) {
  const BusLoadReport report = calculate_bus_load(legbench_default_config({1, 2, 3}, 2ms, 5));
  // By hand, per second: 500 SYNC cycles.
  //   SYNC          500 x  55 =  27 500
  //   RPDO1   3 x   500 x 135 = 202 500
  //   TPDO1   3 x   500 x 135 = 202 500
  //   TPDO2   3 x   100 x 135 =  40 500
  //   heartbeat 4 x  10 x  65 =   2 600
  //   total                     475 600 bits/s = 47.56 % of 1 Mbit/s; 3840 frames/s
  EXPECT_EQ(report.rows.size(), 1U + 3 * 4 + 1);
  EXPECT_DOUBLE_EQ(row(report, "SYNC").frames_per_s, 500);
  EXPECT_DOUBLE_EQ(row(report, "SYNC").bits_per_s, 500 * kSync);
  EXPECT_DOUBLE_EQ(row(report, "RPDO1 node 1").bits_per_s, 500 * kPdo);
  EXPECT_DOUBLE_EQ(row(report, "TPDO2 node 3").frames_per_s, 100);
  EXPECT_DOUBLE_EQ(row(report, "TPDO2 node 3").bus_share, 100 * kPdo / 1e6);
  EXPECT_DOUBLE_EQ(row(report, "heartbeat node 2").frames_per_s, 10);
  EXPECT_DOUBLE_EQ(sum_bits_per_s(report, LoadSource::rpdo), 3 * 500 * kPdo);
  EXPECT_DOUBLE_EQ(sum_bits_per_s(report, LoadSource::tpdo), 3 * 500 * kPdo + 3 * 100 * kPdo);
  EXPECT_DOUBLE_EQ(sum_bits_per_s(report, LoadSource::heartbeat), 4 * 10 * kHeartbeat);
  EXPECT_DOUBLE_EQ(report.total_bits_per_s, 27'500 + 202'500 + 202'500 + 40'500 + 2'600);
  EXPECT_DOUBLE_EQ(report.total_bits_per_s, 475'600);
  EXPECT_DOUBLE_EQ(report.total_frames_per_s, 500 + 1500 + 1500 + 300 + 40);
  EXPECT_DOUBLE_EQ(report.load_fraction, 0.4756);

  // The worst cycle: SYNC + 3 RPDO1 + 3 TPDO1 + 3 TPDO2 (every 5th cycle carries all three) =
  // 55 + 9 x 135 = 1270 bits of the 2000 a 2 ms cycle holds; plus one heartbeat (lowest priority)
  // that may be on the bus at the SYNC: 1335 bits.
  EXPECT_DOUBLE_EQ(report.cycle_capacity_bits, 2000);
  EXPECT_EQ(report.worst_cycle_bits, 55U + 9 * 135);
  EXPECT_DOUBLE_EQ(report.worst_cycle_fraction, 1270.0 / 2000);
  EXPECT_EQ(report.cycle_interference_bits, 0U);
  EXPECT_EQ(report.cycle_blocking_bits, 65U);
  EXPECT_EQ(report.worst_cycle_completion_bits, 1335U);
  EXPECT_DOUBLE_EQ(report.worst_cycle_completion_fraction, 0.6675);
  EXPECT_EQ(report.worst_cycle_counter, 0);
  EXPECT_EQ(row(report, "TPDO2 node 2").cycle_role, CycleRole::burst);
  EXPECT_EQ(row(report, "heartbeat master").cycle_role, CycleRole::blocking);

  EXPECT_TRUE(report.within(0.70));
  EXPECT_FALSE(report.within(0.60));        // the cycle, 66.75 %
  EXPECT_TRUE(report.within(0.50, 0.70));   // load 47.56 %
  EXPECT_FALSE(report.within(0.45, 0.70));
}

TEST(BusLoad, DefaultConfigAtOneMillisecondSync) {
  const BusLoadReport report = calculate_bus_load(legbench_default_config({1, 2, 3}, 1ms, 5));
  // By hand, per second: 1000 SYNC cycles.
  //   SYNC          1000 x  55 =  55 000
  //   RPDO1   3 x   1000 x 135 = 405 000
  //   TPDO1   3 x   1000 x 135 = 405 000
  //   TPDO2   3 x    200 x 135 =  81 000
  //   heartbeat 4 x   10 x  65 =   2 600
  //   total                      948 600 bits/s = 94.86 %; 7640 frames/s
  EXPECT_DOUBLE_EQ(report.total_bits_per_s, 55'000 + 405'000 + 405'000 + 81'000 + 2'600);
  EXPECT_DOUBLE_EQ(report.total_bits_per_s, 948'600);
  EXPECT_DOUBLE_EQ(report.total_frames_per_s, 1000 + 3000 + 3000 + 600 + 40);
  EXPECT_DOUBLE_EQ(report.load_fraction, 0.9486);
  // The same 1270-bit burst does not fit into the 1000 bit times of a 1 ms cycle.
  EXPECT_DOUBLE_EQ(report.cycle_capacity_bits, 1000);
  EXPECT_EQ(report.worst_cycle_bits, 1270U);
  EXPECT_DOUBLE_EQ(report.worst_cycle_fraction, 1.27);
  EXPECT_EQ(report.worst_cycle_completion_bits, 1335U);
  EXPECT_DOUBLE_EQ(report.worst_cycle_completion_fraction, 1.335);
  EXPECT_FALSE(report.within(0.70));
  EXPECT_FALSE(report.within(1.0));

  // TPDO2 every 10th SYNC instead: 948 600 - 3 x 100 x 135 = 908 100.
  EXPECT_DOUBLE_EQ(calculate_bus_load(legbench_default_config({1, 2, 3}, 1ms, 10)).total_bits_per_s, 908'100);
  // TPDO2 every SYNC at 2 ms (as cia402/default_pdos.h configures it today): 27 500 + 9 x 500 x 135 + 2 600.
  EXPECT_DOUBLE_EQ(calculate_bus_load(legbench_default_config({1, 2, 3}, 2ms, 1)).total_bits_per_s, 637'600);
}

TEST(BusLoad, TheBudgetRefusesOneMillisecondAndNamesTheCostliestFrames) {
  const BusLoadReport report = calculate_bus_load(legbench_default_config({1, 2, 3}, 1ms, 5));
  ASSERT_FALSE(report.within(0.70));
  const std::string text = report.explain(0.70);
  const std::string verdict = text.substr(0, text.find('\n'));
  EXPECT_EQ(verdict.rfind("refused: over the bus-load budget of 70.00 %:", 0), 0U) << verdict;
  EXPECT_NE(verdict.find("load 94.86 % > 70.00 %"), std::string::npos) << verdict;
  EXPECT_NE(verdict.find("worst SYNC cycle 133.50 % of 1 ms > 70.00 %"), std::string::npos) << verdict;
  // The costliest, in order: RPDO1 and TPDO1 of the three drives, then TPDO2.
  const auto costliest = verdict.find("costliest: ");
  ASSERT_NE(costliest, std::string::npos) << verdict;
  EXPECT_EQ(verdict.substr(costliest),
            "costliest: RPDO1 x3 405000 bits/s (40.50 %), TPDO1 x3 405000 bits/s (40.50 %), TPDO2 x3 81000 bits/s "
            "(8.10 %)");
  // The table: every frame with its cost, costliest first, and the cycle broken down.
  EXPECT_NE(text.find("RPDO1 node 1"), std::string::npos);
  // Rows by their own cost: a TPDO2 (200/s) costs less than the SYNC (1000/s), more than a heartbeat.
  EXPECT_LT(text.find("RPDO1 node 1"), text.find("SYNC  "));
  EXPECT_LT(text.find("SYNC  "), text.find("TPDO2 node 1"));
  EXPECT_LT(text.find("TPDO2 node 1"), text.find("heartbeat node 1"));
  EXPECT_NE(text.find("total"), std::string::npos);
  EXPECT_NE(text.find("948600"), std::string::npos);
  EXPECT_NE(text.find("94.86 %"), std::string::npos);
  EXPECT_NE(text.find("burst 1270 bits (127.00 %: SYNC 55, RPDO1 x3 405, TPDO1 x3 405, TPDO2 x3 405)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("+ blocking 65 (one heartbeat) = 1335 bits (133.50 %)"), std::string::npos) << text;

  const BusLoadReport fits = calculate_bus_load(legbench_default_config({1, 2, 3}, 2ms, 5));
  EXPECT_EQ(fits.explain(0.70).rfind("within the bus-load budget of 70.00 %: load 47.56 %, worst SYNC cycle 66.75 %",
                                     0),
            0U)
      << fits.explain(0.70);
  EXPECT_EQ(fits.explain(), fits.explain(0.70).substr(fits.explain(0.70).find('\n') + 1));
}

// Nine more 8-byte TPDOs every 10th SYNC at 2 ms: light on average, too much at once.
BusLoadConfig crowded_cycle() {
  BusLoadConfig config = legbench_default_config({1, 2, 3}, 2ms, 10);
  for (NodeLoad& node : config.nodes) {
    node.pdos.push_back({.number = 3, .transmission = SyncEvery{10}});
    node.pdos.push_back({.number = 4, .transmission = SyncEvery{10}});
  }
  return config;
}

TEST(BusLoad, ALightLoadCanStillOverflowOneCycle) {
  const BusLoadReport report = calculate_bus_load(crowded_cycle());
  // 27 500 + 405 000 (RPDO1, TPDO1) + 9 x 50 x 135 (TPDO2-4) + 2 600 = 495 850: 49.585 %.
  EXPECT_DOUBLE_EQ(report.total_bits_per_s, 495'850);
  // One cycle in ten: 55 + 6 x 135 + 9 x 135 = 2080 bits > 2000.
  EXPECT_EQ(report.worst_cycle_bits, 2080U);
  EXPECT_DOUBLE_EQ(report.worst_cycle_fraction, 1.04);
  EXPECT_EQ(report.worst_cycle_completion_bits, 2145U);
  EXPECT_TRUE(report.within(0.70, 1.10));
  EXPECT_FALSE(report.within(0.70));
  const std::string verdict = report.explain(0.70).substr(0, report.explain(0.70).find('\n'));
  EXPECT_EQ(verdict.find(": load "), std::string::npos) << verdict;  // only the cycle is over
  EXPECT_NE(verdict.find("worst SYNC cycle 107.25 % of 2 ms > 70.00 %"), std::string::npos) << verdict;
}

TEST(BusLoad, SyncStartValuesStaggerTheCycles) {
  // SYNC with a counter 1..10; node n sends TPDO2, 3, 4 at counters n, n + 3, n + 6 (mod 10): each
  // of counters 1..9 carries one of the nine, counter 10 none.
  BusLoadConfig config = crowded_cycle();
  config.sync_counter_overflow = 10;
  for (NodeLoad& node : config.nodes) {
    const auto n = static_cast<std::uint8_t>(node.node.value());
    node.pdos[2].transmission = SyncEvery{10, n};
    node.pdos[3].transmission = SyncEvery{10, static_cast<std::uint8_t>(n + 3)};
    node.pdos[4].transmission = SyncEvery{10, static_cast<std::uint8_t>(n + 6)};
  }
  const BusLoadReport report = calculate_bus_load(config);
  // SYNC now 65 bits: + 500 x 10 bits/s.
  EXPECT_DOUBLE_EQ(report.total_bits_per_s, 495'850 + 500 * (kSyncWithCounter - kSync));
  EXPECT_EQ(row(report, "SYNC (counter)").bits_per_frame, 65U);
  EXPECT_EQ(report.worst_cycle_bits, 65U + 6 * 135 + 135);  // 1010
  EXPECT_EQ(report.worst_cycle_completion_bits, 1010U + 65);
  EXPECT_EQ(report.worst_cycle_counter, 1);
  EXPECT_EQ(row(report, "TPDO2 node 1").cycle_role, CycleRole::burst);
  EXPECT_EQ(row(report, "TPDO2 node 2").cycle_role, CycleRole::idle);
  EXPECT_EQ(row(report, "TPDO2 node 2").frames_in_worst_cycle, 0U);
  EXPECT_EQ(row(report, "TPDO4 node 3").cycle_role, CycleRole::idle);
  EXPECT_TRUE(report.within(0.70));

  // The default's TPDO2 every 5th SYNC, staggered over a counter of 5 (or any multiple of 5).
  BusLoadConfig staggered = legbench_default_config({1, 2, 3}, 2ms, 5);
  staggered.sync_counter_overflow = 5;
  for (NodeLoad& node : staggered.nodes) {
    node.pdos[2].transmission = SyncEvery{5, static_cast<std::uint8_t>(node.node.value())};
  }
  const BusLoadReport stagger_report = calculate_bus_load(staggered);
  EXPECT_EQ(stagger_report.worst_cycle_bits, 65U + 6 * 135 + 135);
  EXPECT_DOUBLE_EQ(stagger_report.total_bits_per_s, 475'600 + 500 * 10);

  // A counter that N does not divide does not keep the phase: all three may meet again.
  staggered.sync_counter_overflow = 7;
  EXPECT_EQ(calculate_bus_load(staggered).worst_cycle_bits, 65U + 9 * 135);
  // Without a counter the start values mean nothing.
  staggered.sync_counter_overflow = 0;
  EXPECT_EQ(calculate_bus_load(staggered).worst_cycle_bits, 55U + 9 * 135);
}

TEST(BusLoad, HigherPriorityFramesInterfereAndOneLowerPriorityFrameBlocks) {
  BusLoadConfig config = legbench_default_config({1, 2, 3}, 2ms, 5);
  // EMCY (81h + n: above every PDO) at most every 10 ms per drive: one per drive per 2 ms cycle.
  for (NodeLoad& node : config.nodes) node.emcy_min_interval = 10ms;
  // SDO (580h/600h + n: below every PDO) 200 frames/s; an 8-byte frame blocks longer than a heartbeat.
  config.sdo_frames_per_s = 200;
  // An event-driven TPDO3 on node 1 (381h: below the burst), inhibit time 5 ms, event timer 50 ms.
  config.nodes[0].pdos.push_back({.number = 3, .transmission = EventDriven{.inhibit_time = 5ms, .event_timer = 50ms}});
  const BusLoadReport report = calculate_bus_load(config);
  EXPECT_DOUBLE_EQ(row(report, "EMCY node 2").frames_per_s, 100);
  EXPECT_EQ(row(report, "EMCY node 2").can_id, 0x082U);
  EXPECT_DOUBLE_EQ(row(report, "SDO allowance").bits_per_s, 200 * kPdo);
  EXPECT_DOUBLE_EQ(row(report, "TPDO3 node 1").frames_per_s, 200);  // the inhibit time bounds it
  // 475 600 + EMCY 3 x 100 x 135 + SDO 200 x 135 + TPDO3 200 x 135 = 475 600 + 40 500 + 27 000 + 27 000.
  EXPECT_DOUBLE_EQ(report.total_bits_per_s, 570'100);
  EXPECT_EQ(report.worst_cycle_bits, 1270U);
  EXPECT_EQ(report.cycle_interference_bits, 3U * 135);
  EXPECT_EQ(report.cycle_blocking_bits, 135U);
  EXPECT_EQ(report.worst_cycle_completion_bits, 1270U + 405 + 135);
  EXPECT_EQ(row(report, "EMCY node 1").cycle_role, CycleRole::interference);
  EXPECT_EQ(row(report, "EMCY node 1").frames_in_worst_cycle, 1U);
  EXPECT_EQ(row(report, "SDO allowance").cycle_role, CycleRole::blocking);
  EXPECT_EQ(row(report, "TPDO3 node 1").cycle_role, CycleRole::blocking);
  EXPECT_NE(report.explain().find("+ interference 405 (EMCY x3 405) + blocking 135"), std::string::npos)
      << report.explain();

  // EMCY as often as every 1 ms: two per drive can fall into a 2 ms cycle.
  for (NodeLoad& node : config.nodes) node.emcy_min_interval = 1ms;
  EXPECT_EQ(calculate_bus_load(config).cycle_interference_bits, 6U * 135);
  // An SDO allowance of 1000 frames/s is two frames in a 2 ms cycle; above the burst's last frame
  // (a PDO on 600h) it interferes.
  BusLoadConfig sdo_heavy = legbench_default_config({1, 2, 3}, 2ms, 5);
  sdo_heavy.sdo_frames_per_s = 1000;
  sdo_heavy.nodes[2].pdos.push_back({.direction = PdoDirection::receive, .number = 5,
                                     .cob_id = PdoCobId{.can_id = 0x650}, .data_bytes = 2});
  const BusLoadReport sdo_report = calculate_bus_load(sdo_heavy);
  EXPECT_EQ(sdo_report.cycle_interference_bits, 2U * 135);
  EXPECT_EQ(sdo_report.worst_cycle_bits, 1270U + hand_bits(2));
}

// Why legbench reads neither the following error 60F4h nor the temperature 3201h:02 in a PDO (docs/drives.md,
// "Default PDO mapping and bus load"), and what its low-rate SDO reads of the temperature cost.
TEST(BusLoad, WhatTheDrivesOwnFollowingErrorAndTemperatureWouldCost) {
  // A synchronous TPDO3 with 60F4h (i32) on each drive, every SYNC or every Nth: the worst cycle carries
  // all three (no SYNC counter, no staggering), 3 x 95 bits more: 1270 + 285 + heartbeat 65 = 1620 bits.
  for (const unsigned every_n : {1U, 5U, 240U}) {
    BusLoadConfig config = legbench_default_config({1, 2, 3}, 2ms, 5);
    for (NodeLoad& node : config.nodes) {
      node.pdos.push_back({.number = 3, .data_bytes = 4, .transmission = SyncEvery{every_n}});
    }
    const BusLoadReport report = calculate_bus_load(config);
    EXPECT_EQ(hand_bits(4), 95U);
    EXPECT_EQ(report.worst_cycle_completion_bits, 1270U + 3 * 95 + 65) << every_n;
    EXPECT_DOUBLE_EQ(report.worst_cycle_completion_fraction, 0.81) << every_n;
    EXPECT_FALSE(report.within(0.70)) << every_n;
  }
  // The temperature by SDO, one drive every 0.5 s / 3 (request and response: 6 frames/s): 810 bit/s of
  // load; as an allowance the calculator must assume an SDO frame on the bus at the SYNC (it loses
  // arbitration to every PDO, but CAN does not preempt): blocking 135 bits instead of a heartbeat's 65.
  BusLoadConfig polled = legbench_default_config({1, 2, 3}, 2ms, 5);
  polled.sdo_frames_per_s = 6;
  const BusLoadReport report = calculate_bus_load(polled);
  EXPECT_DOUBLE_EQ(report.total_bits_per_s, 475'600 + 6 * 135);
  EXPECT_EQ(report.cycle_blocking_bits, 135U);
  EXPECT_DOUBLE_EQ(report.worst_cycle_completion_fraction, 0.7025);
}

TEST(BusLoad, WorstCaseTransmissionOfPdoParameters) {
  EXPECT_EQ(worst_case_transmission({.cob_id = {}, .transmission_type = 1}), PdoTransmission{SyncEvery{1}});
  EXPECT_EQ(worst_case_transmission({.cob_id = {}, .transmission_type = 240}), PdoTransmission{SyncEvery{240}});
  EXPECT_EQ(worst_case_transmission({.cob_id = {}, .transmission_type = 0}), PdoTransmission{SyncEvery{1}});
  EXPECT_EQ(worst_case_transmission(
                {.cob_id = {}, .transmission_type = 255, .inhibit_time_100us = 50, .event_timer_ms = 20}),
            PdoTransmission{(EventDriven{.inhibit_time = 5ms, .event_timer = 20ms})});
  EXPECT_EQ(worst_case_transmission({.cob_id = {}, .transmission_type = 254, .event_timer_ms = 20}),
            PdoTransmission{EventDriven{.event_timer = 20ms}});
  EXPECT_EQ(worst_case_transmission({.cob_id = {}, .transmission_type = 252}), std::nullopt);
  EXPECT_EQ(worst_case_transmission({.cob_id = {}, .transmission_type = 253}), std::nullopt);
  EXPECT_EQ(worst_case_transmission({.cob_id = {}, .transmission_type = 241}), std::nullopt);

  // Only an event timer: its period is the rate.
  BusLoadConfig config;
  config.nodes.push_back({.node = 4, .pdos = {{.number = 1, .transmission = EventDriven{.event_timer = 20ms}}}});
  const BusLoadReport report = calculate_bus_load(config);
  EXPECT_DOUBLE_EQ(row(report, "TPDO1 node 4").frames_per_s, 50);
  EXPECT_EQ(row(report, "TPDO1 node 4").can_id, 0x184U);
  EXPECT_EQ(report.worst_cycle_bits, 0U);  // no SYNC, no cycle
  EXPECT_TRUE(report.within(0.01));
  EXPECT_NE(report.explain().find("no SYNC"), std::string::npos);
}

TEST(BusLoad, APdoSwitchedOffCostsNothing) {
  BusLoadConfig config = legbench_default_config({1}, 2ms, 5);
  config.nodes[0].pdos[2].cob_id = PdoCobId{.can_id = 0x281, .valid = false};
  const BusLoadReport report = calculate_bus_load(config);
  EXPECT_EQ(std::count_if(report.rows.begin(), report.rows.end(),
                          [](const BusLoadRow& r) { return r.kind == "TPDO2"; }),
            0);
  EXPECT_DOUBLE_EQ(report.total_bits_per_s, 27'500 + 2 * 500 * kPdo + 2 * 10 * kHeartbeat);
}

TEST(BusLoad, ConfigurationsThatCannotBeEvaluatedAreRefusedByName) {
  const auto refused = [](const BusLoadConfig& config) -> std::string {
    try {
      (void)calculate_bus_load(config);
    } catch (const std::invalid_argument& error) {
      return error.what();
    }
    return "accepted";
  };
  const BusLoadConfig base = legbench_default_config({1, 2, 3}, 2ms, 5);

  BusLoadConfig c = base;
  c.bitrate_bps = 0;
  EXPECT_NE(refused(c).find("bit rate 0"), std::string::npos);
  c = base;
  c.sync_period = -1ms;
  EXPECT_NE(refused(c).find("SYNC period is negative"), std::string::npos);
  c = base;
  c.sync_period = 0ns;
  EXPECT_NE(refused(c).find("RPDO1 node 1: synchronous, but there is no SYNC"), std::string::npos) << refused(c);
  c = base;
  c.sync_counter_overflow = 1;
  EXPECT_NE(refused(c).find("counter overflow value 1"), std::string::npos);
  c = base;
  c.nodes[1].pdos[2].transmission = SyncEvery{0};
  EXPECT_NE(refused(c).find("TPDO2 node 2: synchronous every 0th SYNC"), std::string::npos) << refused(c);
  c.nodes[1].pdos[2].transmission = SyncEvery{241};
  EXPECT_NE(refused(c).find("TPDO2 node 2"), std::string::npos);
  c = base;
  c.sync_counter_overflow = 10;
  c.nodes[0].pdos[2].transmission = SyncEvery{5, 11};
  EXPECT_NE(refused(c).find("never be sent"), std::string::npos) << refused(c);
  c.nodes[0].pdos[2].transmission = SyncEvery{5, 0};
  EXPECT_NE(refused(c).find("SYNC start value 0"), std::string::npos) << refused(c);
  c = base;
  c.nodes[2].pdos[0].data_bytes = 9;
  EXPECT_NE(refused(c).find("RPDO1 node 3: 9 data bytes"), std::string::npos) << refused(c);
  c = base;
  c.nodes[0].pdos.push_back({.number = 5});
  EXPECT_NE(refused(c).find("TPDO5 node 1: PDOs above 4 have no pre-defined COB-ID"), std::string::npos) << refused(c);
  c = base;
  c.nodes[0].pdos.push_back({.number = 513, .cob_id = PdoCobId{.can_id = 0x390}});
  EXPECT_NE(refused(c).find("PDO numbers run 1..512"), std::string::npos) << refused(c);
  c = base;
  c.nodes[0].pdos.push_back({.number = 3, .transmission = EventDriven{}});
  EXPECT_NE(refused(c).find("TPDO3 node 1: event-driven with neither"), std::string::npos) << refused(c);
  c = base;
  c.nodes[0].pdos.push_back({.number = 3, .cob_id = PdoCobId{.can_id = 0x182}});
  EXPECT_NE(refused(c).find("identifier 182h is used by both TPDO3 node 1 and TPDO1 node 2"), std::string::npos)
      << refused(c);
  c = base;
  c.nodes.push_back(c.nodes[0]);
  EXPECT_NE(refused(c).find("node 1 is configured twice"), std::string::npos) << refused(c);
  c = base;
  c.master_node = 2;
  EXPECT_NE(refused(c).find("identifier 702h is used by both heartbeat node 2 and heartbeat master"),
            std::string::npos)
      << refused(c);
  c = base;
  c.nodes[0].pdos.push_back({.number = 3, .cob_id = PdoCobId{.can_id = 0x800}});
  EXPECT_NE(refused(c).find("does not fit 11 bits"), std::string::npos) << refused(c);
}

// ---- the calculator against the virtual hub ------------------------------------------------------

std::string unique_socket_path() {
  static std::atomic<int> counter{0};
  return "/tmp/lb-busload-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".sock";
}

// Sends, waiting out the hub's back-pressure for at most 20 s.
bool send(can::Bus& bus, const CanFrame& frame) {
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  for (;;) {
    const can::SendResult result = bus.send(frame);
    if (result.ok()) return true;
    if (result.status != can::SendStatus::would_block || std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(100us);
  }
}

template <typename Condition>
bool eventually(Condition condition) {
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(1ms);
  }
  return true;
}

class BusLoadAgainstTheHub : public ::testing::TestWithParam<std::chrono::milliseconds> {};

// One simulated second of the default configuration, frame by frame, through a VirtualHub without
// pacing: the master (SYNC, RPDO1 to each drive, its heartbeat) and three drives (TPDO1 after every
// SYNC, TPDO2 after every 5th, heartbeats), each its own client. The hub's bit count is the
// calculator's bits per second.
TEST_P(BusLoadAgainstTheHub, OneSecondOfTheDefaultConfigurationCostsWhatTheCalculatorSays) {
  const std::chrono::nanoseconds period = GetParam();
  const std::vector<NodeId> drives{1, 2, 3};
  const BusLoadReport report = calculate_bus_load(legbench_default_config(drives, period, 5));

  can::VirtualHubOptions options;
  options.socket_path = unique_socket_path();
  options.pacing = false;
  can::VirtualHub hub(options);
  hub.start();
  can::VirtualBus master(hub.socket_path());
  std::vector<std::unique_ptr<can::VirtualBus>> drive_buses;
  for (std::size_t i = 0; i < drives.size(); ++i) {
    drive_buses.push_back(std::make_unique<can::VirtualBus>(hub.socket_path()));
  }
  ASSERT_TRUE(eventually([&] { return hub.stats().clients == drives.size() + 1; }));

  SyncProducer sync(period);
  HeartbeatProducer master_heartbeat(127, 100ms, NmtState::operational);
  std::vector<HeartbeatProducer> drive_heartbeats;
  for (const NodeId node : drives) drive_heartbeats.emplace_back(node, 100ms, NmtState::operational);

  const std::vector<std::uint8_t> eight{0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88};
  const auto cycles = static_cast<unsigned>(1s / period);
  std::uint64_t sent = 0;
  std::uint64_t sent_bits = 0;
  const auto put = [&](can::Bus& bus, const CanFrame& frame) {
    ASSERT_TRUE(send(bus, frame)) << frame;
    ++sent;
    sent_bits += can::worst_case_frame_bits(frame).total();
  };
  for (unsigned cycle = 0; cycle < cycles; ++cycle) {
    const std::chrono::nanoseconds now = cycle * period;
    const auto sync_frame = sync.due(now);
    ASSERT_TRUE(sync_frame.has_value());
    put(master, *sync_frame);
    for (const NodeId node : drives) {
      put(master, CanFrame::data(kCobIdRpdo1Base + node.value(), IdFormat::standard, eight));
    }
    for (std::size_t i = 0; i < drives.size(); ++i) {
      put(*drive_buses[i], CanFrame::data(kCobIdTpdo1Base + drives[i].value(), IdFormat::standard, eight));
      if (cycle % 5 == 0) {
        put(*drive_buses[i], CanFrame::data(kCobIdTpdo2Base + drives[i].value(), IdFormat::standard, eight));
      }
      if (const auto heartbeat = drive_heartbeats[i].due(now)) put(*drive_buses[i], *heartbeat);
    }
    if (const auto heartbeat = master_heartbeat.due(now)) put(master, *heartbeat);
  }
  ASSERT_TRUE(eventually([&] { return hub.stats().frames == sent && hub.stats().pending == 0; }))
      << hub.command("stats");
  const can::HubStats stats = hub.stop();

  EXPECT_EQ(static_cast<double>(sent), report.total_frames_per_s);
  EXPECT_EQ(stats.frames, sent);
  EXPECT_EQ(stats.bits, sent_bits);
  EXPECT_EQ(static_cast<double>(stats.bits), report.total_bits_per_s);  // 1 s of traffic
  // 1 Mbit/s: one microsecond per bit.
  EXPECT_EQ(stats.busy, std::chrono::microseconds(static_cast<std::int64_t>(report.total_bits_per_s)));
  EXPECT_DOUBLE_EQ(static_cast<double>(stats.busy.count()) / 1e9, report.load_fraction);
}

INSTANTIATE_TEST_SUITE_P(SyncPeriods, BusLoadAgainstTheHub, ::testing::Values(2ms, 1ms),
                         [](const ::testing::TestParamInfo<std::chrono::milliseconds>& info) {
                           return "Sync" + std::to_string(info.param.count()) + "ms";
                         });

}  // namespace
}  // namespace legbench::canopen
