#include <legbench/drivers/can/bus_url.h>

#include <string>

#include <legbench/drivers/can/bus_error.h>
#include <legbench/drivers/can/socketcan_bus.h>
#include <legbench/drivers/can/virtual_bus.h>

namespace legbench::can {

namespace {

constexpr std::string_view kSchemesHelp =
    "use socketcan:<interface> (e.g. socketcan:can0) or virtual:<socket path> "
    "(e.g. virtual:/tmp/legbench.sock)";

}  // namespace

std::unique_ptr<Bus> open_bus(std::string_view url) {
  const std::size_t colon = url.find(':');
  if (colon == std::string_view::npos) {
    throw BusError("bus '" + std::string(url) + "' has no scheme; " + std::string(kSchemesHelp));
  }
  const std::string_view scheme = url.substr(0, colon);
  const std::string target(url.substr(colon + 1));
  if (scheme == "socketcan") return std::make_unique<SocketCanBus>(target);
  if (scheme == "virtual") return std::make_unique<VirtualBus>(target);
  throw BusError("bus '" + std::string(url) + "': unknown scheme '" + std::string(scheme) + "'; " +
                 std::string(kSchemesHelp));
}

}  // namespace legbench::can
