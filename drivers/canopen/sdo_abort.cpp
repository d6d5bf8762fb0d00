#include <legbench/drivers/canopen/sdo_abort.h>

#include <cstdio>
#include <ostream>

namespace legbench::canopen {

std::optional<std::string_view> known_abort_code_name(AbortCode code) {
  // The descriptions of CiA 301 Table 22.
  switch (code) {
    case AbortCode::toggle_bit_not_alternated: return "toggle bit not alternated";
    case AbortCode::protocol_timed_out: return "SDO protocol timed out";
    case AbortCode::command_specifier_invalid: return "client/server command specifier not valid or unknown";
    case AbortCode::invalid_block_size: return "invalid block size (block mode only)";
    case AbortCode::invalid_sequence_number: return "invalid sequence number (block mode only)";
    case AbortCode::crc_error: return "CRC error (block mode only)";
    case AbortCode::out_of_memory: return "out of memory";
    case AbortCode::unsupported_access: return "unsupported access to an object";
    case AbortCode::read_of_write_only: return "attempt to read a write only object";
    case AbortCode::write_of_read_only: return "attempt to write a read only object";
    case AbortCode::object_does_not_exist: return "object does not exist in the object dictionary";
    case AbortCode::object_cannot_be_mapped: return "object cannot be mapped to the PDO";
    case AbortCode::mapping_exceeds_pdo_length:
      return "the number and length of the objects to be mapped would exceed the PDO length";
    case AbortCode::general_parameter_incompatibility: return "general parameter incompatibility reason";
    case AbortCode::general_internal_incompatibility: return "general internal incompatibility in the device";
    case AbortCode::hardware_error: return "access failed due to a hardware error";
    case AbortCode::length_mismatch: return "data type does not match, length of service parameter does not match";
    case AbortCode::length_too_high: return "data type does not match, length of service parameter too high";
    case AbortCode::length_too_low: return "data type does not match, length of service parameter too low";
    case AbortCode::sub_index_does_not_exist: return "sub-index does not exist";
    case AbortCode::value_range_exceeded: return "value range of parameter exceeded (only for write access)";
    case AbortCode::value_too_high: return "value of parameter written too high (download only)";
    case AbortCode::value_too_low: return "value of parameter written too low (download only)";
    case AbortCode::maximum_below_minimum: return "maximum value is less than minimum value";
    case AbortCode::resource_not_available: return "resource not available: SDO connection";
    case AbortCode::general_error: return "general error";
    case AbortCode::data_not_stored: return "data cannot be transferred or stored to the application";
    case AbortCode::data_not_stored_local_control:
      return "data cannot be transferred or stored to the application because of local control";
    case AbortCode::data_not_stored_device_state:
      return "data cannot be transferred or stored to the application because of the present device state";
    case AbortCode::no_object_dictionary:
      return "object dictionary dynamic generation fails or no object dictionary is present";
    case AbortCode::no_data_available: return "no data available";
  }
  return std::nullopt;
}

namespace {
std::string hex(AbortCode code) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%08X", static_cast<unsigned>(value_of(code)));
  return text;
}
}  // namespace

std::string abort_code_name(AbortCode code) {
  if (const auto name = known_abort_code_name(code)) return std::string(*name);
  return "unknown abort code " + hex(code);
}

std::string describe(AbortCode code) { return hex(code) + " (" + abort_code_name(code) + ")"; }

std::ostream& operator<<(std::ostream& out, AbortCode code) { return out << describe(code); }

}  // namespace legbench::canopen
