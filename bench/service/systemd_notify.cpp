// systemd_notify: see systemd_notify.h.

#include <legbench/bench/service/systemd_notify.h>

#include <systemd/sd-daemon.h>

#include <string>

namespace legbench::service {

bool systemd_notify(std::string_view message) {
  const std::string text(message);
  return sd_notify(/*unset_environment=*/0, text.c_str()) > 0;
}

std::chrono::microseconds systemd_watchdog_interval() {
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(/*unset_environment=*/0, &usec) <= 0) return std::chrono::microseconds{0};
  return std::chrono::microseconds{usec};
}

}  // namespace legbench::service
