// DriveWatch: see drive_watch.h.

#include <legbench/bench/service/drive_watch.h>

#include <cmath>
#include <cstring>
#include <sstream>

#include <fmt/format.h>

#include <legbench/drivers/can/bus_url.h>
#include <legbench/drivers/canopen/emcy.h>
#include <legbench/drivers/canopen/nmt.h>
#include <legbench/drivers/cia402/objects.h>
#include <legbench/drivers/cia402/state_machine.h>
#include <legbench/plant/leg_parameters.h>

namespace legbench::service {

namespace {

using namespace std::chrono_literals;

master::MasterConfig watch_config(const config::BenchConfig& bench) {
  master::MasterConfig config;
  for (int j = 0; j < 3; ++j) {
    master::NodeConfig node;
    node.node = *canopen::NodeId::from(static_cast<unsigned>(bench.nodes[static_cast<std::size_t>(j)]));
    node.check_identity = false;
    node.configure_pdos = false;
    node.heartbeat_consumer_time = 0ns;  // the age is shown, not judged: nothing moves between runs
    node.heartbeat_period = DriveWatch::kHeartbeatPeriod;
    config.nodes.push_back(node);
  }
  config.sync_period = std::chrono::milliseconds(bench.sync_period_ms);
  return config;
}

bool is_fault(std::uint16_t statusword) {
  const auto state = cia402::decode_state(statusword);
  return state && (*state == cia402::State::fault || *state == cia402::State::fault_reaction_active);
}

}  // namespace

DriveWatch::DriveWatch(const config::BenchConfig& bench, const std::string& bus_url) : bench_(bench) {
  bus_ = std::make_unique<ObservedBus>(can::open_bus(bus_url));
  master_ = std::make_unique<master::CanopenMaster>(*bus_, clock_, watch_config(bench));
  for (std::size_t j = 0; j < drives_.size(); ++j) {
    drives_[j].node = *canopen::NodeId::from(static_cast<unsigned>(bench.nodes[j]));
    drives_[j].joint = plant::kJointNames[j];
  }
  // Pre-operational: no PDO moves anything; SDO and heartbeats still work.
  master_->pre_operational_all();
  for (Drive& d : drives_) {
    master_->sdo_write_value(d.node, canopen::ObjectAddress{0x1017, 0x00}, static_cast<std::uint16_t>(kHeartbeatPeriod.count()),
                             [&d](const master::SdoResult& r) { d.heartbeat_asked = r.ok; });
    // A drive still watching the master's heartbeat (1016h, set by the last run) would fault in the
    // moment between this watch letting go of the bus and the next run's master taking it: between
    // runs nothing moves, so it watches nothing (each run sets 1016h again).
    master_->sdo_write_value(d.node, canopen::ObjectAddress{0x1016, 0x01}, std::uint32_t{0});
  }
  load_since_ = std::chrono::steady_clock::now();
  next_read_ = load_since_;
}

void DriveWatch::poll() {
  master_->service();
  take_master_events();
  const auto now = std::chrono::steady_clock::now();
  if (now >= next_read_) {
    next_read_ = now + kReadPeriod;
    read_drives();
  }
  if (now - load_since_ >= 1s) {
    const double s = std::chrono::duration<double>(now - load_since_).count();
    bus_load_ = static_cast<double>(bus_->bits() - load_bits_since_) / (s * canopen::kDefaultBitrate);
    load_bits_since_ = bus_->bits();
    load_since_ = now;
  }
}

void DriveWatch::read_drives() {
  for (Drive& d : drives_) {
    if (!master_->sdo_idle(d.node)) continue;  // a drive that does not answer is not asked twice
    master_->sdo_read(d.node, cia402::object::kStatusword.address, [this, &d](const master::SdoResult& r) {
      if (r.ok && r.data.size() >= 2) {
        const std::uint16_t sw = static_cast<std::uint16_t>(r.data[0] | (r.data[1] << 8));
        if (is_fault(sw) && !(d.statusword && is_fault(*d.statusword))) {
          events_.push_back({true, "drive." + d.joint, sw, fmt::format("{} drive in Fault (statusword 0x{:04X}) between runs", d.joint, sw)});
        }
        d.statusword = sw;
      }
    });
    if (!d.temperature_refused) {
      master_->sdo_read(d.node, cia402::epos4::kMotorTemperature.address, [&d](const master::SdoResult& r) {
        if (r.ok && r.data.size() >= 2) {
          d.temperature_C = 0.1 * static_cast<std::int16_t>(r.data[0] | (r.data[1] << 8));
        } else if (!r.ok && r.origin == canopen::AbortOrigin::server) {
          d.temperature_refused = true;  // no 3201h on this drive (its profile): not asked again
        }
      });
    }
  }
}

void DriveWatch::take_master_events() {
  master::MasterEvent e;
  while (master_->events().pop(e)) {
    const bool fault = e.kind == master::EventKind::emcy || e.kind == master::EventKind::drive_fault ||
                       e.kind == master::EventKind::bus_error_state || e.kind == master::EventKind::duplicate_node;
    if (!fault && e.kind != master::EventKind::boot_up && e.kind != master::EventKind::unexpected_boot_up &&
        e.kind != master::EventKind::foreign_master) {
      continue;
    }
    std::string source = "bus";
    for (const Drive& d : drives_) {
      if (d.node.value() == e.node) source = "drive." + d.joint;
    }
    events_.push_back({fault, source, e.code, std::string(e.text())});
    // A drive that booted again forgot its heartbeat period: ask again.
    if (e.kind == master::EventKind::boot_up || e.kind == master::EventKind::unexpected_boot_up) {
      for (Drive& d : drives_) {
        if (d.node.value() != e.node) continue;
        master_->sdo_write_value(d.node, canopen::ObjectAddress{0x1017, 0x00},
                                 static_cast<std::uint16_t>(kHeartbeatPeriod.count()),
                                 [&d](const master::SdoResult& r) { d.heartbeat_asked = r.ok; });
      }
    }
  }
}

std::array<DriveWatchState, 3> DriveWatch::drives() const {
  std::array<DriveWatchState, 3> out{};
  const auto now = std::chrono::steady_clock::now();
  for (std::size_t j = 0; j < drives_.size(); ++j) {
    const Drive& d = drives_[j];
    DriveWatchState& s = out[j];
    s.joint = d.joint;
    s.node = d.node.value();
    const auto last = bus_->last_heartbeat(d.node.value());
    s.seen = last.time_since_epoch().count() != 0;
    if (s.seen) s.heartbeat_age_s = std::chrono::duration<double>(now - last).count();
    const master::NodeStatus& status = master_->status(d.node);
    if (status.nmt_state) s.nmt_state = std::string(canopen::to_string(*status.nmt_state));
    if (d.statusword) {
      const auto state = cia402::decode_state(*d.statusword);
      s.cia402_state = state ? std::string(cia402::to_string(*state)) : fmt::format("statusword 0x{:04X}", *d.statusword);
    }
    if (status.last_emcy) {
      s.last_emcy_code = status.last_emcy->error_code;
      s.last_emcy = fmt::format("0x{:04X} {}", status.last_emcy->error_code, canopen::emcy_code_name(status.last_emcy->error_code));
    }
    s.temperature_C = d.temperature_C;
  }
  return out;
}

std::string DriveWatch::bus_state() const { return std::string(can::to_string(master_->bus_error_state())); }

bool DriveWatch::all_seen() const {
  for (const Drive& d : drives_) {
    if (bus_->last_heartbeat(d.node.value()).time_since_epoch().count() == 0) return false;
  }
  return true;
}

std::string DriveWatch::fault() const {
  std::string out;
  for (const Drive& d : drives_) {
    if (!d.statusword || !is_fault(*d.statusword)) continue;
    if (!out.empty()) out += "; ";
    out += d.joint + " drive in Fault";
    const master::NodeStatus& status = master_->status(d.node);
    if (status.last_emcy) {
      out += fmt::format(" (EMCY 0x{:04X} {})", status.last_emcy->error_code, canopen::emcy_code_name(status.last_emcy->error_code));
    }
  }
  return out;
}

void DriveWatch::reset_faults() {
  for (Drive& d : drives_) {
    if (!d.statusword || !is_fault(*d.statusword)) continue;
    // The reset acts on a rising edge of bit 7 (CiA 402 transition 15).
    master_->sdo_write_value(d.node, cia402::object::kControlword.address, std::uint16_t{0});
    master_->sdo_write_value(d.node, cia402::object::kControlword.address, std::uint16_t{0x0080});
    master_->sdo_write_value(d.node, cia402::object::kControlword.address, std::uint16_t{0});
  }
  next_read_ = std::chrono::steady_clock::now() + 200ms;
}

std::vector<WatchEvent> DriveWatch::take_events() {
  std::vector<WatchEvent> out;
  out.swap(events_);
  return out;
}

}  // namespace legbench::service
