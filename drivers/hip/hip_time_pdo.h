#pragma once
// The scenario clock of the hip-motion robot, as one RPDO on the bus.
//
// On a hip-motion bench the socket is moved by a robot, not by legbench's drives; the leg must move in
// step with it. The daemon owns the scenario time (it starts the gait at rest and warps its clock,
// plant/time_warp.h), so each cycle it sends the robot where in the scenario it is: a synchronous RPDO1
// to the robot's node (bench config hip_node, default 4), COB-ID 200h + node-id, acted on at the SYNC
// like the drives' RPDOs:
//
//   bytes 0-3  scenario time tau, UNSIGNED32, 10 us units (wraps after 11.9 h)
//   bytes 4-5  d tau / dt, INTEGER16, 1/10000 (1.0 = 10000: the scenario runs at its own speed)
//   bytes 6-7  d^2 tau / dt^2, INTEGER16, 1/1000 per second
//
// The drive emulator's hip follows it (plant::WarpedHipMotion); a real robot's controller would do the
// same with its own trajectory. The objects are legbench's own, in the manufacturer area: 2100h:01-03.
// (ScenarioClock mirrors plant::WarpSample field for field; drivers/ other than the emulator do not
// depend on plant/, so the users convert.)

#include <cstdint>
#include <optional>

#include <legbench/drivers/can/can_frame.h>
#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/drivers/canopen/pdo.h>

namespace legbench::hip {

inline constexpr std::uint16_t kScenarioClockIndex = 0x2100;
inline constexpr canopen::PdoMapping kScenarioClockMapping{
    {{kScenarioClockIndex, 0x01}, canopen::PdoValueType::u32},
    {{kScenarioClockIndex, 0x02}, canopen::PdoValueType::i16},
    {{kScenarioClockIndex, 0x03}, canopen::PdoValueType::i16},
};
inline constexpr double kTimeUnit_s = 10e-6;
inline constexpr double kRateUnit = 1e-4;
inline constexpr double kRateChangeUnit_per_s = 1e-3;
inline constexpr int kDefaultHipNode = 4;

struct ScenarioClock {
  double tau_s = 0.0;       // scenario time
  double rate = 0.0;        // d tau / dt
  double rate_per_s = 0.0;  // d^2 tau / dt^2
};

std::uint32_t scenario_clock_cob_id(canopen::NodeId node);  // 200h + node-id

// The frame for a clock reading; values out of range are clamped (tau wraps modulo 2^32 units).
can::CanFrame encode_scenario_clock(canopen::NodeId node, const ScenarioClock& clock);
// The clock reading of a frame on the node's COB-ID; nothing for another frame or a short one.
std::optional<ScenarioClock> decode_scenario_clock(canopen::NodeId node, const can::CanFrame& frame);

}  // namespace legbench::hip
