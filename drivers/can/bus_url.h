#pragma once
// Opening a bus from the text a user types (--bus ...):
//   socketcan:<interface>     SocketCAN, e.g. socketcan:can0, socketcan:vcan0
//   virtual:<socket path>     the virtual hub serving that UNIX socket, e.g. virtual:/tmp/legbench.sock
// Anything else is a BusError that says which schemes exist.

#include <memory>
#include <string_view>

#include <legbench/drivers/can/bus.h>

namespace legbench::can {

std::unique_ptr<Bus> open_bus(std::string_view url);

}  // namespace legbench::can
