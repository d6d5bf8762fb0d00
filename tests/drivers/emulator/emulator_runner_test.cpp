// EmulatorRunner over a real VirtualHub (pacing off): boot-up, SDO, NMT, SYNC -> TPDOs between a master
// bus and the emulator's bus in the runner's thread; the hub's control channel (`listen`, `emulator
// TEXT`) relaying a runtime fault to the runner, which injects it (EMCY on the bus). Waits are bounded
// receives on the master's bus, never sleeps.

#include <legbench/drivers/emulator/emulator_runner.h>

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <mutex>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <legbench/drivers/can/hub_command.h>
#include <legbench/drivers/can/hub_control.h>
#include <legbench/drivers/can/virtual_bus.h>
#include <legbench/drivers/can/virtual_hub.h>
#include <legbench/drivers/canopen/emcy.h>
#include <legbench/drivers/canopen/nmt.h>
#include <legbench/drivers/canopen/sdo_client.h>
#include <legbench/drivers/canopen/sync.h>
#include "tests/drivers/emulator/emulator_harness.h"

namespace legbench::emulator {
namespace {

using canopen::CanFrame;
using namespace std::chrono_literals;
constexpr std::chrono::nanoseconds kPatience = 5s;  // a bound for a failing test, not a timing

std::string socket_path(const std::string& tag) {
  static std::atomic<int> counter{0};
  return "/tmp/lb-emu-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".sock";
}

// The next frame on `id` within the patience bound (others are skipped).
std::optional<CanFrame> wait_for(can::Bus& bus, std::uint32_t id) {
  const auto deadline = std::chrono::steady_clock::now() + kPatience;
  CanFrame frame;
  while (std::chrono::steady_clock::now() < deadline) {
    if (bus.receive(frame, 100ms).ok() && !frame.is_error() && frame.id() == id) return frame;
  }
  return std::nullopt;
}

std::optional<std::vector<std::uint8_t>> sdo_upload(can::Bus& bus, canopen::NodeId node, canopen::ObjectAddress object) {
  canopen::SdoClient client(node);
  auto request = client.start_upload(object, 0ns);
  if (!request || !bus.send(*request).ok()) return std::nullopt;
  for (;;) {
    const auto response = wait_for(bus, client.response_cob_id());
    if (!response) return std::nullopt;
    const canopen::SdoClientEvent event = client.on_frame(*response, 0ns);
    if (const auto* next = std::get_if<canopen::SdoSend>(&event)) {
      if (!bus.send(next->frame).ok()) return std::nullopt;
    } else if (const auto* done = std::get_if<canopen::SdoCompleted>(&event)) {
      return done->data;
    } else {
      return std::nullopt;
    }
  }
}

struct Bench {
  Bench() : hub(hub_options()), emulator(plant::LegParameters{}, config::default_drive_data(), hip, test::lockstep_options()) {
    hub.start();
    master = std::make_unique<can::VirtualBus>(hub.socket_path());
    drives_bus = std::make_unique<can::VirtualBus>(hub.socket_path());
    RunnerOptions options;
    options.on_event = [this](const EmulatorEvent& event) {
      const std::lock_guard lock(mutex);
      events.push_back(event);
    };
    options.on_message = [this](std::string_view text) {
      const std::lock_guard lock(mutex);
      messages.emplace_back(text);
    };
    runner = std::make_unique<EmulatorRunner>(emulator, *drives_bus, options);
  }
  static can::VirtualHubOptions hub_options() {
    can::VirtualHubOptions options;
    options.socket_path = socket_path("runner");
    options.pacing = false;
    return options;
  }
  ~Bench() {
    runner->stop();
    hub.stop();
  }

  can::VirtualHub hub;
  plant::FixedHip hip;
  DriveEmulator emulator;
  std::unique_ptr<can::VirtualBus> master;
  std::unique_ptr<can::VirtualBus> drives_bus;
  std::unique_ptr<EmulatorRunner> runner;
  std::mutex mutex;
  std::vector<EmulatorEvent> events;
  std::vector<std::string> messages;
};

TEST(EmulatorRunner, ServesTheBusThroughAVirtualHub) {
  Bench b;
  // The master bus was connected before the runner started: it sees the three boot-ups.
  for (std::uint32_t node = 1; node <= 3; ++node) {
    const auto boot = wait_for(*b.master, 0x700 + node);
    ASSERT_TRUE(boot) << node;
    const auto heartbeat = canopen::decode_heartbeat(*boot);  // (a received frame carries its timestamp)
    ASSERT_TRUE(heartbeat);
    EXPECT_TRUE(heartbeat->is_boot_up());
  }
  const auto name = sdo_upload(*b.master, 2, {canopen::od::kManufacturerDeviceName, 0});
  ASSERT_TRUE(name);
  EXPECT_EQ(std::string(name->begin(), name->end()), kDeviceName);
  ASSERT_TRUE(b.master->send(canopen::encode_nmt_all(canopen::NmtCommand::start_remote_node)).ok());
  ASSERT_TRUE(b.master->send(canopen::encode_sync()).ok());
  // The factory TPDO1 (statusword, event-driven) goes out at the first SYNC in operational.
  const auto tpdo = wait_for(*b.master, 0x183);
  ASSERT_TRUE(tpdo);
  EXPECT_EQ(tpdo->length(), 2u);
  EXPECT_TRUE(b.runner->listening());
  b.runner->stop();
  EXPECT_FALSE(b.runner->running());
  EXPECT_GE(b.runner->frames_sent(), 3u + 2u + 3u);  // boot-ups, the SDO upload (segmented), TPDO1s
  EXPECT_EQ(b.emulator.sync_count(), 1u);
  const std::lock_guard lock(b.mutex);
  bool saw_operational = false;
  for (const EmulatorEvent& e : b.events) {
    saw_operational = saw_operational || (e.source == EmulatorEvent::Source::drive &&
                                          e.drive.kind == DriveEvent::Kind::nmt_state &&
                                          e.drive.nmt == canopen::NmtState::operational);
  }
  EXPECT_TRUE(saw_operational);
}

TEST(EmulatorRunner, RuntimeFaultThroughTheHubControlChannel) {
  Bench b;
  ASSERT_TRUE(wait_for(*b.master, 0x703));  // running
  ASSERT_TRUE(b.runner->listening());
  can::HubControl control(b.hub.control_path());
  EXPECT_EQ(control.command("emulator fault ankle_ie:over-temperature"), "ok relayed=1");
  EXPECT_EQ(control.command("emulator fault knee:explode"), "ok relayed=1");
  // The runner takes the lines on its own thread; SYNCs until the fault shows (bounded).
  std::optional<CanFrame> emcy;
  for (int k = 0; k < 50 && !emcy; ++k) {
    ASSERT_TRUE(b.master->send(canopen::encode_sync()).ok());
    CanFrame frame;
    const auto deadline = std::chrono::steady_clock::now() + 200ms;
    while (!emcy && std::chrono::steady_clock::now() < deadline) {
      if (b.master->receive(frame, 20ms).ok() && frame.id() == 0x083) emcy = frame;
    }
  }
  ASSERT_TRUE(emcy);
  const auto message = canopen::decode_emcy(*emcy);
  ASSERT_TRUE(message);
  EXPECT_EQ(message->error_code, 0x4210);
  b.runner->stop();
  EXPECT_EQ(b.runner->control_lines(), 2u);
  EXPECT_EQ(b.emulator.drive(2).state(), cia402::State::fault);
  const std::lock_guard lock(b.mutex);
  bool accepted = false, refused = false;
  for (const std::string& m : b.messages) {
    accepted = accepted || m == "control: fault ankle_ie:over-temperature accepted";
    refused = refused || m.find("fault spec 'knee:explode': unknown kind 'explode'") != std::string::npos;
  }
  EXPECT_TRUE(accepted);
  EXPECT_TRUE(refused);
}

TEST(HubControlChannel, ListenAndEmulatorCommands) {
  EXPECT_TRUE(std::holds_alternative<can::ListenCommand>(can::parse_hub_command("listen")));
  const auto relayed = can::parse_hub_command("  emulator   fault  knee:silent@1.5 \n");
  ASSERT_TRUE(std::holds_alternative<can::EmulatorCommand>(relayed));
  EXPECT_EQ(std::get<can::EmulatorCommand>(relayed).text, "fault  knee:silent@1.5");
  EXPECT_THROW((void)can::parse_hub_command("emulator"), can::HubCommandError);
  EXPECT_THROW((void)can::parse_hub_command("listen now"), can::HubCommandError);

  can::VirtualHubOptions options;
  options.socket_path = socket_path("ctl");
  options.pacing = false;
  can::VirtualHub hub(options);
  hub.start();
  EXPECT_EQ(hub.command("emulator fault 2:silent"), "ok relayed=0");
  EXPECT_EQ(hub.command("emulator"), "error: emulator: nothing to relay (e.g. 'emulator fault knee:silent')");
  can::HubControl first(hub.control_path());
  can::HubControl second(hub.control_path());
  EXPECT_EQ(first.command("listen"), "ok listening");
  EXPECT_EQ(second.command("listen"), "ok listening");
  EXPECT_EQ(hub.command("emulator fault 2:silent"), "ok relayed=2");
  // What a listener receives next is the relayed line (HubControl reads one packet per command: the
  // line comes as the "reply" to a no-op sent meanwhile, after it).
  const std::string line = first.command("help");
  EXPECT_EQ(line, "fault 2:silent");
  EXPECT_NE(hub.command("help").find("emulator TEXT"), std::string::npos);
  hub.stop();
}

}  // namespace
}  // namespace legbench::emulator
