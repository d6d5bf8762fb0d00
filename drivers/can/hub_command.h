#pragma once
// The control language of the virtual hub. A tool connects to the hub's control socket PATH.ctl
// (UNIX, SOCK_SEQPACKET), sends one command per packet and reads one reply packet per command:
// "ok", "ok <figures>" or "error: <what is wrong>". Try it with
//   socat - UNIX-CONNECT:/tmp/legbench.sock.ctl,type=5      (type 5 = SOCK_SEQPACKET)
//
// Numbers are decimal or 0x-hex. A frame matches a rule when (frame id & mask) == (id & mask), on
// the 11- or 29-bit identifier; error frames never match. Without id and mask a rule matches every
// frame; with an id and no mask it matches that id exactly.
//
//   drop [id=N] [mask=N] [count=N]
//       Frames that match vanish on arrival at the hub: nobody receives them and they take no bus
//       time. With count, the rule ends after N frames; without, it stays until `clear`.
//   corrupt [id=N] [mask=N] [count=N] [byte=I] [xor=N]
//       Frames that match are delivered with data byte I (default: every byte) XORed with N
//       (default 0xFF): a fault the CAN CRC would not catch, for testing plausibility checks. For a
//       fault the CRC catches, inject an error frame of class prot instead.
//   error-frame class=NAME[,NAME...] [data=HEX] [lostarb-bit=N] [crtl=N] [prot-type=N]
//               [prot-loc=N] [trx=N] [tx-errors=N] [rx-errors=N]
//       Sends every client an error frame (CAN_ERR_FLAG | classes, 8 data bytes). Class names as
//       in linux/can/error.h: tx_timeout lostarb crtl prot trx ack busoff buserror restarted cnt
//       (or a number). data= gives all 8 bytes (up to 16 hex digits, '.' allowed); the named keys
//       set single bytes (crtl= data[1] CAN_ERR_CRTL_*, prot-type= data[2], prot-loc= data[3],
//       trx= data[4], tx-errors= data[6], rx-errors= data[7]).
//   bus-off [ms=N]
//       The bus goes bus-off: frames in flight and waiting are discarded, every client receives a
//       CAN_ERR_BUSOFF error frame, and frames sent meanwhile are discarded (counted). After N ms,
//       or at `restart` when no ms is given, clients receive CAN_ERR_RESTARTED and traffic resumes.
//   restart
//       Ends a bus-off now.
//   pause / resume
//       Holds the bus: frames wait in their senders' queues (so that arbitration between them can
//       be tested deterministically); resume lets them compete.
//   clear
//       Removes every drop and corrupt rule.
//   stats [reset]
//       Replies "ok frames=... bits=... busy_ns=... elapsed_ns=... load=... bits_per_s=... ..."
//       (hub_stats.h); with reset, starts the figures afresh after replying.
//   listen
//       This control connection becomes a listener: it is sent, as one packet each, the text of every
//       `emulator` command any connection gives from now on (the drive emulator's runtime faults,
//       drivers/emulator/emulator_runner.h). A listener may still send commands; their replies and
//       the relayed lines then share the connection, so a listener normally sends nothing more.
//   emulator TEXT
//       Relays TEXT (everything after the verb, e.g. `fault knee:over-temperature`) to every listener;
//       replies "ok relayed=N" with the number of listeners it reached.
//   help
//       Replies with this list.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>

#include <legbench/drivers/can/can_frame.h>

namespace legbench::can {

struct FrameMatch {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;  // 0: every frame
  bool matches(const CanFrame& frame) const {
    return !frame.is_error() && (frame.id() & mask) == (id & mask);
  }
  friend bool operator==(const FrameMatch&, const FrameMatch&) = default;
};

struct DropCommand {
  FrameMatch match;
  std::optional<std::uint64_t> count;  // frames to drop, then the rule ends; none: until clear
};

struct CorruptCommand {
  FrameMatch match;
  std::optional<std::uint64_t> count;
  std::optional<std::size_t> byte;  // none: every byte
  std::uint8_t xor_mask = 0xFF;
};

struct ErrorFrameCommand {
  CanFrame frame;
};

struct BusOffCommand {
  std::optional<std::chrono::milliseconds> duration;  // none: until restart
};

struct RestartCommand {};
struct PauseCommand {};
struct ResumeCommand {};
struct ClearCommand {};
struct StatsCommand {
  bool reset = false;
};
struct HelpCommand {};
struct ListenCommand {};
struct EmulatorCommand {
  std::string text;  // relayed verbatim (trimmed)
};

using HubCommand = std::variant<DropCommand, CorruptCommand, ErrorFrameCommand, BusOffCommand, RestartCommand,
                                PauseCommand, ResumeCommand, ClearCommand, StatsCommand, HelpCommand, ListenCommand,
                                EmulatorCommand>;

class HubCommandError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

HubCommand parse_hub_command(std::string_view text);

// The command list above, as the reply to `help`.
std::string_view hub_command_help();

}  // namespace legbench::can
