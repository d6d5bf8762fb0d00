#pragma once
// TemperaturePoll: each drive's motor (winding) temperature, 3201h:02 (cia402/objects.h, epos4), read by
// SDO at a low rate while the run goes on. An EPOS4 has no temperature in the legbench PDOs, and a PDO
// for it does not fit the SYNC cycle's bus-load budget (docs/drives.md, "Default PDO mapping and bus load"), so
// the loop reads it through the master's SDO queue without ever waiting for it:
//
//   - one read in flight on the whole bus at a time, the drives in turn: at 2 ms and the default 0.5 s
//     per drive one read every 83 cycles (6 reads, 12 SDO frames a second for three drives);
//   - after_exchange(), once per cycle right after the SYNC: it picks up the answer of the read in flight
//     and queues the next one when it is due, then has the master send it at once, so that the request
//     follows the SYNC burst (the drives' TPDOs win arbitration over it) instead of going out ahead of
//     the next cycle's RPDOs and SYNC;
//   - an answer is taken at the earliest two cycles after its request: in lockstep the exchange of the
//     cycle after waited for it (the master owes nothing else), so every run shows each reading in the
//     same cycle and recordings repeat exactly; in real time a late one is taken when it comes (the
//     master aborts a read after its SDO timeout, 500 ms, and the drive is asked again in its turn);
//   - a drive that refuses the read (an SDO abort from the drive: a firmware without 3201h:02) is not
//     asked again: its temperature stays unknown (NaN), the master's event says why, and the acceptance
//     check `drive_temperature_<joint>` is not judged (bench/run/acceptance.h), as for a run that ends
//     before the first answer.
// No allocation, no blocking (master::CanopenMaster: sdo_read without a callback, find_sdo_result).

#include <array>
#include <cstdint>

#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/drivers/master/canopen_master.h>
#include <legbench/plant/leg_parameters.h>

namespace legbench::bench {

class TemperaturePoll {
 public:
  // `read_period_s` (> 0): how often each drive is read; `cycle_s` the SYNC period.
  // std::invalid_argument for periods that are not positive.
  TemperaturePoll(master::CanopenMaster& master, const std::array<canopen::NodeId, plant::kJointCount>& nodes,
                  double read_period_s, double cycle_s);

  // Once per cycle, after the exchange; `reading`: the drives answer SDO (configured and started), else
  // nothing new is asked (an answer in flight is still taken).
  void after_exchange(std::uint64_t cycle, bool reading) noexcept;

  // The drive has no 3201h:02 (its drive profile's probe found so): never asked, NaN throughout.
  void set_unavailable(int joint) noexcept { refused_[static_cast<std::size_t>(joint)] = true; }

  // degC, NaN before the first answer (and for a drive that refused the read).
  double temperature_C(int joint) const { return temperature_C_[static_cast<std::size_t>(joint)]; }
  bool refused(int joint) const { return refused_[static_cast<std::size_t>(joint)]; }
  std::uint64_t cycles_between_reads() const { return cycles_between_reads_; }
  std::uint64_t readings() const { return readings_; }

 private:
  void take_answer(std::uint64_t cycle) noexcept;
  void ask_next(std::uint64_t cycle) noexcept;

  master::CanopenMaster& master_;
  std::array<canopen::NodeId, plant::kJointCount> nodes_;
  std::uint64_t cycles_between_reads_ = 1;
  std::array<double, plant::kJointCount> temperature_C_{};
  std::array<bool, plant::kJointCount> refused_{};
  int next_joint_ = 0;
  int joint_in_flight_ = -1;  // -1: none
  std::uint32_t ticket_ = 0;
  std::uint64_t asked_at_ = 0;
  std::uint64_t last_ask_ = 0;
  bool asked_once_ = false;
  std::uint64_t readings_ = 0;
};

}  // namespace legbench::bench
