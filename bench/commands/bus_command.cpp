// `legbench bus serve|record|replay`: small tools around a CAN bus, in the manner of can-utils, one file
// each (bus_serve.cpp, bus_record.cpp, bus_replay.cpp; what they share: bus_tool.h).
//   serve   runs a virtual hub (drivers/can/virtual_hub.h) in the foreground and reports bus load;
//   record  writes every frame a bus carries to a candump log, line by line;
//   replay  sends a candump log onto a bus, with the log's timing or back to back.
// The bus comes from a URL (drivers/can/bus_url.h): socketcan:IF or virtual:PATH.
//
// Stopping: SIGINT and SIGTERM are blocked before any thread starts and read from a signalfd in the
// main loop, next to the bus and a timerfd; nothing runs in a signal handler. Every wait is a poll
// on those descriptors, so a signal ends any wait at once.
//
// Exit codes (command.h): 0 done; 2 bad input (flags, a log that does not parse, a bus that cannot
// be opened, an output that cannot be created), nothing sent or written then; 3 stopped short: a
// replay interrupted by a signal, a bus that went away, a frame the bus refused, a write that
// failed. serve and record end normally on SIGINT/SIGTERM (exit 0): that is how they are stopped.

#include <string>

#include <legbench/bench/commands/bus_tool.h>
#include <legbench/bench/commands/command.h>

namespace legbench::commands {

void register_bus_command(CLI::App& app, CommandContext& context) {
  CLI::App* bus = app.add_subcommand(
      "bus", "CAN bus tools: serve a virtual bus, record a bus to a candump log, replay a log onto a bus.");
  bus->require_subcommand(1);
  bus->footer(std::string("Examples:\n"
                          "  legbench bus serve virtual:/tmp/legbench.sock &\n"
                          "  legbench bus record virtual:/tmp/legbench.sock --out out/run1.log &\n"
                          "  legbench bus replay out/run1.log --bus virtual:/tmp/legbench.sock --fast\n"
                          "\n") +
              bus_tool::kBusUrlHelp + "Run `legbench bus COMMAND --help` for each command's manual.");
  bus_tool::register_serve(*bus, context);
  bus_tool::register_record(*bus, context);
  bus_tool::register_replay(*bus, context);
}

}  // namespace legbench::commands
