#pragma once
// The service's side of systemd's notify protocol (sd_notify(3), Type=notify units): READY=1, STATUS=,
// WATCHDOG=1, STOPPING=1 to $NOTIFY_SOCKET, through libsystemd. Outside systemd (no NOTIFY_SOCKET)
// every call does nothing.

#include <chrono>
#include <string_view>

namespace legbench::service {

// Sends one message; false when there is no socket or it failed.
bool systemd_notify(std::string_view message);

// The watchdog interval systemd asked for (WatchdogSec= of the unit: $WATCHDOG_USEC for this process),
// 0 when none.
std::chrono::microseconds systemd_watchdog_interval();

}  // namespace legbench::service
