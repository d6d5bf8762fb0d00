#pragma once
// How long a frame holds the bus, and which frame wins arbitration: the virtual hub's model of the
// physical layer, also used for bus-load figures.
//
// Worst-case bit counts (every stuff bit that can occur, does). A stuff bit follows five equal bits
// and starts the next run itself, so n stuffed bits hold at most floor((n - 1) / 4) stuff bits
// (Davis, Burns, Bril, Lukkien: "Controller Area Network (CAN) schedulability analysis: refuted,
// revisited and revised", Real-Time Systems 35, 2007).
//
// Classic frame, s data bytes (s = 0 for a remote frame whatever its DLC):
//   standard: stuffed SOF 1 + ID 11 + RTR 1 + IDE 1 + r0 1 + DLC 4 + data 8s + CRC 15 = 34 + 8s
//   extended: stuffed SOF 1 + ID 11 + SRR 1 + IDE 1 + ID 18 + RTR 1 + r1 1 + r0 1 + DLC 4 + data 8s
//             + CRC 15 = 54 + 8s
//   not stuffed: CRC delimiter 1 + ACK 1 + ACK delimiter 1 + EOF 7 + intermission 3 = 13
//   bits = g + 8s + 13 + floor((g + 8s - 1) / 4), g = 34 (standard) or 54 (extended)
//   e.g. standard 8 bytes: 135 bits, extended 8 bytes: 160 bits, standard 0 bytes: 55 bits.
//
// CAN FD frame (ISO 11898-1:2015), s data bytes; an approximation in one respect only, how the
// dynamic stuff bits divide between the two phases:
//   nominal-rate arbitration phase A: SOF 1 + ID 11 + RRS 1 + IDE 1 + FDF 1 + res 1 + BRS 1 = 17
//                                     (extended: SOF + ID 11 + SRR + IDE + ID 18 + RRS + FDF + res
//                                     + BRS = 36)
//   data phase, dynamically stuffed D: ESI 1 + DLC 4 + data 8s
//   dynamic stuff bits: floor((A + D - 1) / 4) in all, floor((A - 1) / 4) of them counted in the
//                       nominal phase, the rest in the data phase
//   data phase, fixed: stuff count 4 + CRC (17 for s <= 16, else 21) + fixed stuff bits
//                      ceil((4 + CRC) / 4) + CRC delimiter 1
//   nominal trailer: ACK 1 + ACK delimiter 1 + EOF 7 + intermission 3 = 12
//   The data phase runs at the data bit rate when BRS is set, else at the nominal rate.
//
// Error frames are reports to the host, not traffic: 0 bits.

#include <chrono>
#include <cstdint>

#include <legbench/drivers/can/can_frame.h>

namespace legbench::can {

struct BitRates {
  std::uint32_t nominal_bps = 1'000'000;  // arbitration (and classic) bit rate
  std::uint32_t data_bps = 2'000'000;     // CAN FD data phase when BRS is set
};

struct FrameBits {
  std::uint32_t nominal = 0;  // bits at the nominal rate
  std::uint32_t data = 0;     // bits of the FD data phase (0 for classic frames)
  std::uint32_t total() const { return nominal + data; }
  friend bool operator==(FrameBits, FrameBits) = default;
};

FrameBits worst_case_frame_bits(const CanFrame& frame);

// Time on the bus, worst case, rounded up to whole nanoseconds.
std::chrono::nanoseconds frame_duration(const CanFrame& frame, const BitRates& rates);

// The arbitration field as the bus compares it, most significant bit first; the smaller key wins
// (dominant 0 beats recessive 1). Standard frames: ID, RTR, IDE=0. Extended frames: base ID, SRR=1,
// IDE=1, ID extension, RTR. CAN FD frames carry RRS=0 where RTR is. So a standard frame beats an
// extended frame with the same base ID, and a data frame beats a remote frame with the same ID.
std::uint32_t arbitration_key(const CanFrame& frame);

}  // namespace legbench::can
