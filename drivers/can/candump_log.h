#pragma once
// The candump log format of can-utils, both ways, as a pure codec (strings and streams only):
//
//   (1700000000.123456) can0 123#DEADBEEF            classic, standard (11-bit) id: 3 hex digits
//   (1700000000.123456) can0 12345678#01             classic, extended (29-bit) id: 8 hex digits
//   (1700000000.123456) can0 123#R                   remote frame; "123#R5": requested length 5
//   (1700000000.123456) can0 123#1122334455667788_E  8 data bytes sent with the raw DLC 0xE
//   (1700000000.123456) can0 123##1DEADBEEF          CAN FD: "##", one hex digit of flags
//                                                    (1 = BRS, 2 = ESI), then the data
//   (1700000000.123456) can0 20000040#0000000000000000   error frame: CAN_ERR_FLAG | classes in
//                                                    8 hex digits, then the 8 data bytes
//
// This is what `candump -l` writes and `canplayer`, `log2asc` and `cansend` (the frame part) read.
// Timestamps are seconds and exactly six digits of microseconds; a CanFrame's nanoseconds are
// written truncated to microseconds. Output is upper-case hex without '.' separators (candump's
// own form); input may use lower case and '.' between bytes, as cansend allows. Anything else is a
// CandumpError naming the line, the column and what is wrong.

#include <cstddef>
#include <iosfwd>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <legbench/drivers/can/can_frame.h>

namespace legbench::can {

struct CandumpRecord {
  std::string interface;  // e.g. "can0"
  CanFrame frame;         // frame.timestamp() is the line's timestamp
  friend bool operator==(const CandumpRecord&, const CandumpRecord&) = default;
};

// Room for the longest frame text: 8 id digits, "##", a flag digit and 64 bytes (= 139), and for a
// whole line with an interface name of up to 15 characters (IFNAMSIZ - 1).
inline constexpr std::size_t kFrameTextCapacity = 144;
inline constexpr std::size_t kMaxInterfaceNameLength = 15;
inline constexpr std::size_t kCandumpLineCapacity = 32 + kMaxInterfaceNameLength + kFrameTextCapacity;

class CandumpError : public std::runtime_error {
 public:
  CandumpError(std::size_t line_number, std::size_t column, const std::string& what,
               std::string_view line);
  std::size_t line_number() const { return line_number_; }  // 1-based; 0 = not from a file
  std::size_t column() const { return column_; }            // 1-based

 private:
  std::size_t line_number_;
  std::size_t column_;
};

// The frame part, e.g. "123#DEADBEEF". The buffer form writes no terminating NUL, never allocates,
// and returns the number of characters written (for recording from a real-time loop).
std::size_t format_frame(const CanFrame& frame, std::span<char, kFrameTextCapacity> out) noexcept;
std::string format_frame(const CanFrame& frame);
CanFrame parse_frame(std::string_view text);  // timestamp 0; CandumpError (line 0) when invalid

// A whole line, without the newline. The interface must be 1-15 characters without spaces
// (interface names longer than that are cut off in writing, and an error in reading, as they cannot
// be SocketCAN names).
std::size_t format_candump_line(const CanFrame& frame, std::string_view interface,
                                std::span<char, kCandumpLineCapacity> out) noexcept;
std::string format_candump_line(const CandumpRecord& record);
CandumpRecord parse_candump_line(std::string_view line, std::size_t line_number = 0);

// Whole logs. Reading skips empty lines and lines starting with '#' (comments), and stops at the
// first bad line with a CandumpError naming it.
std::vector<CandumpRecord> read_candump_log(std::istream& in);
void write_candump_log(std::ostream& out, std::span<const CandumpRecord> records);

}  // namespace legbench::can
