#pragma once
// Waiting for a descriptor with a deadline on the monotonic clock, for the receive() of the buses:
// ppoll with the remaining time, restarted after signals, no allocation.

#include <chrono>
#include <optional>

#include <legbench/drivers/can/bus.h>

namespace legbench::can {

enum class WaitOutcome { ready, timed_out, failed };

// Turns a receive() timeout into a deadline; kWaitForever and absurdly long timeouts become
// time_point::max() (no deadline).
std::chrono::steady_clock::time_point deadline_after(std::chrono::nanoseconds timeout);

// Waits until `fd` has one of `events` (POLLIN, POLLOUT), or the deadline passes. On failed, errno
// is set. Hang-up and error conditions count as ready: the next read reports them.
WaitOutcome wait_for(int fd, short events, std::chrono::steady_clock::time_point deadline);

// The wait of a receive(timeout) that found nothing to read on `fd`: std::nullopt once it is
// readable (read again); otherwise what receive() returns: timed_out when the timeout is zero or
// has passed, failed (with errno) when the wait failed. The first wait of a call sets `deadline`.
std::optional<ReceiveResult> wait_to_receive(int fd, std::chrono::nanoseconds timeout,
                                             std::optional<std::chrono::steady_clock::time_point>& deadline);

}  // namespace legbench::can
