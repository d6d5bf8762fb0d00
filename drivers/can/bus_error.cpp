#include <legbench/drivers/can/bus_error.h>

#include <cstring>

namespace legbench::can {

std::string system_error_text(const std::string& what, int error_number) {
  return what + " failed: " + std::strerror(error_number);
}

}  // namespace legbench::can
