#pragma once
// Helpers for the CANopen tests: frames from bytes, PDO mappings, an in-memory object dictionary
// behind SdoObjectAccess, and a loop that carries frames between an SdoClient and an SdoServer (the test
// is the bus; it can drop or alter frames on the way).

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include <legbench/drivers/can/can_frame.h>
#include <legbench/drivers/canopen/pdo.h>
#include <legbench/drivers/canopen/sdo_client.h>
#include <legbench/drivers/canopen/sdo_server.h>

namespace legbench::canopen::testing {

using namespace std::chrono_literals;

inline CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  return CanFrame::data(id, IdFormat::standard, bytes);
}

inline std::vector<std::uint8_t> bytes_of(const CanFrame& frame) {
  return {frame.payload().begin(), frame.payload().end()};
}

inline std::vector<std::uint8_t> bytes_of(std::span<const std::uint8_t> bytes) { return {bytes.begin(), bytes.end()}; }

// Three 64-bit PDO mappings of the shape of a drive's cyclic PDOs: a command (i32, i16, u16), a
// state (i32, i16, u16) and a motion PDO (i32, i32), on manufacturer-specific objects. The CANopen
// layer knows no drive profile: legbench's own PDOs, on CiA 402 objects, are in
// drivers/cia402/default_pdos.h (and their tests in tests/drivers/cia402).
inline constexpr PdoMapping kCommandPdo{
    {{0x2000, 1}, PdoValueType::i32}, {{0x2000, 2}, PdoValueType::i16}, {{0x2000, 3}, PdoValueType::u16}};
inline constexpr PdoMapping kStatePdo{
    {{0x2001, 1}, PdoValueType::i32}, {{0x2001, 2}, PdoValueType::i16}, {{0x2001, 3}, PdoValueType::u16}};
inline constexpr PdoMapping kMotionPdo{{{0x2002, 1}, PdoValueType::i32}, {{0x2002, 2}, PdoValueType::i32}};

inline std::vector<std::uint8_t> pattern(std::size_t size, std::uint8_t seed = 1) {
  std::vector<std::uint8_t> bytes(size);
  for (std::size_t i = 0; i < size; ++i) bytes[i] = static_cast<std::uint8_t>(seed + 7 * i);
  return bytes;
}

// An object dictionary in a map, with the checks a device makes.
class MemoryObjectDictionary : public SdoObjectAccess {
 public:
  enum class Access { read_write, read_only, write_only };
  struct Entry {
    std::vector<std::uint8_t> value;
    Access access = Access::read_write;
    bool fixed_size = true;  // a basic type: writes must match its length; false: a string/domain
  };

  void add(ObjectAddress object, std::vector<std::uint8_t> value, Access access = Access::read_write,
           bool fixed_size = true) {
    entries_[object] = Entry{std::move(value), access, fixed_size};
  }
  const std::vector<std::uint8_t>& value(ObjectAddress object) const { return entries_.at(object).value; }
  std::size_t writes() const { return writes_.size(); }
  const std::vector<std::pair<ObjectAddress, std::vector<std::uint8_t>>>& write_log() const { return writes_; }

  Result<std::vector<std::uint8_t>, AbortCode> read(ObjectAddress object) override {
    const auto found = find(object);
    if (!found) return fail(found.error());
    if ((*found)->access == Access::write_only) return fail(AbortCode::read_of_write_only);
    return (*found)->value;
  }

  Result<void, AbortCode> write(ObjectAddress object, std::span<const std::uint8_t> data) override {
    const auto checked = check_write(object, data.size());
    if (!checked) return checked;
    entries_[object].value.assign(data.begin(), data.end());
    writes_.emplace_back(object, std::vector<std::uint8_t>(data.begin(), data.end()));
    return {};
  }

  Result<void, AbortCode> check_write(ObjectAddress object, std::optional<std::size_t> size) override {
    const auto found = find(object);
    if (!found) return fail(found.error());
    if ((*found)->access == Access::read_only) return fail(AbortCode::write_of_read_only);
    if ((*found)->fixed_size && size) {
      if (*size > (*found)->value.size()) return fail(AbortCode::length_too_high);
      if (*size < (*found)->value.size()) return fail(AbortCode::length_too_low);
    }
    return {};
  }

 private:
  Result<Entry*, AbortCode> find(ObjectAddress object) {
    const auto it = entries_.find(object);
    if (it != entries_.end()) return &it->second;
    for (const auto& [address, entry] : entries_) {
      if (address.index == object.index) return fail(AbortCode::sub_index_does_not_exist);
    }
    return fail(AbortCode::object_does_not_exist);
  }

  std::map<ObjectAddress, Entry> entries_;
  std::vector<std::pair<ObjectAddress, std::vector<std::uint8_t>>> writes_;
};

// Everything that crossed the bus during a transfer, and how it ended.
struct Exchange {
  std::vector<CanFrame> requests;   // client -> server, as the server received them
  std::vector<CanFrame> responses;  // server -> client, as the client received them
  SdoClientEvent outcome;           // the client's last event: completed, aborted or ignored
};

// Carries `first` to the server and every answer back until the client completes or aborts (or
// the server stays silent). `tamper_request` / `tamper_response` may alter frames in flight.
inline Exchange run_transfer(SdoClient& client, SdoServer& server, CanFrame first,
                             std::function<void(std::size_t, CanFrame&)> tamper_request = {},
                             std::function<void(std::size_t, CanFrame&)> tamper_response = {},
                             std::size_t max_steps = 10'000) {
  Exchange exchange{{}, {}, SdoIgnored{}};
  std::chrono::nanoseconds now{0};
  CanFrame request = first;
  for (std::size_t step = 0; step < max_steps; ++step) {
    if (tamper_request) tamper_request(exchange.requests.size(), request);
    exchange.requests.push_back(request);
    std::optional<CanFrame> response = server.on_frame(request, now);
    now += 1ms;
    if (!response) return exchange;  // the server answers nothing (the client's abort)
    if (tamper_response) tamper_response(exchange.responses.size(), *response);
    exchange.responses.push_back(*response);
    exchange.outcome = client.on_frame(*response, now);
    now += 1ms;
    if (const auto* send = std::get_if<SdoSend>(&exchange.outcome)) {
      request = send->frame;
      continue;
    }
    if (const auto* aborted = std::get_if<SdoAborted>(&exchange.outcome)) {
      if (aborted->frame) {  // the client's abort goes to the server too
        exchange.requests.push_back(*aborted->frame);
        EXPECT_FALSE(server.on_frame(*aborted->frame, now).has_value()) << "an abort is never answered";
      }
    }
    return exchange;
  }
  ADD_FAILURE() << "transfer did not end within " << max_steps << " steps";
  return exchange;
}

}  // namespace legbench::canopen::testing
