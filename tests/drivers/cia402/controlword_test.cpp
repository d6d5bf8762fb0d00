// Controlword: the command coding of CiA 402-2 against every possible controlword.

#include <legbench/drivers/cia402/controlword.h>

#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "tests/drivers/cia402/spec_tables.h"

namespace legbench::cia402 {
namespace {

using testing::kSpecCommands;
using testing::SpecCommand;

TEST(Controlword, CommandValuesAreTheSpecs) {
  EXPECT_EQ(controlword::kShutdown, 0x0006);
  EXPECT_EQ(controlword::kSwitchOn, 0x0007);
  EXPECT_EQ(controlword::kDisableVoltage, 0x0000);
  EXPECT_EQ(controlword::kQuickStop, 0x0002);
  EXPECT_EQ(controlword::kDisableOperation, 0x0007);
  EXPECT_EQ(controlword::kEnableOperation, 0x000F);
  EXPECT_EQ(controlword::kSwitchOnAndEnableOperation, 0x000F);
  EXPECT_EQ(controlword::kFaultReset, 0x0080);
}

TEST(Controlword, BitsAreTheSpecs) {
  EXPECT_EQ(controlword::kSwitchOnBit, 1 << 0);
  EXPECT_EQ(controlword::kEnableVoltageBit, 1 << 1);
  EXPECT_EQ(controlword::kQuickStopBit, 1 << 2);
  EXPECT_EQ(controlword::kEnableOperationBit, 1 << 3);
  EXPECT_EQ(controlword::kHomingOperationStartBit, 1 << 4);
  EXPECT_EQ(controlword::kFaultResetBit, 1 << 7);
  EXPECT_EQ(controlword::kHaltBit, 1 << 8);
}

// Given every controlword with bit 7 clear, when decoded, then exactly one row of the spec's table
// matches, and the decoder names that row's command; bits 4-6 and 8-15 never matter.
TEST(Controlword, EveryControlwordWithoutFaultResetDecodesAsTheSpecsTableSays) {
  for (std::uint32_t word = 0; word <= 0xFFFF; ++word) {
    const auto controlword = static_cast<Controlword>(word);
    if ((controlword & 0x0080) != 0) continue;
    int matches = 0;
    Command expected = Command::none;
    for (const SpecCommand& row : kSpecCommands) {
      if (row.pattern.matches(controlword)) {
        ++matches;
        expected = row.command;
      }
    }
    ASSERT_EQ(matches, 1) << "controlword 0x" << std::hex << word;
    ASSERT_EQ(decode_command(0x0000, controlword), expected) << "controlword 0x" << std::hex << word;
    ASSERT_EQ(decode_command(0x0080, controlword), expected) << "controlword 0x" << std::hex << word;
  }
}

// Given bit 7 set, the command is fault reset on its rising edge only, whatever the other bits say; with
// bit 7 held high there is no command at all.
TEST(Controlword, FaultResetIsTheRisingEdgeOfBit7Only) {
  for (std::uint32_t word = 0; word <= 0xFFFF; ++word) {
    const auto controlword = static_cast<Controlword>(word);
    if ((controlword & 0x0080) == 0) continue;
    ASSERT_EQ(decode_command(0x0000, controlword), Command::fault_reset) << std::hex << word;
    ASSERT_EQ(decode_command(0x000F, controlword), Command::fault_reset) << std::hex << word;
    ASSERT_EQ(decode_command(0x0080, controlword), Command::none) << std::hex << word;
    ASSERT_EQ(decode_command(0x00FF, controlword), Command::none) << std::hex << word;
  }
  EXPECT_TRUE(is_fault_reset_edge(0x0000, 0x0080));
  EXPECT_FALSE(is_fault_reset_edge(0x0080, 0x0080));
  EXPECT_FALSE(is_fault_reset_edge(0x0080, 0x0000));
}

TEST(Controlword, EncodedCommandsDecodeToThemselves) {
  for (const Command command : {Command::shutdown, Command::switch_on, Command::enable_operation,
                                Command::disable_voltage, Command::quick_stop, Command::fault_reset}) {
    EXPECT_EQ(decode_command(0x0000, encode_command(command)), command) << command;
  }
}

TEST(Controlword, WithCommandKeepsHaltAndModeBits) {
  // Homing start (bit 4) and halt (bit 8) survive a change of command; stale command bits do not.
  EXPECT_EQ(controlword::with_command(0x0110, controlword::kEnableOperation), 0x011F);
  EXPECT_EQ(controlword::with_command(0x008F, controlword::kShutdown), 0x0006);
  EXPECT_EQ(controlword::with_command(0xFFFF, controlword::kDisableVoltage), 0xFF70);
}

}  // namespace
}  // namespace legbench::cia402
