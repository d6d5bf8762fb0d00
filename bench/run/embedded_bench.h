#pragma once
// EmbeddedBench: the bench a newcomer gets with no hardware — a virtual CAN hub and the emulated bench
// (emulated_bench.h: the three drives with the scenario's plant, the hip robot that follows the daemon's
// scenario clock; the same as `legbench emulate` puts on a bus), hosted by the daemon in its own process
// and always stopped with it. The master then opens bus_url() like any other bus: the loop does not know
// the drives are emulated.
//
// What only an in-process bench has: the leg stands in the scenario's start pose (embedded_home_angles),
// and the plant's contact forces are pushed into `contact` after every SYNC (the daemon forwards them as
// the Contact topic: on a real bench a force plate would). Lockstep: the hub does not pace the bus, and
// the emulator runs on SYNC-derived virtual time. Its drives run on this host: it tells the loop which
// of them answer SYNCs (host_timed_drives.h), so that a late TPDO1 is the host's timing, not a fault.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <legbench/bench/config/bench_config.h>
#include <legbench/bench/config/scenario.h>
#include <legbench/bench/run/bench_loop.h>
#include <legbench/bench/run/emulated_bench.h>
#include <legbench/bench/run/host_timed_drives.h>
#include <legbench/drivers/can/virtual_hub.h>
#include <legbench/drivers/emulator/fault_spec.h>

namespace legbench::bench {

// The sockets an embedded bench of a process that is gone left in `dir` (a daemon that was killed:
// legbench-PID-N.sock and .ctl, PID dead); removed, and how many. Sockets of live processes stay.
// Every embedded bench calls it on the temp directory before it makes its own.
std::size_t remove_stale_embedded_sockets(const std::filesystem::path& dir);

// Where the emulated leg stands at power-on, and so the angles the daemon homes the drives at.
plant::JointVector embedded_home_angles(const config::Scenario& scenario);

class EmbeddedBench final : public HostTimedDrives {
 public:
  // Starts the hub (at a fresh socket under the temp directory) and the emulator's thread. Throws
  // std::invalid_argument / can::BusError from the parts (a bad fault spec names itself).
  // `emulated_leg` is the leg the emulator simulates: the scenario's parameters, or a leg made to differ
  // from the daemon's model (`--plant`) to rehearse a failing model check.
  EmbeddedBench(const config::Scenario& scenario, const plant::LegParameters& emulated_leg,
                const config::BenchConfig& bench, bool lockstep, const std::vector<emulator::FaultSpec>& faults,
                ContactFeed* contact);
  ~EmbeddedBench() override;  // stops the emulator, then the hub
  EmbeddedBench(const EmbeddedBench&) = delete;
  EmbeddedBench& operator=(const EmbeddedBench&) = delete;

  std::string bus_url() const { return "virtual:" + socket_path_.string(); }
  const std::filesystem::path& socket_path() const { return socket_path_; }
  bool answers_syncs(int joint) const noexcept override;
  // Stops the emulator and the hub now (idempotent); returns the hub's figures.
  can::HubStats stop();

 private:
  std::filesystem::path socket_path_;
  std::unique_ptr<EmulatedBench> drives_;
  std::unique_ptr<can::VirtualHub> hub_;
  bool stopped_ = false;
  can::HubStats stats_{};
};

}  // namespace legbench::bench
