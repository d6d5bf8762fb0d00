#include <legbench/drivers/canopen/object_dictionary.h>

#include <cstdio>
#include <ostream>

namespace legbench::canopen {

std::string to_string(ObjectAddress object) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%04X:%02X", static_cast<unsigned>(object.index),
                static_cast<unsigned>(object.sub));
  return text;
}

std::ostream& operator<<(std::ostream& out, ObjectAddress object) { return out << to_string(object); }

}  // namespace legbench::canopen
