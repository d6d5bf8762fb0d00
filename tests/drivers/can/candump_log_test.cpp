// The candump log codec: golden lines both ways for every kind of frame, errors that name line,
// column and problem, byte-identical round trips of random frames, and can-utils' own reader
// (log2asc) accepting every line we write.

#include <legbench/drivers/can/candump_log.h>

#include <cctype>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace legbench::can {
namespace {

using namespace std::chrono_literals;

constexpr auto kStamp = std::chrono::seconds(1700000000) + std::chrono::microseconds(123456);

CanFrame at(CanFrame frame, Timestamp stamp = kStamp) {
  frame.set_timestamp(stamp);
  return frame;
}

struct Golden {
  std::string line;
  CandumpRecord record;
};

std::vector<Golden> golden_lines() {
  CanFrame len8 = CanFrame::data(0x123, IdFormat::standard, {0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88});
  len8.set_len8_dlc(0xE);
  std::vector<std::uint8_t> twelve = {0, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88, 0x99, 0xAA, 0xBB};
  return {
      {"(1700000000.123456) can0 123#DEADBEEF",
       {"can0", at(CanFrame::data(0x123, IdFormat::standard, {0xDE, 0xAD, 0xBE, 0xEF}))}},
      {"(1700000000.123456) can0 7FF#", {"can0", at(CanFrame::data(0x7FF, IdFormat::standard, {}))}},
      {"(1700000000.123456) vcan0 12345678#01",
       {"vcan0", at(CanFrame::data(0x12345678, IdFormat::extended, {0x01}))}},
      {"(1700000000.123456) can0 00000001#", {"can0", at(CanFrame::data(0x1, IdFormat::extended, {}))}},
      {"(1700000000.123456) can0 123#R", {"can0", at(CanFrame::remote(0x123, IdFormat::standard, 0))}},
      {"(1700000000.123456) can0 123#R5", {"can0", at(CanFrame::remote(0x123, IdFormat::standard, 5))}},
      {"(1700000000.123456) can0 1FFFFFFF#R8", {"can0", at(CanFrame::remote(0x1FFFFFFF, IdFormat::extended, 8))}},
      {"(1700000000.123456) can0 123#1122334455667788_E", {"can0", at(len8)}},
      {"(1700000000.123456) can0 123##0", {"can0", at(CanFrame::fd(0x123, IdFormat::standard, {}))}},
      {"(1700000000.123456) can0 123##1DEADBEEF",
       {"can0", at(CanFrame::fd(0x123, IdFormat::standard, {0xDE, 0xAD, 0xBE, 0xEF}, {.bit_rate_switch = true}))}},
      {"(1700000000.123456) can0 00000123##300112233445566778899AABB",
       {"can0", at(CanFrame::fd(0x123, IdFormat::extended, twelve,
                                {.bit_rate_switch = true, .error_state_indicator = true}))}},
      {"(1700000000.123456) can0 20000040#0000000000000000", {"can0", at(CanFrame::error(ErrorClass::bus_off))}},
      {"(1700000000.123456) can0 20000004#0004000000000000",
       {"can0", at(CanFrame::error(ErrorClass::controller,
                                   ErrorDetails{.controller_status = CAN_ERR_CRTL_RX_WARNING}))}},
      {"(0000000001.000001) can1 000#00", {"can1", at(CanFrame::data(0, IdFormat::standard, {0}), 1s + 1us)}},
  };
}

TEST(CandumpLog, GoldenLinesFormatAsCandumpWritesThem) {
  for (const Golden& golden : golden_lines()) {
    EXPECT_EQ(format_candump_line(golden.record), golden.line);
  }
}

TEST(CandumpLog, GoldenLinesParseToTheirFrames) {
  for (const Golden& golden : golden_lines()) {
    SCOPED_TRACE(golden.line);
    EXPECT_EQ(parse_candump_line(golden.line), golden.record);
  }
}

TEST(CandumpLog, FramePartIsCansendSyntax) {
  EXPECT_EQ(format_frame(CanFrame::data(0x123, IdFormat::standard, {0xDE, 0xAD})), "123#DEAD");
  EXPECT_EQ(parse_frame("123#de.ad.be.ef"), CanFrame::data(0x123, IdFormat::standard, {0xDE, 0xAD, 0xBE, 0xEF}));
  EXPECT_EQ(parse_frame("123#r"), CanFrame::remote(0x123, IdFormat::standard));
  EXPECT_EQ(parse_frame("123##1.01.02"), CanFrame::fd(0x123, IdFormat::standard, {1, 2}, {.bit_rate_switch = true}));
  // A flag nibble with CANFD_FDF (as a newer kernel's flags would print) is the same FD frame.
  EXPECT_EQ(parse_frame("123##5"), CanFrame::fd(0x123, IdFormat::standard, {}, {.bit_rate_switch = true}));
}

TEST(CandumpLog, ToleratesCarriageReturnsAndTrailingBlanks) {
  EXPECT_EQ(parse_candump_line("(1700000000.123456) can0 123#01\r").frame,
            at(CanFrame::data(0x123, IdFormat::standard, {1})));
  EXPECT_EQ(parse_candump_line("(1700000000.123456)   can0   123#01  ").interface, "can0");
}

// Expects a CandumpError whose message names line, column and `what`.
void expect_error(std::string_view line, std::size_t column, std::string_view what, std::size_t line_number = 7) {
  SCOPED_TRACE(std::string(line));
  try {
    parse_candump_line(line, line_number);
    ADD_FAILURE() << "no CandumpError";
  } catch (const CandumpError& error) {
    const std::string message = error.what();
    EXPECT_EQ(error.line_number(), line_number);
    EXPECT_EQ(error.column(), column) << message;
    EXPECT_NE(message.find("line " + std::to_string(line_number)), std::string::npos) << message;
    EXPECT_NE(message.find("column " + std::to_string(column)), std::string::npos) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
    EXPECT_NE(message.find(std::string(line)), std::string::npos) << message;
  }
}

TEST(CandumpLog, ParseErrorsNameLineColumnAndProblem) {
  expect_error("1700000000.123456 can0 123#00", 1, "starts with '('");
  expect_error("(1700000000.12) can0 123#00", 13, "exactly 6 digits");
  expect_error("(17000x0000.123456) can0 123#00", 2, "not a decimal number");
  expect_error("(1700000000.123456)can0 123#00", 20, "expected a space");
  expect_error("(1700000000.123456) can0", 25, "frame is missing");
  expect_error("(1700000000.123456) can0 123DEADBEEF", 26, "no '#'");
  expect_error("(1700000000.123456) can0 1234#00", 26, "4 hex digits");
  expect_error("(1700000000.123456) can0 800#00", 26, "above 0x7FF");
  expect_error("(1700000000.123456) can0 80000000#00", 26, "above 0x1FFFFFFF");
  expect_error("(1700000000.123456) can0 12G#00", 28, "'G' is not a hex digit of the identifier");
  expect_error("(1700000000.123456) can0 123#DEADBEE", 36, "two hex digits");
  expect_error("(1700000000.123456) can0 123#0G", 31, "'G' is not a hex digit");
  expect_error("(1700000000.123456) can0 123#112233445566778899", 46, "more than 8 data bytes");
  expect_error("(1700000000.123456) can0 123##1001122334455667788", 32, "not 9");
  expect_error("(1700000000.123456) can0 123##", 31, "one hex digit of flags");
  expect_error("(1700000000.123456) can0 123##8", 31, "unknown CAN FD flags");
  expect_error("(1700000000.123456) can0 123#R9", 31, "one digit 0-8");
  expect_error("(1700000000.123456) can0 123#R12", 32, "after the remote frame");
  expect_error("(1700000000.123456) can0 123#11_E", 32, "needs 8 data bytes");
  expect_error("(1700000000.123456) can0 123#1122334455667788_8", 47, "9-F");
  expect_error("(1700000000.123456) can0 60000040#00", 26, "only CAN_ERR_FLAG");
  expect_error("(1700000000.123456) can0 20000040##000", 35, "not CAN FD");
  expect_error("(1700000000.123456) can0 123#00 extra", 32, "after the frame");
}

// Found by the candump_log fuzz target: a log line with a 21-character interface name was read as it
// was, then written cut off at 15 characters, so a log did not read back as what was read.
TEST(CandumpLog, InterfaceNamesLongerThanSocketCanAllowsAreErrors) {
  const std::string longest(kMaxInterfaceNameLength, 'c');
  const CandumpRecord record = parse_candump_line("(1700000000.123456) " + longest + " 123#01");
  EXPECT_EQ(record.interface, longest);
  EXPECT_EQ(parse_candump_line(format_candump_line(record)), record);
  expect_error("(1700000000.123456) can03##20011223344556 123##20011223344556677", 21, "longer than 15 characters");
  expect_error("(1700000000.123456) " + longest + "x 123#01", 21, "longer than 15 characters");
}

TEST(CandumpLog, ReadingALogNamesTheBadLine) {
  std::istringstream log(
      "(1700000000.000001) can0 123#00\n"
      "# a comment, and an empty line\n"
      "\n"
      "(1700000000.000002) can0 124#\n"
      "(1700000000.000003) can0 125#0\n");
  try {
    read_candump_log(log);
    ADD_FAILURE() << "no CandumpError";
  } catch (const CandumpError& error) {
    EXPECT_EQ(error.line_number(), 5U);
    EXPECT_NE(std::string(error.what()).find("candump log line 5, column 30"), std::string::npos) << error.what();
  }
}

// Random frames of every kind, increasing timestamps on whole microseconds (the log's resolution).
std::vector<CandumpRecord> random_records(std::size_t count, std::uint64_t seed, bool with_len8_dlc) {
  std::mt19937_64 random(seed);
  constexpr std::array<std::size_t, 16> kFdLengths{0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  const std::array<std::string, 3> interfaces{"can0", "can1", "vcan0"};
  std::vector<CandumpRecord> records;
  Timestamp stamp = std::chrono::seconds(1'700'000'000);
  for (std::size_t i = 0; i < count; ++i) {
    stamp += std::chrono::microseconds(1 + random() % 5000);
    const IdFormat format = random() % 2 ? IdFormat::extended : IdFormat::standard;
    const auto id =
        static_cast<std::uint32_t>(random()) & (format == IdFormat::extended ? kExtendedIdMask : kStandardIdMask);
    std::array<std::uint8_t, 64> data{};
    for (auto& b : data) b = static_cast<std::uint8_t>(random());
    CanFrame frame;
    switch (random() % 4) {
      case 0: {
        const std::size_t length = random() % 9;
        frame = CanFrame::data(id, format, std::span(data.data(), length));
        if (with_len8_dlc && length == 8 && random() % 3 == 0) {
          frame.set_len8_dlc(static_cast<std::uint8_t>(9 + random() % 7));
        }
        break;
      }
      case 1: frame = CanFrame::remote(id, format, random() % 9); break;
      case 2:
        frame = CanFrame::fd(id, format, std::span(data.data(), kFdLengths[random() % kFdLengths.size()]),
                             {.bit_rate_switch = random() % 2 == 0, .error_state_indicator = random() % 2 == 0});
        break;
      default:
        frame = CanFrame::error_from_bytes(
            ErrorClasses::from_bits((static_cast<std::uint32_t>(random()) & 0x3FF) | CAN_ERR_BUSERROR),
            std::span(data.data(), 8));
    }
    frame.set_timestamp(stamp);
    records.push_back({interfaces[random() % interfaces.size()], frame});
  }
  return records;
}

TEST(CandumpLog, RandomFramesRoundTripByteIdentically) {
  const std::vector<CandumpRecord> records = random_records(3000, 0x1e9be7c4, true);
  std::ostringstream out;
  write_candump_log(out, records);
  std::istringstream in(out.str());
  const std::vector<CandumpRecord> back = read_candump_log(in);
  ASSERT_EQ(back.size(), records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    ASSERT_EQ(back[i], records[i]) << "line " << i + 1;
  }
  std::ostringstream again;
  write_candump_log(again, back);
  EXPECT_EQ(again.str(), out.str());
}

TEST(CandumpLog, BufferFormattingAllocatesNothingAndFitsTheLongestLine) {
  const std::vector<std::uint8_t> data(64, 0xFF);
  CanFrame frame = CanFrame::fd(kExtendedIdMask, IdFormat::extended, data, {true, true});
  frame.set_timestamp(std::chrono::seconds(8'999'999'999) + std::chrono::microseconds(999'999));
  std::array<char, kCandumpLineCapacity> line;
  const std::size_t size = format_candump_line(frame, "vcan-long-name1", line);
  const std::string text(line.data(), size);
  EXPECT_EQ(text, "(8999999999.999999) vcan-long-name1 1FFFFFFF##3" + std::string(128, 'F'));
  EXPECT_EQ(parse_candump_line(text).frame, frame);
}

std::string hex_bytes(std::span<const std::uint8_t> data) {
  std::string text;
  char byte[4];
  for (std::uint8_t b : data) {
    std::snprintf(byte, sizeof byte, " %02X", b);
    text += byte;
  }
  return text;
}

TEST(CandumpLog, CanUtilsLog2ascReadsEveryLineWeWrite) {
  const test::TestDirectory directory("legbench_candump_test_");
  if (test::run_command("command -v log2asc", directory.dir()).exit_code != 0) {
    GTEST_SKIP() << "log2asc (can-utils) is not installed: apt-get install can-utils";
  }
  // The "_X" raw-DLC suffix is newer than some can-utils (it came with 2021.08), so it is left out.
  std::vector<CandumpRecord> records = random_records(500, 77, false);
  for (CandumpRecord& record : records) record.interface = "can0";
  const std::string path = directory.path("records.log");
  {
    std::ofstream file(path);
    write_candump_log(file, records);
  }
  const auto [status, asc, errors] = test::run_command("log2asc -I " + path + " can0", directory.dir());
  ASSERT_EQ(status, 0) << asc << errors;

  std::vector<std::string> lines;
  std::istringstream stream(asc);
  for (std::string line; std::getline(stream, line);) {
    // Frame lines start with the time relative to the first frame; the header lines do not.
    if (!line.empty() && line.find_first_not_of(' ') != std::string::npos &&
        std::isdigit(static_cast<unsigned char>(line[line.find_first_not_of(' ')]))) {
      lines.push_back(line);
    }
  }
  ASSERT_EQ(lines.size(), records.size()) << asc.substr(0, 2000);
  const Timestamp first = records.front().frame.timestamp();
  for (std::size_t i = 0; i < records.size(); ++i) {
    const CanFrame& frame = records[i].frame;
    const std::string& line = lines[i];
    SCOPED_TRACE("record " + std::to_string(i) + ": " + format_candump_line(records[i]) + "\n  asc: " + line);
    const auto relative = std::chrono::duration_cast<std::chrono::microseconds>(frame.timestamp() - first).count();
    char time[32];
    std::snprintf(time, sizeof time, "%lld.%06lld", static_cast<long long>(relative / 1'000'000),
                  static_cast<long long>(relative % 1'000'000));
    EXPECT_EQ(line.substr(line.find_first_not_of(' '), std::strlen(time)), time);
    if (frame.is_error()) {
      EXPECT_NE(line.find("ErrorFrame"), std::string::npos);
      continue;
    }
    char id[16];
    std::snprintf(id, sizeof id, frame.is_extended() ? " %Xx " : " %X ", frame.id());
    EXPECT_NE(line.find(id), std::string::npos) << "id" << id;
    if (frame.is_remote()) {
      EXPECT_NE(line.find(" r " + std::to_string(frame.length())), std::string::npos);
    } else if (frame.is_fd()) {
      EXPECT_NE(line.find("CANFD"), std::string::npos);
      // BRS, ESI, DLC, length, then the data bytes.
      const std::string fields = std::string(" ") + (frame.fd_flags().bit_rate_switch ? "1" : "0") + " " +
                                 (frame.fd_flags().error_state_indicator ? "1" : "0") + " ";
      EXPECT_NE(line.find(fields), std::string::npos);
      EXPECT_NE(line.find(hex_bytes(frame.payload()) + " "), std::string::npos);
    } else {
      EXPECT_NE(line.find(" d " + std::to_string(frame.length()) + hex_bytes(frame.payload())), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace legbench::can
