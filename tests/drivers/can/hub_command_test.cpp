// The hub's control language: every command parses to what it says, and every mistake is an
// error that names the word and lists what would be right. Also the stats line both ways.

#include <legbench/drivers/can/hub_command.h>

#include <gtest/gtest.h>

#include <legbench/drivers/can/hub_stats.h>

namespace legbench::can {
namespace {

template <typename Command>
Command parse_as(std::string_view text) {
  const HubCommand command = parse_hub_command(text);
  EXPECT_TRUE(std::holds_alternative<Command>(command)) << text;
  return std::holds_alternative<Command>(command) ? std::get<Command>(command) : Command{};
}

void expect_error(std::string_view text, std::string_view what) {
  try {
    parse_hub_command(text);
    ADD_FAILURE() << "no HubCommandError for: " << text;
  } catch (const HubCommandError& error) {
    EXPECT_NE(std::string(error.what()).find(what), std::string::npos) << error.what();
  }
}

TEST(HubCommand, DropTakesIdMaskAndCount) {
  const auto drop = parse_as<DropCommand>("drop id=0x181 mask=0x7FF count=3");
  EXPECT_EQ(drop.match, (FrameMatch{0x181, 0x7FF}));
  EXPECT_EQ(drop.count, 3U);
  // An id alone matches exactly; nothing matches everything.
  EXPECT_EQ(parse_as<DropCommand>("drop id=385").match, (FrameMatch{385, kExtendedIdMask}));
  EXPECT_EQ(parse_as<DropCommand>("  drop  ").match, (FrameMatch{0, 0}));
  EXPECT_FALSE(parse_as<DropCommand>("drop").count.has_value());
}

TEST(HubCommand, FrameMatchIsOnTheIdentifierAndNeverOnErrorFrames) {
  const FrameMatch match{0x180, 0x7F0};
  EXPECT_TRUE(match.matches(CanFrame::data(0x18F, IdFormat::standard, {})));
  EXPECT_FALSE(match.matches(CanFrame::data(0x190, IdFormat::standard, {})));
  EXPECT_FALSE((FrameMatch{0, 0}).matches(CanFrame::error(ErrorClass::bus_off)));
}

TEST(HubCommand, CorruptTakesByteAndXor) {
  const auto corrupt = parse_as<CorruptCommand>("corrupt id=0x200 byte=1 xor=0x0F");
  EXPECT_EQ(corrupt.match, (FrameMatch{0x200, kExtendedIdMask}));
  EXPECT_EQ(corrupt.byte, 1U);
  EXPECT_EQ(corrupt.xor_mask, 0x0F);
  EXPECT_EQ(parse_as<CorruptCommand>("corrupt").xor_mask, 0xFF);
}

TEST(HubCommand, ErrorFrameBuildsTheKernelsErrorFrame) {
  const auto command = parse_as<ErrorFrameCommand>("error-frame class=crtl,cnt crtl=0x20 tx-errors=130 rx-errors=5");
  EXPECT_EQ(command.frame.error_classes(), ErrorClass::controller | ErrorClass::error_counters);
  EXPECT_EQ(command.frame.error_details(),
            (ErrorDetails{.controller_status = CAN_ERR_CRTL_TX_PASSIVE, .tx_error_count = 130, .rx_error_count = 5}));
  const auto raw = parse_as<ErrorFrameCommand>("error-frame class=0x8 data=00.00.02.0A.00.00.00.00");
  EXPECT_EQ(raw.frame.error_classes(), ErrorClasses(ErrorClass::protocol));
  EXPECT_EQ(raw.frame.error_details().protocol_type, CAN_ERR_PROT_FORM);
  EXPECT_EQ(raw.frame.error_details().protocol_location, CAN_ERR_PROT_LOC_DATA);
}

TEST(HubCommand, BusOffStatsAndTheRest) {
  EXPECT_EQ(parse_as<BusOffCommand>("bus-off ms=200").duration, std::chrono::milliseconds(200));
  EXPECT_FALSE(parse_as<BusOffCommand>("bus-off").duration.has_value());
  EXPECT_TRUE(parse_as<StatsCommand>("stats reset").reset);
  EXPECT_FALSE(parse_as<StatsCommand>("stats").reset);
  parse_as<RestartCommand>("restart");
  parse_as<PauseCommand>("pause");
  parse_as<ResumeCommand>("resume\n");
  parse_as<ClearCommand>("clear");
  parse_as<HelpCommand>("help");
  EXPECT_NE(hub_command_help().find("bus-off"), std::string_view::npos);
}

TEST(HubCommand, MistakesAreNamed) {
  expect_error("", "empty command");
  expect_error("explode", "unknown command 'explode' (known: drop, corrupt");
  expect_error("drop idd=1", "drop: unknown argument 'idd' (known: id, mask, count)");
  expect_error("drop id=0x", "id='0x' is not a number");
  expect_error("drop id=12abc", "id='12abc' is not a number");
  expect_error("drop id=0x20000000", "above the largest value, 536870911");
  expect_error("corrupt xor=256", "above the largest value, 255");
  expect_error("error-frame", "class= is required");
  expect_error("error-frame class=meltdown", "unknown error class 'meltdown'");
  expect_error("error-frame class=busoff data=001122334455667788", "up to 8 bytes");
  expect_error("error-frame class=busoff data=zz", "is not hex");
  expect_error("stats reset=1", "'reset' takes no value");
  expect_error("pause now", "pause: unknown argument 'now' (it takes none)");
}

TEST(HubStats, TextFormRoundTrips) {
  HubStats stats;
  stats.frames = 20;
  stats.bits = 3339;
  stats.busy = std::chrono::nanoseconds(2'660'000);
  stats.elapsed = std::chrono::nanoseconds(1'000'000'000);
  stats.error_frames = 2;
  stats.dropped_by_rule = 3;
  stats.corrupted = 4;
  stats.dropped_bus_off = 5;
  stats.dropped_slow_receiver = 6;
  stats.rejected = 7;
  stats.clients = 3;
  stats.pending = 1;
  stats.bus_off = true;
  const std::string text = format_hub_stats(stats);
  EXPECT_NE(text.find("load=0.002660"), std::string::npos) << text;
  EXPECT_NE(text.find("bits_per_s=3339.0"), std::string::npos) << text;
  EXPECT_EQ(parse_hub_stats("ok " + text), stats);
  EXPECT_THROW(parse_hub_stats("frames=x"), std::invalid_argument);
}

}  // namespace
}  // namespace legbench::can
