#pragma once
// SYNC, CiA 301 7.2.5: the master's broadcast that paces synchronous PDOs, COB-ID 080h by default
// (object 1005h). Without a counter it carries no data; with object 1019h (synchronous counter
// overflow value) set to 2..240 it carries one byte, a counter that runs 1, 2, ... overflow value,
// then starts again at 1.

#include <chrono>
#include <cstdint>
#include <optional>

#include <legbench/drivers/canopen/cob_id.h>
#include <legbench/drivers/canopen/decode_error.h>
#include <legbench/drivers/canopen/result.h>

namespace legbench::canopen {

inline constexpr std::uint8_t kSyncCounterMin = 1;    // the first counter value after a reset
inline constexpr std::uint8_t kSyncCounterMax = 240;  // the largest counter (and overflow value)
inline constexpr std::uint8_t kSyncNoCounter = 0;     // 1019h = 0: SYNC without a counter
inline constexpr std::uint8_t kSyncOverflowMin = 2;   // 1019h = 1 and 241..255 are reserved
inline constexpr std::size_t kSyncCounterLength = 1;

// Object 1005h (COB-ID SYNC): bit 30 = this device generates SYNC, bit 29 = 29-bit identifier.
inline constexpr std::uint32_t kSyncCobIdGenerateBit = 1u << 30;
inline constexpr std::uint32_t kSyncCobIdExtendedBit = 1u << 29;

constexpr bool is_valid_sync_counter(unsigned value) { return value >= kSyncCounterMin && value <= kSyncCounterMax; }
constexpr bool is_valid_sync_overflow(unsigned value) {
  return value == kSyncNoCounter || (value >= kSyncOverflowMin && value <= kSyncCounterMax);
}

struct Sync {
  std::optional<std::uint8_t> counter;  // 1..240 when the producer counts
  friend bool operator==(const Sync&, const Sync&) = default;
};

// std::invalid_argument for a counter outside 1..240 or an identifier above 7FFh.
CanFrame encode_sync(std::optional<std::uint8_t> counter = std::nullopt, std::uint32_t cob_id = kCobIdSync);
Result<Sync, DecodeError> decode_sync(const CanFrame& frame, std::uint32_t cob_id = kCobIdSync);

// A SYNC every period on virtual time: due(now) returns the SYNC on the first call and then each
// time a period has passed. A call late by a period or more does not send the missed SYNCs (a
// burst would upset every synchronous drive); it counts them in missed() and restarts from now.
class SyncProducer {
 public:
  // std::invalid_argument for a period <= 0 or an overflow value other than 0 or 2..240.
  explicit SyncProducer(std::chrono::nanoseconds period, std::uint8_t counter_overflow = kSyncNoCounter,
                        std::uint32_t cob_id = kCobIdSync);

  std::optional<CanFrame> due(std::chrono::nanoseconds now);
  // The SYNC to send now regardless of the schedule (lockstep mode: one SYNC per step).
  CanFrame next();

  std::chrono::nanoseconds period() const { return period_; }
  std::uint8_t counter_overflow() const { return overflow_; }
  std::optional<std::chrono::nanoseconds> next_due() const { return next_; }
  std::uint64_t sent() const { return sent_; }
  std::uint64_t missed() const { return missed_; }
  // CiA 301 1019h: the counter restarts at 1 (e.g. when the master enters operational).
  void reset_counter() { counter_ = kSyncCounterMin; }

 private:
  std::chrono::nanoseconds period_;
  std::uint8_t overflow_;
  std::uint32_t cob_id_;
  std::uint8_t counter_ = kSyncCounterMin;
  std::optional<std::chrono::nanoseconds> next_;
  std::uint64_t sent_ = 0;
  std::uint64_t missed_ = 0;
};

}  // namespace legbench::canopen
