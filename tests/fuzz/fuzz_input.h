#pragma once
// The fuzzer's bytes as a stream of small fields, for targets that need more than one string: a
// frame, a time step, a choice. Reading past the end gives zeros, so every input is a valid stream
// and the fuzzer's mutations stay meaningful field by field.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace legbench::fuzz {

class FuzzInput {
 public:
  FuzzInput(const std::uint8_t* data, std::size_t size) : bytes_(data, size) {}

  bool empty() const { return bytes_.empty(); }
  std::size_t remaining() const { return bytes_.size(); }

  std::uint8_t u8() {
    if (bytes_.empty()) return 0;
    const std::uint8_t value = bytes_.front();
    bytes_ = bytes_.subspan(1);
    return value;
  }
  std::uint16_t u16() { return static_cast<std::uint16_t>(u8() | (u8() << 8)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(u16()) | (static_cast<std::uint32_t>(u16()) << 16); }

  // Up to `count` bytes (fewer at the end).
  std::span<const std::uint8_t> bytes(std::size_t count) {
    const std::size_t taken = count < bytes_.size() ? count : bytes_.size();
    const std::span<const std::uint8_t> out = bytes_.first(taken);
    bytes_ = bytes_.subspan(taken);
    return out;
  }
  std::span<const std::uint8_t> rest() { return bytes(bytes_.size()); }

 private:
  std::span<const std::uint8_t> bytes_;
};

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace legbench::fuzz
