#include <legbench/drivers/can/can_frame.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <ostream>
#include <string>

namespace legbench::can {

namespace {

// DLC -> FD length, as in ISO 11898-1:2015 table 5 (and can-utils' dlc2len).
constexpr std::array<std::uint8_t, 16> kDlcToLength{0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};

constexpr std::uint8_t kKnownFdFlags = CANFD_BRS | CANFD_ESI | CANFD_FDF;

// Why a set of fields is not a valid frame: the rule broken and the offending value. Kept as plain
// data so that the noexcept paths can check without building a message.
struct Defect {
  const char* rule = nullptr;
  std::uint32_t value = 0;
  bool hex = false;
  explicit operator bool() const { return rule != nullptr; }
};

std::string describe(const Defect& defect) {
  char value[16];
  std::snprintf(value, sizeof value, defect.hex ? "0x%X" : "%u", defect.value);
  return std::string(defect.rule) + " (got " + value + ")";
}

[[noreturn]] void throw_defect(const Defect& defect) { throw FrameError(describe(defect)); }

Defect check_id(std::uint32_t id, IdFormat format) {
  if (format == IdFormat::standard && (id & ~kStandardIdMask) != 0) {
    return {"a standard (11-bit) CAN identifier must be at most 0x7FF", id, true};
  }
  if (format == IdFormat::extended && (id & ~kExtendedIdMask) != 0) {
    return {"an extended (29-bit) CAN identifier must be at most 0x1FFFFFFF", id, true};
  }
  return {};
}

Defect check_classic_length(std::size_t length) {
  if (length > kClassicMaxLength) {
    return {"a classic CAN frame carries at most 8 data bytes", static_cast<std::uint32_t>(length)};
  }
  return {};
}

Defect check_fd_length(std::size_t length) {
  if (!is_valid_fd_length(length)) {
    return {"a CAN FD frame carries 0-8, 12, 16, 20, 24, 32, 48 or 64 data bytes",
            static_cast<std::uint32_t>(length)};
  }
  return {};
}

// The identifier and its format from a raw can_id (the caller has dealt with the ERR/RTR flags).
Defect split_can_id(canid_t can_id, std::uint32_t& id, IdFormat& format) {
  format = (can_id & CAN_EFF_FLAG) != 0 ? IdFormat::extended : IdFormat::standard;
  const std::uint32_t bits = can_id & CAN_EFF_MASK;
  id = bits;
  return check_id(bits, format);
}

}  // namespace

bool is_valid_fd_length(std::size_t length) {
  return std::ranges::find(kDlcToLength, length) != kDlcToLength.end();
}

std::uint8_t length_to_dlc(std::size_t length) {
  for (std::uint8_t dlc = 0; dlc < kDlcToLength.size(); ++dlc) {
    if (kDlcToLength[dlc] >= length) return dlc;
  }
  throw FrameError(describe({"a CAN frame carries at most 64 data bytes", static_cast<std::uint32_t>(length)}));
}

std::size_t dlc_to_length(std::uint8_t dlc) {
  if (dlc >= kDlcToLength.size()) {
    throw FrameError(describe({"a DLC is 4 bits, 0-15", dlc}));
  }
  return kDlcToLength[dlc];
}

CanFrame CanFrame::data(std::uint32_t id, IdFormat format, std::span<const std::uint8_t> payload) {
  if (Defect d = check_id(id, format)) throw_defect(d);
  if (Defect d = check_classic_length(payload.size())) throw_defect(d);
  CanFrame frame;
  frame.id_ = id;
  frame.format_ = format;
  frame.kind_ = FrameKind::data;
  frame.length_ = static_cast<std::uint8_t>(payload.size());
  std::ranges::copy(payload, frame.data_.begin());
  return frame;
}

CanFrame CanFrame::data(std::uint32_t id, IdFormat format, std::initializer_list<std::uint8_t> payload) {
  return data(id, format, std::span<const std::uint8_t>(payload.begin(), payload.size()));
}

CanFrame CanFrame::remote(std::uint32_t id, IdFormat format, std::size_t requested_length) {
  if (Defect d = check_id(id, format)) throw_defect(d);
  if (Defect d = check_classic_length(requested_length)) throw_defect(d);
  CanFrame frame;
  frame.id_ = id;
  frame.format_ = format;
  frame.kind_ = FrameKind::remote;
  frame.length_ = static_cast<std::uint8_t>(requested_length);
  return frame;
}

CanFrame CanFrame::fd(std::uint32_t id, IdFormat format, std::span<const std::uint8_t> payload,
                      FdFlags flags) {
  if (Defect d = check_id(id, format)) throw_defect(d);
  if (Defect d = check_fd_length(payload.size())) throw_defect(d);
  CanFrame frame;
  frame.id_ = id;
  frame.format_ = format;
  frame.kind_ = FrameKind::fd_data;
  frame.length_ = static_cast<std::uint8_t>(payload.size());
  frame.fd_flags_ = flags;
  std::ranges::copy(payload, frame.data_.begin());
  return frame;
}

CanFrame CanFrame::fd(std::uint32_t id, IdFormat format, std::initializer_list<std::uint8_t> payload,
                      FdFlags flags) {
  return fd(id, format, std::span<const std::uint8_t>(payload.begin(), payload.size()), flags);
}

CanFrame CanFrame::error(ErrorClasses classes, const ErrorDetails& details) {
  const auto bytes = details.to_bytes();
  return error_from_bytes(classes, bytes);
}

CanFrame CanFrame::error_from_bytes(ErrorClasses classes, std::span<const std::uint8_t> data) {
  if (Defect d = check_classic_length(data.size())) throw_defect(d);
  CanFrame frame;
  frame.id_ = classes.bits();
  frame.kind_ = FrameKind::error;
  frame.length_ = static_cast<std::uint8_t>(data.size());
  std::ranges::copy(data, frame.data_.begin());
  return frame;
}

void CanFrame::set_len8_dlc(std::uint8_t dlc) {
  if (dlc == 0) {
    len8_dlc_ = 0;
    return;
  }
  if (kind_ != FrameKind::data || length_ != kClassicMaxLength) {
    throw FrameError("a raw DLC above 8 (len8_dlc) belongs only to a classic data frame of 8 bytes");
  }
  if (dlc < kFirstLen8Dlc || dlc > kLastLen8Dlc) {
    throw FrameError(describe({"len8_dlc is 0 or a DLC of 9-15", dlc}));
  }
  len8_dlc_ = dlc;
}

can_frame CanFrame::to_can_frame() const {
  if (is_fd()) throw FrameError("a CAN FD frame does not fit a struct can_frame; use to_canfd_frame()");
  can_frame raw{};  // value-initialised: padding, reserved bytes and unused data are zero
  raw.can_id = id_;
  if (is_error()) {
    raw.can_id |= CAN_ERR_FLAG;
  } else {
    if (is_extended()) raw.can_id |= CAN_EFF_FLAG;
    if (is_remote()) raw.can_id |= CAN_RTR_FLAG;
  }
  raw.len = length_;
  raw.len8_dlc = len8_dlc_;
  if (!is_remote()) std::memcpy(raw.data, data_.data(), length_);
  return raw;
}

canfd_frame CanFrame::to_canfd_frame() const {
  if (!is_fd()) throw FrameError("a classic CAN frame is a struct can_frame; use to_can_frame()");
  canfd_frame raw{};
  raw.can_id = id_ | (is_extended() ? CAN_EFF_FLAG : 0U);
  raw.len = length_;
  raw.flags = CANFD_FDF;
  if (fd_flags_.bit_rate_switch) raw.flags |= CANFD_BRS;
  if (fd_flags_.error_state_indicator) raw.flags |= CANFD_ESI;
  std::memcpy(raw.data, data_.data(), length_);
  return raw;
}

// The decoders rebuild the frame with the public factories, so that every invariant is checked in
// one place; they report a Defect instead of throwing so that the try_ variants stay noexcept.
namespace {

Defect decode_classic(const can_frame& raw, CanFrame& out) {
  const bool error = (raw.can_id & CAN_ERR_FLAG) != 0;
  const bool remote = (raw.can_id & CAN_RTR_FLAG) != 0;
  if (Defect d = check_classic_length(raw.len)) return d;
  if (error) {
    if ((raw.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) != 0) {
      return {"an error frame carries neither CAN_EFF_FLAG nor CAN_RTR_FLAG", raw.can_id, true};
    }
    if (raw.len8_dlc != 0) return {"an error frame has no raw DLC (len8_dlc)", raw.len8_dlc};
    out = CanFrame::error_from_bytes(ErrorClasses::from_bits(raw.can_id & CAN_ERR_MASK),
                                     std::span<const std::uint8_t>(raw.data, raw.len));
    return {};
  }
  std::uint32_t id = 0;
  IdFormat format{};
  if (Defect d = split_can_id(raw.can_id, id, format)) return d;
  if (remote) {
    if (raw.len8_dlc != 0) return {"a remote frame here has no raw DLC (len8_dlc)", raw.len8_dlc};
    out = CanFrame::remote(id, format, raw.len);
    return {};
  }
  if (raw.len8_dlc != 0) {
    if (raw.len != kClassicMaxLength) {
      return {"len8_dlc is set only on 8-byte frames; this frame has length", raw.len};
    }
    if (raw.len8_dlc < kFirstLen8Dlc || raw.len8_dlc > kLastLen8Dlc) {
      return {"len8_dlc is 0 or a DLC of 9-15", raw.len8_dlc};
    }
  }
  out = CanFrame::data(id, format, std::span<const std::uint8_t>(raw.data, raw.len));
  out.set_len8_dlc(raw.len8_dlc);
  return {};
}

Defect decode_fd(const canfd_frame& raw, CanFrame& out) {
  if ((raw.can_id & CAN_ERR_FLAG) != 0) {
    return {"an error frame is a classic struct can_frame, not a canfd_frame", raw.can_id, true};
  }
  if ((raw.can_id & CAN_RTR_FLAG) != 0) {
    return {"CAN FD has no remote frames, but CAN_RTR_FLAG is set", raw.can_id, true};
  }
  if ((raw.flags & ~kKnownFdFlags) != 0) {
    return {"unknown CAN FD flags (known: CANFD_BRS, CANFD_ESI, CANFD_FDF)", raw.flags, true};
  }
  if (Defect d = check_fd_length(raw.len)) return d;
  std::uint32_t id = 0;
  IdFormat format{};
  if (Defect d = split_can_id(raw.can_id, id, format)) return d;
  const FdFlags flags{.bit_rate_switch = (raw.flags & CANFD_BRS) != 0,
                      .error_state_indicator = (raw.flags & CANFD_ESI) != 0};
  out = CanFrame::fd(id, format, std::span<const std::uint8_t>(raw.data, raw.len), flags);
  return {};
}

}  // namespace

CanFrame CanFrame::from_can_frame(const can_frame& raw) {
  CanFrame frame;
  if (Defect d = decode_classic(raw, frame)) throw_defect(d);
  return frame;
}

CanFrame CanFrame::from_canfd_frame(const canfd_frame& raw) {
  CanFrame frame;
  if (Defect d = decode_fd(raw, frame)) throw_defect(d);
  return frame;
}

std::optional<CanFrame> CanFrame::try_from_can_frame(const can_frame& raw) noexcept {
  CanFrame frame;
  if (decode_classic(raw, frame)) return std::nullopt;
  return frame;
}

std::optional<CanFrame> CanFrame::try_from_canfd_frame(const canfd_frame& raw) noexcept {
  CanFrame frame;
  if (decode_fd(raw, frame)) return std::nullopt;
  return frame;
}

std::size_t CanFrame::encode(std::span<std::byte, kFdWireSize> out) const noexcept {
  if (is_fd()) {
    const canfd_frame raw = to_canfd_frame();
    std::memcpy(out.data(), &raw, sizeof raw);
    return sizeof raw;
  }
  const can_frame raw = to_can_frame();
  std::memcpy(out.data(), &raw, sizeof raw);
  return sizeof raw;
}

CanFrame CanFrame::decode(std::span<const std::byte> packet) {
  if (packet.size() == kClassicWireSize) {
    can_frame raw;
    std::memcpy(&raw, packet.data(), sizeof raw);
    return from_can_frame(raw);
  }
  if (packet.size() == kFdWireSize) {
    canfd_frame raw;
    std::memcpy(&raw, packet.data(), sizeof raw);
    return from_canfd_frame(raw);
  }
  throw FrameError(describe({"a CAN packet is exactly 16 (struct can_frame) or 72 (struct canfd_frame) "
                             "bytes",
                             static_cast<std::uint32_t>(packet.size())}));
}

std::optional<CanFrame> CanFrame::try_decode(std::span<const std::byte> packet) noexcept {
  if (packet.size() == kClassicWireSize) {
    can_frame raw;
    std::memcpy(&raw, packet.data(), sizeof raw);
    return try_from_can_frame(raw);
  }
  if (packet.size() == kFdWireSize) {
    canfd_frame raw;
    std::memcpy(&raw, packet.data(), sizeof raw);
    return try_from_canfd_frame(raw);
  }
  return std::nullopt;
}

bool same_frame(const CanFrame& a, const CanFrame& b) {
  CanFrame b_at_a_time = b;
  b_at_a_time.set_timestamp(a.timestamp());
  return a == b_at_a_time;
}

std::ostream& operator<<(std::ostream& out, const CanFrame& frame) {
  if (frame.is_error()) {
    out << "error{" << error_classes_to_string(frame.error_classes()) << "}#";
  } else {
    char id[16];
    std::snprintf(id, sizeof id, frame.is_extended() ? "%08X" : "%03X", frame.id());
    out << id << (frame.is_fd() ? "##" : "#");
  }
  if (frame.is_remote()) return out << 'R' << frame.length();
  if (frame.is_fd()) {
    out << (frame.fd_flags().bit_rate_switch ? 'B' : '-') << (frame.fd_flags().error_state_indicator ? 'E' : '-')
        << ' ';
  }
  static constexpr char kHex[] = "0123456789ABCDEF";
  for (std::uint8_t byte : frame.payload()) out << kHex[byte >> 4] << kHex[byte & 0x0F];
  if (frame.len8_dlc() != 0) out << " dlc=" << int{frame.len8_dlc()};
  return out;
}

}  // namespace legbench::can
