// The independent CiA 402 slave (independent_cia402_slave.h) as a process of its own on a virtual CAN
// hub (`legbench bus serve`): one connection, one slave per node-id given. Only the hub's client
// (drivers/can/virtual_bus.h) and the frame type come from legbench.
//
//   independent_cia402_slave --bus virtual:PATH --nodes 1,2,3 [--objects mandatory|bench|full]
//       [--omit 6072:00]... [--vendor-id 0xABC] [--initial-position N] [--sdo-delay-ms N]
//       [--segmented-uploads] [--boot-up-twice] [--lockstep-period-ms P] [--priority N]
// It says "independent slave: nodes ... up" on stderr once its boot-ups are out; SIGTERM ends it (0).
// --priority: SCHED_FIFO N, as a drive's firmware answers a SYNC at once however busy the host running
// the test is (refused: a warning, and it runs on).

#include <poll.h>
#include <sched.h>
#include <signal.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <legbench/drivers/can/virtual_bus.h>
#include "tests/support/independent_cia402_slave.h"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr, "independent_cia402_slave: %s\n", why.c_str());
  std::exit(2);
}

std::vector<int> parse_nodes(const std::string& text) {
  std::vector<int> nodes;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string part = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const int node = std::atoi(part.c_str());
    if (node < 1 || node > 127) usage("bad node-id '" + part + "'");
    nodes.push_back(node);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return nodes;
}

}  // namespace

int main(int argc, char** argv) {
  using legbench::test::IndependentCia402Slave;
  using legbench::test::SlaveObjects;
  std::string bus_url;
  std::vector<int> nodes;
  legbench::test::SlaveOptions base;
  int priority = 0;  // 0: the default policy
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto next = [&]() -> std::string {
      if (i + 1 >= argc) usage(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--bus") {
      bus_url = next();
    } else if (arg == "--nodes") {
      nodes = parse_nodes(next());
    } else if (arg == "--objects") {
      const std::string set = next();
      if (set == "mandatory") base.objects = SlaveObjects::mandatory;
      else if (set == "bench") base.objects = SlaveObjects::bench;
      else if (set == "full") base.objects = SlaveObjects::full;
      else usage("--objects mandatory|bench|full");
    } else if (arg == "--omit") {
      const auto key = legbench::test::parse_object_key(next());
      if (!key) usage("--omit IIII:SS (hex)");
      base.omit.push_back(*key);
    } else if (arg == "--vendor-id") {
      base.vendor_id = static_cast<std::uint32_t>(std::strtoul(next().c_str(), nullptr, 0));
    } else if (arg == "--initial-position") {
      base.initial_position = static_cast<std::int32_t>(std::strtol(next().c_str(), nullptr, 0));
    } else if (arg == "--sdo-delay-ms") {
      base.sdo_delay = std::chrono::milliseconds(std::atoi(next().c_str()));
    } else if (arg == "--segmented-uploads") {
      base.segmented_uploads = true;
    } else if (arg == "--boot-up-twice") {
      base.boot_up_twice = true;
    } else if (arg == "--lockstep-period-ms") {
      base.lockstep_period = std::chrono::milliseconds(std::atoi(next().c_str()));
    } else if (arg == "--priority") {
      priority = std::atoi(next().c_str());
      if (priority < 1 || priority > 99) usage("--priority 1..99");
    } else {
      usage("unknown argument " + arg);
    }
  }
  if (bus_url.rfind("virtual:", 0) != 0) usage("--bus virtual:PATH");
  if (nodes.empty()) usage("--nodes N[,N...]");
  if (priority > 0) {
    sched_param param{};
    param.sched_priority = priority;
    if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
      std::fprintf(stderr, "independent_cia402_slave: SCHED_FIFO %d refused (%s): runs without\n", priority,
                   std::strerror(errno));
    }
  }
  struct sigaction action{};
  action.sa_handler = on_signal;
  sigaction(SIGTERM, &action, nullptr);
  sigaction(SIGINT, &action, nullptr);

  std::unique_ptr<legbench::can::VirtualBus> bus;
  try {
    bus = std::make_unique<legbench::can::VirtualBus>(bus_url.substr(8));
  } catch (const std::exception& error) {
    usage(error.what());
  }
  std::vector<IndependentCia402Slave> slaves;
  for (int node : nodes) {
    legbench::test::SlaveOptions options = base;
    options.node = static_cast<std::uint8_t>(node);
    slaves.emplace_back(options);
  }
  std::vector<legbench::can::CanFrame> out;
  const auto flush = [&] {
    for (const legbench::can::CanFrame& f : out) {
      // The hub takes frames as fast as it forwards them: a full queue is waited out, not dropped.
      for (int tries = 0; tries < 1000 && bus->send(f).status == legbench::can::SendStatus::would_block; ++tries) {
        std::this_thread::sleep_for(std::chrono::microseconds(100));
      }
    }
    out.clear();
  };
  for (IndependentCia402Slave& slave : slaves) slave.power_on(IndependentCia402Slave::Clock::now(), out);
  flush();
  std::string list;
  for (int node : nodes) list += (list.empty() ? "" : ", ") + std::to_string(node);
  std::fprintf(stderr, "independent slave: nodes %s up on %s\n", list.c_str(), bus_url.c_str());
  std::fflush(stderr);
  while (!g_stop.load()) {
    pollfd fd{bus->poll_fd(), POLLIN, 0};
    (void)::poll(&fd, 1, 1);
    legbench::can::CanFrame f;
    for (;;) {
      const auto received = bus->receive(f, std::chrono::nanoseconds(0));
      if (received.status == legbench::can::ReceiveStatus::link_down) return 0;  // the hub is gone
      if (!received.ok()) break;
      const auto now = IndependentCia402Slave::Clock::now();
      for (IndependentCia402Slave& slave : slaves) slave.on_frame(f, now, out);
      flush();
    }
    const auto now = IndependentCia402Slave::Clock::now();
    for (IndependentCia402Slave& slave : slaves) slave.on_time(now, out);
    flush();
  }
  return 0;
}
