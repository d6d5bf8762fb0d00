#include <legbench/drivers/canopen/decode_error.h>

#include <ostream>

namespace legbench::canopen {

std::string_view to_string(DecodeError error) {
  switch (error) {
    case DecodeError::wrong_frame_kind: return "not a classic CAN data frame with an 11-bit identifier of this service";
    case DecodeError::wrong_cob_id: return "COB-ID of another service or node";
    case DecodeError::wrong_length: return "data length not defined for this service";
    case DecodeError::unknown_command: return "unknown command specifier";
    case DecodeError::invalid_value: return "field value out of range";
  }
  return "unknown decode error";
}

std::ostream& operator<<(std::ostream& out, DecodeError error) { return out << to_string(error); }

}  // namespace legbench::canopen
