#include <legbench/drivers/canopen/sync.h>

#include <stdexcept>
#include <string>

namespace legbench::canopen {

using std::chrono::nanoseconds;

CanFrame encode_sync(std::optional<std::uint8_t> counter, std::uint32_t cob_id) {
  if (cob_id > can::kStandardIdMask) {
    throw std::invalid_argument("encode_sync: COB-ID " + std::to_string(cob_id) + " is not an 11-bit identifier");
  }
  if (!counter) return CanFrame::data(cob_id, IdFormat::standard, {});
  if (!is_valid_sync_counter(*counter)) {
    throw std::invalid_argument("encode_sync: the SYNC counter runs 1..240 (CiA 301 1019h), got " +
                                std::to_string(*counter));
  }
  return CanFrame::data(cob_id, IdFormat::standard, {*counter});
}

Result<Sync, DecodeError> decode_sync(const CanFrame& frame, std::uint32_t cob_id) {
  if (!is_classic_standard_data(frame)) return fail(DecodeError::wrong_frame_kind);
  if (frame.id() != cob_id) return fail(DecodeError::wrong_cob_id);
  const auto payload = frame.payload();
  if (payload.empty()) return Sync{};
  if (payload.size() != kSyncCounterLength) return fail(DecodeError::wrong_length);
  if (!is_valid_sync_counter(payload[0])) return fail(DecodeError::invalid_value);
  return Sync{payload[0]};
}

SyncProducer::SyncProducer(nanoseconds period, std::uint8_t counter_overflow, std::uint32_t cob_id)
    : period_(period), overflow_(counter_overflow), cob_id_(cob_id) {
  if (period.count() <= 0) {
    throw std::invalid_argument("SyncProducer: the communication cycle period (1006h) must be positive, got " +
                                std::to_string(period.count()) + " ns");
  }
  if (!is_valid_sync_overflow(counter_overflow)) {
    throw std::invalid_argument("SyncProducer: the counter overflow value (1019h) must be 0 or 2..240, got " +
                                std::to_string(counter_overflow));
  }
  if (cob_id > can::kStandardIdMask) {
    throw std::invalid_argument("SyncProducer: COB-ID " + std::to_string(cob_id) + " is not an 11-bit identifier");
  }
}

CanFrame SyncProducer::next() {
  ++sent_;
  if (overflow_ == kSyncNoCounter) return encode_sync(std::nullopt, cob_id_);
  const std::uint8_t counter = counter_;
  counter_ = counter_ >= overflow_ ? kSyncCounterMin : static_cast<std::uint8_t>(counter_ + 1);
  return encode_sync(counter, cob_id_);
}

std::optional<CanFrame> SyncProducer::due(nanoseconds now) {
  if (next_ && now < *next_) return std::nullopt;
  if (next_ && now - *next_ >= period_) {
    missed_ += static_cast<std::uint64_t>((now - *next_) / period_);
    next_ = now + period_;
  } else {
    next_ = next_ ? *next_ + period_ : now + period_;
  }
  return next();
}

}  // namespace legbench::canopen
