#pragma once
// Where the emulator's frames go: a tiny interface, so that the pure drive code never touches a bus.
// FrameList is the fixed-capacity one the runner and the tests use: no allocation, ever; frames beyond
// its capacity are counted, not stored (one SYNC of three drives sends at most 3 x 4 TPDOs + EMCYs).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include <legbench/drivers/can/can_frame.h>

namespace legbench::emulator {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void send(const can::CanFrame& frame) = 0;
  // The frames sent so far may go out now. The emulator calls it once its TPDOs of a SYNC are in,
  // before it steps the physics, so that the master does not wait for the physics (as a real drive
  // samples its actual values at the SYNC and sends them at once). A list that only collects ignores it.
  virtual void flush() {}
};

class FrameList final : public FrameSink {
 public:
  static constexpr std::size_t kCapacity = 64;

  void send(const can::CanFrame& frame) override {
    if (size_ < kCapacity) {
      frames_[size_++] = frame;
    } else {
      ++overflowed_;
    }
  }
  std::span<const can::CanFrame> frames() const { return {frames_.data(), size_}; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const can::CanFrame& operator[](std::size_t i) const { return frames_[i]; }
  void clear() { size_ = 0; }
  std::uint64_t overflowed() const { return overflowed_; }

 private:
  std::array<can::CanFrame, kCapacity> frames_{};
  std::size_t size_ = 0;
  std::uint64_t overflowed_ = 0;
};

}  // namespace legbench::emulator
