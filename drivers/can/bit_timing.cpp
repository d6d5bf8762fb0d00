#include <legbench/drivers/can/bit_timing.h>

namespace legbench::can {

namespace {

// Field lengths in bits (ISO 11898-1). Named once here so that the sums below read like the
// header's formula.
constexpr std::uint32_t kStuffedStandardHeaderAndCrc = 34;  // SOF ID RTR IDE r0 DLC CRC
constexpr std::uint32_t kStuffedExtendedHeaderAndCrc = 54;  // SOF ID SRR IDE ID' RTR r1 r0 DLC CRC
constexpr std::uint32_t kClassicUnstuffedTail = 13;         // CRC del, ACK, ACK del, EOF 7, IFS 3

constexpr std::uint32_t kFdStandardArbitration = 17;  // SOF ID RRS IDE FDF res BRS
constexpr std::uint32_t kFdExtendedArbitration = 36;  // SOF ID SRR IDE ID' RRS FDF res BRS
constexpr std::uint32_t kFdEsiAndDlc = 5;
constexpr std::uint32_t kFdStuffCount = 4;
constexpr std::uint32_t kFdShortCrc = 17;             // up to 16 data bytes
constexpr std::uint32_t kFdLongCrc = 21;
constexpr std::size_t kFdShortCrcMaxLength = 16;
constexpr std::uint32_t kFdCrcDelimiter = 1;
constexpr std::uint32_t kFdNominalTail = 12;          // ACK, ACK del, EOF 7, IFS 3

constexpr std::uint32_t kBitsPerByte = 8;
constexpr std::uint32_t kStuffRun = 4;  // after the first run of 5, one stuff bit per 4 more bits

constexpr std::uint32_t worst_case_stuff_bits(std::uint32_t stuffed_bits) {
  return stuffed_bits == 0 ? 0 : (stuffed_bits - 1) / kStuffRun;
}

static_assert(kStuffedStandardHeaderAndCrc + 8 * kBitsPerByte + kClassicUnstuffedTail +
                      worst_case_stuff_bits(kStuffedStandardHeaderAndCrc + 8 * kBitsPerByte) ==
                  135,
              "the textbook worst case of a standard 8-byte frame");
static_assert(kStuffedExtendedHeaderAndCrc + 8 * kBitsPerByte + kClassicUnstuffedTail +
                      worst_case_stuff_bits(kStuffedExtendedHeaderAndCrc + 8 * kBitsPerByte) ==
                  160,
              "the textbook worst case of an extended 8-byte frame");

FrameBits classic_bits(const CanFrame& frame) {
  const std::uint32_t data_bits =
      frame.is_remote() ? 0 : static_cast<std::uint32_t>(frame.length()) * kBitsPerByte;
  const std::uint32_t stuffed =
      (frame.is_extended() ? kStuffedExtendedHeaderAndCrc : kStuffedStandardHeaderAndCrc) + data_bits;
  return {stuffed + worst_case_stuff_bits(stuffed) + kClassicUnstuffedTail, 0};
}

FrameBits fd_bits(const CanFrame& frame) {
  const std::uint32_t arbitration = frame.is_extended() ? kFdExtendedArbitration : kFdStandardArbitration;
  const std::uint32_t data_dynamic =
      kFdEsiAndDlc + static_cast<std::uint32_t>(frame.length()) * kBitsPerByte;
  const std::uint32_t all_stuff = worst_case_stuff_bits(arbitration + data_dynamic);
  const std::uint32_t arbitration_stuff = worst_case_stuff_bits(arbitration);
  const std::uint32_t crc = frame.length() <= kFdShortCrcMaxLength ? kFdShortCrc : kFdLongCrc;
  const std::uint32_t fixed_stuff = (kFdStuffCount + crc + kStuffRun - 1) / kStuffRun;
  return {arbitration + arbitration_stuff + kFdNominalTail,
          data_dynamic + (all_stuff - arbitration_stuff) + kFdStuffCount + crc + fixed_stuff +
              kFdCrcDelimiter};
}

std::chrono::nanoseconds bits_at(std::uint64_t bits, std::uint32_t bps) {
  constexpr std::uint64_t kNanosecondsPerSecond = 1'000'000'000;
  return std::chrono::nanoseconds((bits * kNanosecondsPerSecond + bps - 1) / bps);
}

}  // namespace

FrameBits worst_case_frame_bits(const CanFrame& frame) {
  switch (frame.kind()) {
    case FrameKind::data:
    case FrameKind::remote: return classic_bits(frame);
    case FrameKind::fd_data: return fd_bits(frame);
    case FrameKind::error: return {};
  }
  return {};
}

std::chrono::nanoseconds frame_duration(const CanFrame& frame, const BitRates& rates) {
  const FrameBits bits = worst_case_frame_bits(frame);
  const bool switched = frame.is_fd() && frame.fd_flags().bit_rate_switch;
  if (!switched) return bits_at(bits.total(), rates.nominal_bps);
  return bits_at(bits.nominal, rates.nominal_bps) + bits_at(bits.data, rates.data_bps);
}

std::uint32_t arbitration_key(const CanFrame& frame) {
  // Bits in bus order: [31..21] base ID, [20] RTR (standard) or SRR (extended, recessive),
  // [19] IDE, [18..1] ID extension, [0] RTR of an extended frame. Absent bits are 0; they never
  // decide, because the frames differ earlier (IDE) or are the same frame.
  constexpr int kExtensionBits = CAN_EFF_ID_BITS - CAN_SFF_ID_BITS;  // 18
  const std::uint32_t remote = frame.is_remote() ? 1U : 0U;
  if (!frame.is_extended()) {
    const std::uint32_t base = frame.id() & kStandardIdMask;
    return (base << (kExtensionBits + 3)) | (remote << (kExtensionBits + 2));
  }
  const std::uint32_t base = (frame.id() >> kExtensionBits) & kStandardIdMask;
  const std::uint32_t extension = frame.id() & ((1U << kExtensionBits) - 1);
  constexpr std::uint32_t kRecessive = 1;
  return (base << (kExtensionBits + 3)) | (kRecessive << (kExtensionBits + 2)) |
         (kRecessive << (kExtensionBits + 1)) | (extension << 1) | remote;
}

}  // namespace legbench::can
