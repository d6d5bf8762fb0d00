// Every SDO abort code of CiA 301 Table 22 has its value and a name; unknown codes say so.

#include <legbench/drivers/canopen/sdo_abort.h>

#include <gtest/gtest.h>

#include <set>
#include <sstream>

namespace legbench::canopen {
namespace {

TEST(SdoAbort, TheTableHasEveryCodeOnce) {
  EXPECT_EQ(kAllAbortCodes.size(), 31u);
  std::set<std::uint32_t> values;
  std::set<std::string> names;
  for (const AbortCode code : kAllAbortCodes) {
    values.insert(value_of(code));
    const auto name = known_abort_code_name(code);
    ASSERT_TRUE(name.has_value()) << std::hex << value_of(code);
    EXPECT_FALSE(name->empty());
    names.insert(std::string(*name));
    EXPECT_EQ(abort_code_name(code), *name);
  }
  EXPECT_EQ(values.size(), kAllAbortCodes.size());
  EXPECT_EQ(names.size(), kAllAbortCodes.size());
}

TEST(SdoAbort, ValuesAreThoseOfCia301) {
  const std::pair<AbortCode, std::uint32_t> expected[] = {
      {AbortCode::toggle_bit_not_alternated, 0x05030000},
      {AbortCode::protocol_timed_out, 0x05040000},
      {AbortCode::command_specifier_invalid, 0x05040001},
      {AbortCode::invalid_block_size, 0x05040002},
      {AbortCode::invalid_sequence_number, 0x05040003},
      {AbortCode::crc_error, 0x05040004},
      {AbortCode::out_of_memory, 0x05040005},
      {AbortCode::unsupported_access, 0x06010000},
      {AbortCode::read_of_write_only, 0x06010001},
      {AbortCode::write_of_read_only, 0x06010002},
      {AbortCode::object_does_not_exist, 0x06020000},
      {AbortCode::object_cannot_be_mapped, 0x06040041},
      {AbortCode::mapping_exceeds_pdo_length, 0x06040042},
      {AbortCode::general_parameter_incompatibility, 0x06040043},
      {AbortCode::general_internal_incompatibility, 0x06040047},
      {AbortCode::hardware_error, 0x06060000},
      {AbortCode::length_mismatch, 0x06070010},
      {AbortCode::length_too_high, 0x06070012},
      {AbortCode::length_too_low, 0x06070013},
      {AbortCode::sub_index_does_not_exist, 0x06090011},
      {AbortCode::value_range_exceeded, 0x06090030},
      {AbortCode::value_too_high, 0x06090031},
      {AbortCode::value_too_low, 0x06090032},
      {AbortCode::maximum_below_minimum, 0x06090036},
      {AbortCode::resource_not_available, 0x060A0023},
      {AbortCode::general_error, 0x08000000},
      {AbortCode::data_not_stored, 0x08000020},
      {AbortCode::data_not_stored_local_control, 0x08000021},
      {AbortCode::data_not_stored_device_state, 0x08000022},
      {AbortCode::no_object_dictionary, 0x08000023},
      {AbortCode::no_data_available, 0x08000024},
  };
  ASSERT_EQ(std::size(expected), kAllAbortCodes.size());
  for (std::size_t i = 0; i < std::size(expected); ++i) {
    EXPECT_EQ(value_of(expected[i].first), expected[i].second);
    EXPECT_EQ(kAllAbortCodes[i], expected[i].first) << "table order";
  }
}

TEST(SdoAbort, NamesOfTheCodesLegbenchMeetsMost) {
  EXPECT_EQ(abort_code_name(AbortCode::toggle_bit_not_alternated), "toggle bit not alternated");
  EXPECT_EQ(abort_code_name(AbortCode::protocol_timed_out), "SDO protocol timed out");
  EXPECT_EQ(abort_code_name(AbortCode::command_specifier_invalid),
            "client/server command specifier not valid or unknown");
  EXPECT_EQ(abort_code_name(AbortCode::object_does_not_exist), "object does not exist in the object dictionary");
  EXPECT_EQ(abort_code_name(AbortCode::sub_index_does_not_exist), "sub-index does not exist");
  EXPECT_EQ(abort_code_name(AbortCode::write_of_read_only), "attempt to write a read only object");
  EXPECT_EQ(abort_code_name(AbortCode::length_mismatch),
            "data type does not match, length of service parameter does not match");
  EXPECT_EQ(abort_code_name(AbortCode::value_range_exceeded),
            "value range of parameter exceeded (only for write access)");
  EXPECT_EQ(abort_code_name(AbortCode::general_error), "general error");
  EXPECT_EQ(abort_code_name(AbortCode::data_not_stored_device_state),
            "data cannot be transferred or stored to the application because of the present device state");
}

TEST(SdoAbort, UnknownCodesAreNamedAsUnknownWithTheirValue) {
  EXPECT_FALSE(known_abort_code_name(static_cast<AbortCode>(0x12345678)).has_value());
  EXPECT_EQ(abort_code_name(static_cast<AbortCode>(0x12345678)), "unknown abort code 0x12345678");
  EXPECT_EQ(abort_code_name(static_cast<AbortCode>(0)), "unknown abort code 0x00000000");
  EXPECT_EQ(abort_code_name(static_cast<AbortCode>(0x0609FFFF)), "unknown abort code 0x0609FFFF");
}

TEST(SdoAbort, DescribePrintsValueAndName) {
  EXPECT_EQ(describe(AbortCode::object_does_not_exist), "0x06020000 (object does not exist in the object dictionary)");
  std::ostringstream out;
  out << AbortCode::protocol_timed_out;
  EXPECT_EQ(out.str(), "0x05040000 (SDO protocol timed out)");
}

}  // namespace
}  // namespace legbench::canopen
