#include <legbench/plant/number_text.h>

#include <charconv>

namespace legbench::plant {

std::string number_text(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

}  // namespace legbench::plant
