#pragma once
// The tables of CiA 402-2 / IEC 61800-7-201 device control as the spec prints them: bit patterns such
// as "xxxx xxxx x01x 0111" (most significant bit first, x = either value, spaces ignored). The tests
// check the implementation against this text rather than against the implementation's own constants.

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include <legbench/drivers/cia402/controlword.h>
#include <legbench/drivers/cia402/state_machine.h>

namespace legbench::cia402::testing {

struct BitPattern {
  std::uint16_t mask = 0;
  std::uint16_t value = 0;
  constexpr bool matches(std::uint16_t word) const { return (word & mask) == value; }
};

constexpr BitPattern bit_pattern(std::string_view text) {
  BitPattern pattern;
  for (const char c : text) {
    if (c == ' ') continue;
    pattern.mask = static_cast<std::uint16_t>(pattern.mask << 1);
    pattern.value = static_cast<std::uint16_t>(pattern.value << 1);
    if (c == '0' || c == '1') pattern.mask |= 1u;
    if (c == '1') pattern.value |= 1u;
  }
  return pattern;
}

static_assert(bit_pattern("x01x 0111").mask == 0x6F && bit_pattern("x01x 0111").value == 0x27);

// Table "Command coding" (controlword bits 7..0), without fault reset, which is the 0 -> 1 edge of
// bit 7 with the other bits x.
struct SpecCommand {
  Command command;
  BitPattern pattern;
};
inline constexpr std::array<SpecCommand, 5> kSpecCommands{{
    {Command::shutdown, bit_pattern("0xxx x110")},
    {Command::switch_on, bit_pattern("0xxx 0111")},         // also "disable operation"
    {Command::enable_operation, bit_pattern("0xxx 1111")},  // also "switch on + enable operation"
    {Command::disable_voltage, bit_pattern("0xxx xx0x")},
    {Command::quick_stop, bit_pattern("0xxx x01x")},
}};

// The command of `current` after `previous`, read off the spec's table.
constexpr Command spec_command(std::uint16_t previous, std::uint16_t current) {
  if ((previous & 0x80) == 0 && (current & 0x80) != 0) return Command::fault_reset;
  for (const SpecCommand& row : kSpecCommands) {
    if (row.pattern.matches(current)) return row.command;
  }
  return Command::none;
}

// Table "State coding" (statusword bits 15..0).
struct SpecState {
  State state;
  BitPattern pattern;
};
inline constexpr std::array<SpecState, 8> kSpecStates{{
    {State::not_ready_to_switch_on, bit_pattern("xxxx xxxx x0xx 0000")},
    {State::switch_on_disabled, bit_pattern("xxxx xxxx x1xx 0000")},
    {State::ready_to_switch_on, bit_pattern("xxxx xxxx x01x 0001")},
    {State::switched_on, bit_pattern("xxxx xxxx x01x 0011")},
    {State::operation_enabled, bit_pattern("xxxx xxxx x01x 0111")},
    {State::quick_stop_active, bit_pattern("xxxx xxxx x00x 0111")},
    {State::fault_reaction_active, bit_pattern("xxxx xxxx x0xx 1111")},
    {State::fault, bit_pattern("xxxx xxxx x0xx 1000")},
}};

}  // namespace legbench::cia402::testing
