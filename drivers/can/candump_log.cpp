#include <legbench/drivers/can/candump_log.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdint>
#include <istream>
#include <ostream>

namespace legbench::can {

namespace {

constexpr char kIdDelimiter = '#';     // between identifier and data; doubled for CAN FD
constexpr char kDataSeparator = '.';   // optional between data bytes (cansend syntax)
constexpr char kRemoteMark = 'R';
constexpr char kLen8DlcDelimiter = '_';
constexpr std::size_t kStandardIdDigits = 3;
constexpr std::size_t kExtendedIdDigits = 8;
constexpr std::size_t kMicrosecondDigits = 6;
constexpr std::uint64_t kNanosecondsPerMicrosecond = 1'000;
constexpr std::uint64_t kMicrosecondsPerSecond = 1'000'000;
// Seconds beyond this do not fit std::chrono::nanoseconds (int64) once scaled.
constexpr std::uint64_t kMaxSeconds = 9'000'000'000;
constexpr std::uint8_t kCandumpFdFlagBits = CANFD_BRS | CANFD_ESI;  // FDF is implied by "##"

constexpr char kHexUpper[] = "0123456789ABCDEF";

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

// A problem at `offset` characters into the text being parsed; turned into a CandumpError by the
// public functions, which know the line and where the text starts in it.
struct TextError {
  std::size_t offset;
  std::string what;
};

// Writes into a fixed buffer; the capacities in the header make overflow impossible, the checks
// only guard against a wrong capacity constant.
class BufferWriter {
 public:
  explicit BufferWriter(std::span<char> out) : out_(out) {}
  void put(char c) {
    if (size_ < out_.size()) out_[size_++] = c;
  }
  void put(std::string_view text) {
    for (char c : text) put(c);
  }
  void put_hex_byte(std::uint8_t byte) {
    put(kHexUpper[byte >> 4]);
    put(kHexUpper[byte & 0x0F]);
  }
  void put_hex(std::uint32_t value, int digits) {
    for (int shift = (digits - 1) * 4; shift >= 0; shift -= 4) put(kHexUpper[(value >> shift) & 0x0F]);
  }
  void put_decimal(std::uint64_t value, int min_digits) {
    std::array<char, 24> digits{};
    int count = 0;
    do {
      digits[count++] = static_cast<char>('0' + value % 10);
      value /= 10;
    } while (value != 0);
    for (int i = count; i < min_digits; ++i) put('0');
    while (count > 0) put(digits[--count]);
  }
  std::size_t size() const { return size_; }

 private:
  std::span<char> out_;
  std::size_t size_ = 0;
};

void write_frame(const CanFrame& frame, BufferWriter& out) {
  if (frame.is_error()) {
    out.put_hex(frame.id() | CAN_ERR_FLAG, kExtendedIdDigits);
  } else if (frame.is_extended()) {
    out.put_hex(frame.id(), kExtendedIdDigits);
  } else {
    out.put_hex(frame.id(), kStandardIdDigits);
  }
  out.put(kIdDelimiter);
  if (frame.is_remote()) {
    out.put(kRemoteMark);
    if (frame.length() != 0) out.put(kHexUpper[frame.length()]);
    return;
  }
  if (frame.is_fd()) {
    std::uint8_t flags = 0;
    if (frame.fd_flags().bit_rate_switch) flags |= CANFD_BRS;
    if (frame.fd_flags().error_state_indicator) flags |= CANFD_ESI;
    out.put(kIdDelimiter);
    out.put(kHexUpper[flags]);
  }
  for (std::uint8_t byte : frame.payload()) out.put_hex_byte(byte);
  if (frame.len8_dlc() != 0) {
    out.put(kLen8DlcDelimiter);
    out.put(kHexUpper[frame.len8_dlc()]);
  }
}

// Reads hex data bytes (with optional '.' between them) from text[pos] to the end or to `stop`.
std::size_t read_data(std::string_view text, std::size_t& pos, std::size_t max_bytes, char stop,
                      std::array<std::uint8_t, kFdMaxLength>& data) {
  std::size_t count = 0;
  while (pos < text.size() && text[pos] != stop) {
    if (text[pos] == kDataSeparator) {
      ++pos;
      continue;
    }
    const int high = hex_value(text[pos]);
    if (high < 0) {
      throw TextError{pos, std::string("'") + text[pos] + "' is not a hex digit of the data"};
    }
    if (pos + 1 >= text.size() || text[pos + 1] == stop || text[pos + 1] == kDataSeparator) {
      throw TextError{pos, "a data byte needs two hex digits (odd number of digits)"};
    }
    const int low = hex_value(text[pos + 1]);
    if (low < 0) {
      throw TextError{pos + 1, std::string("'") + text[pos + 1] + "' is not a hex digit of the data"};
    }
    if (count == max_bytes) {
      throw TextError{pos, "more than " + std::to_string(max_bytes) + " data bytes"};
    }
    data[count++] = static_cast<std::uint8_t>(high << 4 | low);
    pos += 2;
  }
  return count;
}

CanFrame parse_frame_text(std::string_view text) {
  const std::size_t delimiter = text.find(kIdDelimiter);
  if (delimiter == std::string_view::npos) {
    throw TextError{0, "no '#' between identifier and data (expected e.g. 123#DEADBEEF)"};
  }
  if (delimiter != kStandardIdDigits && delimiter != kExtendedIdDigits) {
    throw TextError{0, "the identifier has " + std::to_string(delimiter) +
                           " hex digits; it needs 3 (standard) or 8 (extended, error frame)"};
  }
  std::uint32_t raw_id = 0;
  for (std::size_t i = 0; i < delimiter; ++i) {
    const int digit = hex_value(text[i]);
    if (digit < 0) throw TextError{i, std::string("'") + text[i] + "' is not a hex digit of the identifier"};
    raw_id = raw_id << 4 | static_cast<std::uint32_t>(digit);
  }
  const bool error = delimiter == kExtendedIdDigits && (raw_id & CAN_ERR_FLAG) != 0;
  const IdFormat format = delimiter == kExtendedIdDigits ? IdFormat::extended : IdFormat::standard;
  if (error && (raw_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) != 0) {
    throw TextError{0, "an error frame identifier has only CAN_ERR_FLAG (0x20000000) and class bits"};
  }
  if (!error && format == IdFormat::standard && raw_id > kStandardIdMask) {
    throw TextError{0, "standard identifier above 0x7FF"};
  }
  if (!error && format == IdFormat::extended && raw_id > kExtendedIdMask) {
    throw TextError{0, "extended identifier above 0x1FFFFFFF"};
  }

  std::size_t pos = delimiter + 1;
  std::array<std::uint8_t, kFdMaxLength> data{};
  if (pos < text.size() && (text[pos] == kRemoteMark || text[pos] == 'r')) {
    if (error) throw TextError{pos, "an error frame cannot be a remote frame"};
    ++pos;
    std::size_t length = 0;
    if (pos < text.size()) {
      const int digit = hex_value(text[pos]);
      if (digit < 0 || digit > static_cast<int>(kClassicMaxLength)) {
        throw TextError{pos, "a remote frame's length is one digit 0-8"};
      }
      length = static_cast<std::size_t>(digit);
      ++pos;
    }
    if (pos != text.size()) throw TextError{pos, "unexpected text after the remote frame"};
    return CanFrame::remote(raw_id, format, length);
  }
  if (pos < text.size() && text[pos] == kIdDelimiter) {
    if (error) throw TextError{pos, "an error frame is a classic frame, not CAN FD ('##')"};
    ++pos;
    if (pos >= text.size() || hex_value(text[pos]) < 0) {
      throw TextError{pos, "a CAN FD frame needs one hex digit of flags after '##'"};
    }
    const auto flags = static_cast<std::uint8_t>(hex_value(text[pos]));
    if ((flags & ~(kCandumpFdFlagBits | CANFD_FDF)) != 0) {
      throw TextError{pos, "unknown CAN FD flags (1 = BRS, 2 = ESI)"};
    }
    ++pos;
    const std::size_t data_start = pos;
    const std::size_t length = read_data(text, pos, kFdMaxLength, '\0', data);
    if (!is_valid_fd_length(length)) {
      throw TextError{data_start, "a CAN FD frame carries 0-8, 12, 16, 20, 24, 32, 48 or 64 bytes, not " +
                                      std::to_string(length)};
    }
    const FdFlags fd_flags{.bit_rate_switch = (flags & CANFD_BRS) != 0,
                           .error_state_indicator = (flags & CANFD_ESI) != 0};
    return CanFrame::fd(raw_id, format, std::span<const std::uint8_t>(data.data(), length), fd_flags);
  }
  const std::size_t length = read_data(text, pos, kClassicMaxLength, kLen8DlcDelimiter, data);
  const std::span<const std::uint8_t> payload(data.data(), length);
  if (error) {
    if (pos != text.size()) throw TextError{pos, "an error frame has no raw DLC suffix"};
    return CanFrame::error_from_bytes(ErrorClasses::from_bits(raw_id & CAN_ERR_MASK), payload);
  }
  CanFrame frame = CanFrame::data(raw_id, format, payload);
  if (pos < text.size()) {  // "_<dlc>"
    const std::size_t dlc_pos = pos + 1;
    if (length != kClassicMaxLength) throw TextError{pos, "a raw DLC suffix '_X' needs 8 data bytes"};
    if (dlc_pos + 1 != text.size()) throw TextError{dlc_pos, "the raw DLC suffix is one hex digit 9-F"};
    const int dlc = hex_value(text[dlc_pos]);
    if (dlc < kFirstLen8Dlc) throw TextError{dlc_pos, "the raw DLC suffix is one hex digit 9-F"};
    frame.set_len8_dlc(static_cast<std::uint8_t>(dlc));
  }
  return frame;
}

}  // namespace

CandumpError::CandumpError(std::size_t line_number, std::size_t column, const std::string& what,
                           std::string_view line)
    : std::runtime_error((line_number > 0 ? "candump log line " + std::to_string(line_number) + ", "
                                          : std::string("candump text, ")) +
                         "column " + std::to_string(column) + ": " + what + ": \"" + std::string(line) +
                         "\""),
      line_number_(line_number),
      column_(column) {}

std::size_t format_frame(const CanFrame& frame, std::span<char, kFrameTextCapacity> out) noexcept {
  BufferWriter writer(out);
  write_frame(frame, writer);
  return writer.size();
}

std::string format_frame(const CanFrame& frame) {
  std::array<char, kFrameTextCapacity> buffer;
  const std::size_t size = format_frame(frame, buffer);
  return std::string(buffer.data(), size);
}

CanFrame parse_frame(std::string_view text) {
  try {
    return parse_frame_text(text);
  } catch (const TextError& error) {
    throw CandumpError(0, error.offset + 1, error.what, text);
  }
}

std::size_t format_candump_line(const CanFrame& frame, std::string_view interface,
                                std::span<char, kCandumpLineCapacity> out) noexcept {
  BufferWriter writer(out);
  const auto microseconds = static_cast<std::uint64_t>(
      std::max<std::int64_t>(0, frame.timestamp().count()) / static_cast<std::int64_t>(kNanosecondsPerMicrosecond));
  writer.put('(');
  writer.put_decimal(microseconds / kMicrosecondsPerSecond, 10);  // candump: "%010lu.%06lu"
  writer.put('.');
  writer.put_decimal(microseconds % kMicrosecondsPerSecond, kMicrosecondDigits);
  writer.put(") ");
  writer.put(interface.substr(0, kMaxInterfaceNameLength));
  writer.put(' ');
  write_frame(frame, writer);
  return writer.size();
}

std::string format_candump_line(const CandumpRecord& record) {
  std::array<char, kCandumpLineCapacity> buffer;
  const std::size_t size = format_candump_line(record.frame, record.interface, buffer);
  return std::string(buffer.data(), size);
}

CandumpRecord parse_candump_line(std::string_view line, std::size_t line_number) {
  auto fail = [&](std::size_t offset, const std::string& what) -> CandumpError {
    return CandumpError(line_number, offset + 1, what, line);
  };
  std::string_view text = line;
  while (!text.empty() && (text.back() == '\r' || text.back() == ' ' || text.back() == '\t')) {
    text.remove_suffix(1);
  }
  if (text.empty() || text.front() != '(') {
    throw fail(0, "a candump line starts with '(' and the timestamp, e.g. (1700000000.123456) can0 123#00");
  }
  const std::size_t close = text.find(')');
  if (close == std::string_view::npos) throw fail(0, "the timestamp has no closing ')'");
  const std::string_view stamp = text.substr(1, close - 1);
  const std::size_t point = stamp.find('.');
  if (point == std::string_view::npos || point == 0) {
    throw fail(1, "the timestamp is seconds.microseconds, e.g. 1700000000.123456");
  }
  const std::string_view seconds_text = stamp.substr(0, point);
  const std::string_view micros_text = stamp.substr(point + 1);
  const auto all_digits = [](std::string_view s) {
    return !s.empty() && std::ranges::all_of(s, [](char c) { return c >= '0' && c <= '9'; });
  };
  if (!all_digits(seconds_text)) throw fail(1, "the timestamp's seconds are not a decimal number");
  if (micros_text.size() != kMicrosecondDigits || !all_digits(micros_text)) {
    throw fail(2 + point, "the timestamp needs exactly 6 digits of microseconds after the '.'");
  }
  std::uint64_t seconds = 0;
  std::uint64_t micros = 0;
  const auto seconds_result =
      std::from_chars(seconds_text.data(), seconds_text.data() + seconds_text.size(), seconds);
  if (seconds_result.ec != std::errc{} || seconds > kMaxSeconds) throw fail(1, "the timestamp is too large");
  std::from_chars(micros_text.data(), micros_text.data() + micros_text.size(), micros);

  std::size_t pos = close + 1;
  if (pos >= text.size() || text[pos] != ' ') throw fail(pos, "expected a space and the interface name after ')'");
  while (pos < text.size() && text[pos] == ' ') ++pos;
  const std::size_t interface_start = pos;
  while (pos < text.size() && text[pos] != ' ' && text[pos] != '\t') ++pos;
  if (pos == interface_start) throw fail(pos, "the interface name is missing");
  const std::string_view interface = text.substr(interface_start, pos - interface_start);
  // A longer name is no SocketCAN interface, and writing cuts it off: a log would not read back the same.
  if (interface.size() > kMaxInterfaceNameLength) {
    throw fail(interface_start, "the interface name '" + std::string(interface) + "' is longer than " +
                                    std::to_string(kMaxInterfaceNameLength) + " characters (IFNAMSIZ - 1)");
  }
  while (pos < text.size() && (text[pos] == ' ' || text[pos] == '\t')) ++pos;
  if (pos >= text.size()) throw fail(pos, "the frame is missing after the interface name");
  const std::size_t frame_start = pos;
  const std::string_view frame_text = text.substr(frame_start);
  if (frame_text.find_first_of(" \t") != std::string_view::npos) {
    throw fail(frame_start + frame_text.find_first_of(" \t"), "unexpected text after the frame");
  }

  CandumpRecord record;
  record.interface = std::string(interface);
  try {
    record.frame = parse_frame_text(frame_text);
  } catch (const TextError& error) {
    throw fail(frame_start + error.offset, error.what);
  }
  record.frame.set_timestamp(std::chrono::nanoseconds(
      static_cast<std::int64_t>((seconds * kMicrosecondsPerSecond + micros) * kNanosecondsPerMicrosecond)));
  return record;
}

std::vector<CandumpRecord> read_candump_log(std::istream& in) {
  std::vector<CandumpRecord> records;
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    records.push_back(parse_candump_line(line, line_number));
  }
  return records;
}

void write_candump_log(std::ostream& out, std::span<const CandumpRecord> records) {
  std::array<char, kCandumpLineCapacity> buffer;
  for (const CandumpRecord& record : records) {
    const std::size_t size = format_candump_line(record.frame, record.interface, buffer);
    out.write(buffer.data(), static_cast<std::streamsize>(size));
    out.put('\n');
  }
}

}  // namespace legbench::can
