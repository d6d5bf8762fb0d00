#pragma once
// DriveWatch: the drives between runs. Its own connection to the bus and a CANopen master that never
// enables anything: it puts every node in NMT pre-operational, asks for a heartbeat every 100 ms
// (1017h), stops the drives watching the master's heartbeat (1016h:01 = 0; the next run sets it again),
// and reads each drive's statusword (6041h) and winding temperature (3201h:02) by SDO every 2 s.
// What it sees — NMT state, CiA 402 state, last EMCY, temperature, heartbeat age, bus state and load —
// is the drives' part of BenchStatus; EMCYs, boot-ups and faults are events.
// One thread: call poll() every few milliseconds (it never blocks).

#include <array>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <legbench/bench/config/bench_config.h>
#include <legbench/bench/service/observed_bus.h>
#include <legbench/bench/service/service_messages.h>
#include <legbench/drivers/master/bus_clock.h>
#include <legbench/drivers/master/canopen_master.h>

namespace legbench::service {

struct WatchEvent {
  bool fault = false;  // EMCY, drive fault, heartbeat lost; else information
  std::string source;  // "drive.knee", "bus"
  std::uint32_t code = 0;
  std::string text;
};

class DriveWatch {
 public:
  inline static constexpr std::chrono::milliseconds kHeartbeatPeriod{100};
  inline static constexpr std::chrono::seconds kReadPeriod{2};

  // Opens `bus_url` (can::BusError when it cannot) and starts watching.
  DriveWatch(const config::BenchConfig& bench, const std::string& bus_url);

  void poll();
  std::array<DriveWatchState, 3> drives() const;
  std::string bus_state() const;
  double bus_load() const { return bus_load_; }  // 0..1, over the last second
  // TEC and REC as the bus's error frames last reported them; -1: none reported yet.
  int tx_error_count() const { return bus_->tx_error_count() ? *bus_->tx_error_count() : -1; }
  int rx_error_count() const { return bus_->rx_error_count() ? *bus_->rx_error_count() : -1; }
  bool all_seen() const;
  // A drive whose statusword says Fault (or fault reaction); empty: none. "knee: Fault (EMCY 0x8611 ...)"
  std::string fault() const;
  // Asks each drive in Fault for a fault reset (6040h: 0 then 80h): it goes to Switch on disabled when
  // the fault is gone. The next reads show whether it took.
  void reset_faults();
  std::vector<WatchEvent> take_events();

 private:
  struct Drive {
    canopen::NodeId node{1};
    std::string joint;
    std::optional<std::uint16_t> statusword;
    double temperature_C = std::nan("");
    bool temperature_refused = false;
    bool heartbeat_asked = false;
  };
  void read_drives();
  void take_master_events();

  config::BenchConfig bench_;
  master::SteadyBusClock clock_;
  std::unique_ptr<ObservedBus> bus_;
  std::unique_ptr<master::CanopenMaster> master_;
  std::array<Drive, 3> drives_{};
  std::vector<WatchEvent> events_;
  std::chrono::steady_clock::time_point next_read_{};
  std::chrono::steady_clock::time_point load_since_{};
  std::uint64_t load_bits_since_ = 0;
  double bus_load_ = 0.0;
};

}  // namespace legbench::service
