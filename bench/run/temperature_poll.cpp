#include <legbench/bench/run/temperature_poll.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <legbench/drivers/canopen/object_dictionary.h>
#include <legbench/drivers/cia402/objects.h>

namespace legbench::bench {

namespace {

// The answer of a request sent after SYNC k is taken from the exchange of k + 1 on (see the header).
constexpr std::uint64_t kAnswerLatencyCycles = 2;

}  // namespace

TemperaturePoll::TemperaturePoll(master::CanopenMaster& master,
                                 const std::array<canopen::NodeId, plant::kJointCount>& nodes, double read_period_s,
                                 double cycle_s)
    : master_(master), nodes_(nodes) {
  if (!(read_period_s > 0.0) || !(cycle_s > 0.0)) {
    throw std::invalid_argument("TemperaturePoll: the read period and the cycle must be > 0 s");
  }
  // Each drive every read_period_s: the bus sees one read every read_period_s / 3.
  const double cycles = read_period_s / (cycle_s * plant::kJointCount);
  cycles_between_reads_ = static_cast<std::uint64_t>(std::max(1.0, std::floor(cycles)));
  temperature_C_.fill(std::numeric_limits<double>::quiet_NaN());
}

void TemperaturePoll::after_exchange(std::uint64_t cycle, bool reading) noexcept {
  take_answer(cycle);
  if (reading && joint_in_flight_ < 0 && (!asked_once_ || cycle >= last_ask_ + cycles_between_reads_)) ask_next(cycle);
}

void TemperaturePoll::take_answer(std::uint64_t cycle) noexcept {
  if (joint_in_flight_ < 0 || cycle < asked_at_ + kAnswerLatencyCycles) return;
  const master::SdoResult* result = master_.find_sdo_result(ticket_);
  if (result == nullptr) return;  // still running (real time): the master's SDO timeout bounds it
  const auto j = static_cast<std::size_t>(joint_in_flight_);
  joint_in_flight_ = -1;
  if (!result->ok) {
    // The drive refused (no such object): do not ask again. A timeout (the master's abort) is asked
    // again in its turn.
    if (result->origin == canopen::AbortOrigin::server) refused_[j] = true;
    return;
  }
  const auto raw = canopen::read_le<std::int16_t>(result->data);
  if (!raw) return;  // not 2 bytes: not the INTEGER16 of an EPOS4; the value stays as it was
  temperature_C_[j] = static_cast<double>(*raw) * cia402::epos4::kTemperatureUnit_C;
  ++readings_;
}

void TemperaturePoll::ask_next(std::uint64_t cycle) noexcept {
  for (int tries = 0; tries < plant::kJointCount; ++tries) {
    const int joint = next_joint_;
    next_joint_ = (next_joint_ + 1) % plant::kJointCount;
    if (refused_[static_cast<std::size_t>(joint)]) continue;
    const std::uint32_t ticket = master_.sdo_read(nodes_[static_cast<std::size_t>(joint)],
                                                  cia402::epos4::kMotorTemperature.address);
    asked_once_ = true;
    last_ask_ = cycle;
    if (ticket == 0) return;  // the node's queue is full (the master reported it): try later
    ticket_ = ticket;
    joint_in_flight_ = joint;
    asked_at_ = cycle;
    master_.start_sdo();
    return;
  }
}

}  // namespace legbench::bench
