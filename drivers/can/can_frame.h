#pragma once
// CanFrame: one CAN frame as SocketCAN knows it, as a value type.
//   - classic data frames: 11-bit or 29-bit identifier, 0-8 data bytes, optionally the raw DLC 9-15
//     of an 8-byte frame (len8_dlc);
//   - classic remote frames (RTR): identifier and a requested length 0-8, no data;
//   - CAN FD data frames: 0-64 bytes in the lengths a DLC can express (0-8, 12, 16, 20, 24, 32, 48,
//     64), with the bit-rate-switch (BRS) and error-state-indicator (ESI) flags;
//   - error frames (CAN_ERR_FLAG): the error classes of linux/can/error.h in the identifier bits
//     and 8 data bytes of details (see can_error.h).
// It converts to and from struct can_frame / struct canfd_frame byte for byte, which is also the wire
// format of the virtual hub. Every constructor validates, so a CanFrame is always a frame the kernel
// would accept; bytes beyond the length are always zero.

#include <linux/can.h>

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <iosfwd>
#include <optional>
#include <span>
#include <stdexcept>

#include <legbench/drivers/can/can_error.h>

namespace legbench::can {

// When a frame was seen on the bus: nanoseconds since the CLOCK_REALTIME epoch (the clock candump
// logs use). Zero for frames that have not been received.
using Timestamp = std::chrono::nanoseconds;

enum class IdFormat : std::uint8_t {
  standard,  // 11-bit identifier (CAN 2.0A, "SFF")
  extended,  // 29-bit identifier (CAN 2.0B, "EFF")
};

enum class FrameKind : std::uint8_t {
  data,     // classic data frame
  remote,   // classic remote transmission request
  fd_data,  // CAN FD data frame (FD has no remote frames)
  error,    // error report from the controller or the virtual hub
};

inline constexpr std::uint32_t kStandardIdMask = CAN_SFF_MASK;  // the 11 identifier bits
inline constexpr std::uint32_t kExtendedIdMask = CAN_EFF_MASK;  // the 29 identifier bits
inline constexpr std::size_t kClassicMaxLength = CAN_MAX_DLEN;  // 8
inline constexpr std::size_t kFdMaxLength = CANFD_MAX_DLEN;     // 64
inline constexpr std::size_t kClassicWireSize = CAN_MTU;        // sizeof(struct can_frame) = 16
inline constexpr std::size_t kFdWireSize = CANFD_MTU;           // sizeof(struct canfd_frame) = 72
inline constexpr std::uint8_t kFirstLen8Dlc = CAN_MAX_DLC + 1;  // 9: first DLC above 8 data bytes
inline constexpr std::uint8_t kLastLen8Dlc = CAN_MAX_RAW_DLC;   // 15

struct FdFlags {
  bool bit_rate_switch = false;        // CANFD_BRS: the data phase uses the data bit rate
  bool error_state_indicator = false;  // CANFD_ESI: the sender is error-passive
  friend bool operator==(FdFlags, FdFlags) = default;
};

// CAN FD lengths: only those a DLC of 0-15 can express.
bool is_valid_fd_length(std::size_t length);
std::uint8_t length_to_dlc(std::size_t length);  // the smallest DLC holding `length` bytes (<= 64)
std::size_t dlc_to_length(std::uint8_t dlc);     // FD meaning of a DLC 0-15

// An invalid frame: bad length, identifier out of range, contradicting flags. The message names the
// rule and the value.
class FrameError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class CanFrame {
 public:
  CanFrame() = default;  // classic data frame, standard identifier 0, no data

  static CanFrame data(std::uint32_t id, IdFormat format, std::span<const std::uint8_t> payload);
  static CanFrame data(std::uint32_t id, IdFormat format, std::initializer_list<std::uint8_t> payload);
  static CanFrame remote(std::uint32_t id, IdFormat format, std::size_t requested_length = 0);
  static CanFrame fd(std::uint32_t id, IdFormat format, std::span<const std::uint8_t> payload,
                     FdFlags flags = {});
  static CanFrame fd(std::uint32_t id, IdFormat format, std::initializer_list<std::uint8_t> payload,
                     FdFlags flags = {});
  // An error frame as the kernel sends it: CAN_ERR_DLC (8) data bytes.
  static CanFrame error(ErrorClasses classes, const ErrorDetails& details = {});
  // An error frame with these data bytes verbatim (0-8 of them, reserved data[5] included), as read
  // from the kernel or a log.
  static CanFrame error_from_bytes(ErrorClasses classes, std::span<const std::uint8_t> data);

  FrameKind kind() const { return kind_; }
  bool is_fd() const { return kind_ == FrameKind::fd_data; }
  bool is_remote() const { return kind_ == FrameKind::remote; }
  bool is_error() const { return kind_ == FrameKind::error; }

  // The 11- or 29-bit identifier; for error frames the error class bits (as SocketCAN stores them).
  std::uint32_t id() const { return id_; }
  IdFormat id_format() const { return format_; }
  bool is_extended() const { return format_ == IdFormat::extended; }

  // Data bytes; for a remote frame the requested length (it carries no data).
  std::size_t length() const { return length_; }
  std::span<const std::uint8_t> payload() const {
    return {data_.data(), is_remote() ? std::size_t{0} : length_};
  }
  std::span<std::uint8_t> mutable_payload() {
    return {data_.data(), is_remote() ? std::size_t{0} : length_};
  }

  FdFlags fd_flags() const { return fd_flags_; }
  // The raw DLC 9-15 of a classic 8-byte data frame, or 0 (= the DLC is the length).
  std::uint8_t len8_dlc() const { return len8_dlc_; }
  void set_len8_dlc(std::uint8_t dlc);

  ErrorClasses error_classes() const {
    return is_error() ? ErrorClasses::from_bits(id_) : ErrorClasses{};
  }
  ErrorDetails error_details() const { return ErrorDetails::from_bytes(payload()); }

  Timestamp timestamp() const { return timestamp_; }
  void set_timestamp(Timestamp timestamp) { timestamp_ = timestamp; }

  // SocketCAN structures. Classic kinds (data, remote, error) are struct can_frame; FD frames are
  // struct canfd_frame, always with CANFD_FDF set (the kernel's convention since CAN XL; older
  // kernels leave it clear, and from_canfd_frame accepts both). Reserved bytes and data beyond the
  // length are zero going out and ignored coming in, as the kernel does. from_* throw FrameError.
  can_frame to_can_frame() const;      // FrameError for an FD frame
  canfd_frame to_canfd_frame() const;  // FrameError for a classic frame
  static CanFrame from_can_frame(const can_frame& raw);
  static CanFrame from_canfd_frame(const canfd_frame& raw);
  // The same without exceptions, for paths that count bad input instead of failing on it.
  static std::optional<CanFrame> try_from_can_frame(const can_frame& raw) noexcept;
  static std::optional<CanFrame> try_from_canfd_frame(const canfd_frame& raw) noexcept;

  // The wire form: the bytes of the struct as written to a CAN_RAW socket or a virtual hub socket.
  std::size_t wire_size() const { return is_fd() ? kFdWireSize : kClassicWireSize; }
  std::size_t encode(std::span<std::byte, kFdWireSize> out) const noexcept;  // returns wire_size()
  // A packet of exactly 16 or 72 bytes; anything else is a FrameError.
  static CanFrame decode(std::span<const std::byte> packet);
  static std::optional<CanFrame> try_decode(std::span<const std::byte> packet) noexcept;

  // Equal in every field, the timestamp included (see same_frame() for bus content only).
  friend bool operator==(const CanFrame&, const CanFrame&) = default;

 private:
  std::array<std::uint8_t, kFdMaxLength> data_{};
  Timestamp timestamp_{};
  std::uint32_t id_ = 0;
  IdFormat format_ = IdFormat::standard;
  FrameKind kind_ = FrameKind::data;
  std::uint8_t length_ = 0;
  std::uint8_t len8_dlc_ = 0;
  FdFlags fd_flags_{};
};

// The same frame on the bus: equal in everything but the timestamp.
bool same_frame(const CanFrame& a, const CanFrame& b);

// Short human-readable form for test failures and messages, e.g. "123#DEADBEEF (classic)".
std::ostream& operator<<(std::ostream& out, const CanFrame& frame);

}  // namespace legbench::can
