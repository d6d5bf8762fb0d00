// 100 000 random frames (fixed seeds) into every decoder, the SDO server and the SDO client: no
// crash, no exception, every error reported as a value, every answer a well-formed frame. Run it
// under -DLEGBENCH_SANITIZE=address,undefined as well.

#include <gtest/gtest.h>

#include <map>
#include <random>

#include "canopen_test_support.h"
#include <legbench/drivers/canopen/emcy.h>
#include <legbench/drivers/canopen/heartbeat.h>
#include <legbench/drivers/canopen/nmt.h>
#include <legbench/drivers/canopen/sdo.h>
#include <legbench/drivers/canopen/sync.h>

namespace legbench::canopen {
namespace {

using namespace std::chrono_literals;
using testing::MemoryObjectDictionary;
using testing::pattern;

constexpr int kFrames = 100'000;
constexpr NodeId kNode = 5;

// Random frames, most of them aimed at the identifiers of node 5's services, with command bytes
// that are often plausible SDO command bytes.
class RandomFrames {
 public:
  explicit RandomFrames(unsigned seed) : random_(seed) {}

  CanFrame next() {
    static constexpr std::uint32_t kIds[] = {0x000, 0x080, 0x085, 0x100, 0x185, 0x205,
                                             0x285, 0x585, 0x605, 0x705, 0x7E5};
    const int roll = percent();
    std::uint32_t id = roll < 60 ? kIds[pick(std::size(kIds))] : static_cast<std::uint32_t>(pick(0x800));
    const int kind = percent();
    std::array<std::uint8_t, 64> data{};
    for (auto& byte : data) byte = static_cast<std::uint8_t>(pick(256));
    if (percent() < 50) data[0] = kCommandBytes[pick(std::size(kCommandBytes))];
    const std::size_t length = percent() < 50 ? 8 : pick(9);
    const std::span<const std::uint8_t> payload(data.data(), length);
    if (kind < 4)
      return CanFrame::data(id | static_cast<std::uint32_t>(pick(0x40000)) << 11, IdFormat::extended, payload);
    if (kind < 10) return CanFrame::remote(id, IdFormat::standard, pick(9));
    if (kind < 14)
      return CanFrame::fd(id, IdFormat::standard, std::span<const std::uint8_t>(data.data(), pick(2) ? 12 : length));
    if (kind < 16) return CanFrame::error(can::ErrorClass::bus_off);
    return CanFrame::data(id, IdFormat::standard, payload);
  }

  std::size_t pick(std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(random_); }
  int percent() { return static_cast<int>(pick(100)); }

 private:
  // Every command specifier, with and without toggle, e, s, c and n bits.
  static constexpr std::uint8_t kCommandBytes[] = {0x00, 0x01, 0x0F, 0x10, 0x11, 0x1D, 0x20, 0x21, 0x22, 0x23,
                                                   0x2F, 0x30, 0x40, 0x41, 0x42, 0x43, 0x4F, 0x60, 0x70, 0x80,
                                                   0xA0, 0xC0, 0xE0, 0x01, 0x02, 0x81, 0x82, 0x05, 0x7F, 0x85};
  std::mt19937 random_;
};

// Canonical codecs: whatever decodes re-encodes to the very same frame.
TEST(Robustness, EveryDecoderTakesRandomFrames) {
  RandomFrames frames(301'402);
  std::map<std::string, int> decoded;
  std::map<DecodeError, int> errors;
  const auto tally = [&](const std::string& name, const auto& result) {
    if (result) {
      ++decoded[name];
    } else {
      ++errors[result.error()];
    }
  };
  for (int i = 0; i < kFrames; ++i) {
    const CanFrame frame = frames.next();
    (void)classify(frame);

    const auto nmt = decode_nmt(frame);
    tally("nmt", nmt);
    if (nmt) {
      EXPECT_EQ(encode(*nmt), frame);
    }
    const auto heartbeat = decode_heartbeat(frame);
    tally("heartbeat", heartbeat);
    if (heartbeat) {
      EXPECT_EQ(encode_heartbeat(heartbeat->node, heartbeat->state), frame);
    }
    const auto guard_request = decode_guard_request(frame);
    tally("guard request", guard_request);
    const auto guard = decode_guard_response(frame);
    tally("guard response", guard);
    if (guard) {
      EXPECT_EQ(encode_guard_response(*guard), frame);
    }
    const auto sync = decode_sync(frame);
    tally("sync", sync);
    if (sync) {
      EXPECT_EQ(encode_sync(sync->counter), frame);
    }
    const auto emcy = decode_emcy(frame);
    tally("emcy", emcy);
    if (emcy) {
      EXPECT_EQ(encode_emcy(*emcy), frame);
      EXPECT_FALSE(describe(*emcy).empty());
    }

    // SDO: re-encoding clears reserved bits, so compare decode(encode(decode(frame))).
    const auto request = decode_sdo_request(kNode, frame);
    tally("sdo request", request);
    if (request) {
      EXPECT_EQ(decode_sdo_request(kNode, encode_sdo_request(kNode, *request)).value(), *request);
    }
    const auto response = decode_sdo_response(kNode, frame);
    tally("sdo response", response);
    if (response) {
      EXPECT_EQ(decode_sdo_response(kNode, encode_sdo_response(kNode, *response)).value(), *response);
    }

    for (const PdoMapping* mapping : {&testing::kCommandPdo, &testing::kStatePdo, &testing::kMotionPdo}) {
      const auto values = mapping->unpack(frame);
      if (values) {
        ++decoded["pdo"];
        EXPECT_EQ(mapping->pack(values->span()).value().span().size(), 8u) << "values unpacked are values packable";
      }
    }
  }
  for (const char* name :
       {"nmt", "heartbeat", "guard request", "guard response", "sync", "emcy", "sdo request", "sdo response", "pdo"}) {
    EXPECT_GT(decoded[name], 0) << name << " never decoded: the generator misses it";
  }
  for (const DecodeError error : {DecodeError::wrong_frame_kind, DecodeError::wrong_cob_id, DecodeError::wrong_length,
                                  DecodeError::unknown_command, DecodeError::invalid_value}) {
    EXPECT_GT(errors[error], 0) << to_string(error) << " never reported";
  }
}

TEST(Robustness, SdoServerAnswersRandomFramesWithWellFormedFrames) {
  MemoryObjectDictionary dictionary;
  dictionary.add({0x1000, 0}, {0x92, 0x01, 0x02, 0x00}, MemoryObjectDictionary::Access::read_only);
  dictionary.add({0x1008, 0}, pattern(40), MemoryObjectDictionary::Access::read_write, false);
  dictionary.add({0x6040, 0}, {0, 0});
  SdoServer server{kNode, dictionary, {.timeout = 50ms, .max_download_size = 1024}};
  RandomFrames frames(6050);
  std::map<AbortCode, int> aborts;
  int answered = 0;
  std::chrono::nanoseconds now{0};
  for (int i = 0; i < kFrames; ++i) {
    CanFrame frame = frames.next();
    if (frames.percent() < 30 && frame.kind() == can::FrameKind::data && !frame.is_extended()) {
      frame = CanFrame::data(0x605, IdFormat::standard, frame.payload());  // aimed at the server
    }
    const bool addressed = !frame.is_fd() && !frame.is_error() && !frame.is_extended() && frame.id() == 0x605;
    const std::optional<CanFrame> response = server.on_frame(frame, now);
    now += std::chrono::milliseconds(frames.pick(30));
    if (const std::optional<CanFrame> timeout = server.check_timeout(now)) {
      EXPECT_EQ(std::get<SdoAbort>(decode_sdo_response(kNode, *timeout).value()).code, AbortCode::protocol_timed_out);
    }
    if (!addressed) {
      EXPECT_FALSE(response.has_value()) << frame;
      continue;
    }
    const bool malformed = frame.is_remote() || frame.length() != 8;
    if (!response) {
      EXPECT_FALSE(malformed) << frame;
      EXPECT_EQ(frame.payload()[0] >> kSdoCommandShift, 4) << "only a client's abort goes unanswered: " << frame;
      continue;
    }
    ++answered;
    ASSERT_EQ(response->id(), 0x585u);
    ASSERT_EQ(response->length(), 8u);
    const auto decoded = decode_sdo_response(kNode, *response);
    ASSERT_TRUE(decoded.has_value()) << *response;
    if (const auto* abort = std::get_if<SdoAbort>(&*decoded)) ++aborts[abort->code];
    if (malformed) {
      ASSERT_TRUE(std::holds_alternative<SdoAbort>(*decoded)) << frame;
      EXPECT_EQ(std::get<SdoAbort>(*decoded).code, AbortCode::command_specifier_invalid);
    }
  }
  EXPECT_GT(answered, kFrames / 10);
  EXPECT_GT(aborts[AbortCode::command_specifier_invalid], 0);
  EXPECT_GT(aborts[AbortCode::object_does_not_exist], 0);
}

// The client talks to a real server, and random frames are mixed into the server's answers, so
// that they arrive in every state of every kind of transfer.
TEST(Robustness, SdoClientTakesRandomFramesInEveryState) {
  MemoryObjectDictionary dictionary;
  for (std::uint16_t index = 0x2000; index < 0x2004; ++index) {
    dictionary.add({index, 0}, pattern(index - 0x1FFEu + 7u * (index - 0x2000u)),
                   MemoryObjectDictionary::Access::read_write, false);
  }
  SdoServer server{kNode, dictionary};
  SdoClient client{kNode, {.timeout = 20ms, .max_upload_size = 512}};
  RandomFrames frames(5850);
  std::map<std::string, int> outcomes;
  std::optional<CanFrame> pending;  // the client's last request, not yet given to the server
  std::chrono::nanoseconds now{0};
  for (int i = 0; i < kFrames; ++i) {
    if (!client.busy()) {
      const ObjectAddress object{static_cast<std::uint16_t>(0x2000 + frames.pick(5)), 0};  // 2004h: missing
      const auto first = frames.pick(2) ? client.start_upload(object, now)
                                        : client.start_download(object, pattern(frames.pick(30)), now);
      ASSERT_TRUE(first.has_value());
      ASSERT_EQ(first->id(), 0x605u);
      pending = *first;
    }
    std::optional<CanFrame> frame;
    if (pending && frames.percent() < 70) {
      frame = server.on_frame(*pending, now);  // the real answer
      pending.reset();
    }
    if (!frame) {
      frame = frames.next();
      if (frames.percent() < 30 && frame->kind() == can::FrameKind::data && !frame->is_extended()) {
        frame = CanFrame::data(0x585, IdFormat::standard, frame->payload());
      }
    }
    const SdoClientEvent event = client.on_frame(*frame, now);
    now += std::chrono::milliseconds(frames.pick(8));
    if (const auto* send = std::get_if<SdoSend>(&event)) {
      ++outcomes["send"];
      ASSERT_EQ(send->frame.id(), 0x605u);
      ASSERT_TRUE(decode_sdo_request(kNode, send->frame).has_value());
      pending = send->frame;
    } else if (const auto* done = std::get_if<SdoCompleted>(&event)) {
      ++outcomes["completed"];
      EXPECT_LE(done->data.size(), 512u);
    } else if (const auto* abort = std::get_if<SdoAborted>(&event)) {
      ++outcomes[abort->origin == AbortOrigin::client ? "client abort" : "server abort"];
      EXPECT_EQ(abort->frame.has_value(), abort->origin == AbortOrigin::client);
      if (abort->frame) {
        EXPECT_EQ(std::get<SdoAbort>(decode_sdo_request(kNode, *abort->frame).value()).code, abort->code);
        EXPECT_FALSE(server.on_frame(*abort->frame, now).has_value());
      }
      EXPECT_FALSE(client.busy());
      pending.reset();
    } else {
      ++outcomes["ignored"];
      EXPECT_TRUE(frame->id() != 0x585 || frame->is_fd() || frame->is_error() || frame->is_extended()) << *frame;
    }
    if (const auto timeout = client.check_timeout(now)) {
      ++outcomes["timeout"];
      EXPECT_EQ(timeout->code, AbortCode::protocol_timed_out);
      (void)server.on_frame(*timeout->frame, now);
      pending.reset();
    }
  }
  for (const char* outcome : {"send", "completed", "client abort", "server abort", "ignored", "timeout"}) {
    EXPECT_GT(outcomes[outcome], 0) << outcome;
    RecordProperty(outcome, outcomes[outcome]);
  }
}

// Client and server talking through a bus that flips bits: every transfer ends, one way or the
// other, and both ends are idle afterwards.
TEST(Robustness, TransfersOverANoisyBusAlwaysEnd) {
  MemoryObjectDictionary dictionary;
  dictionary.add({0x2100, 0}, pattern(100), MemoryObjectDictionary::Access::read_write, false);
  std::mt19937 random(1234);
  const auto noise = [&random](std::size_t, CanFrame& frame) {
    if (std::uniform_int_distribution<int>(0, 19)(random) == 0 && frame.length() > 0) {
      const std::size_t bit = std::uniform_int_distribution<std::size_t>(0, frame.length() * 8 - 1)(random);
      frame.mutable_payload()[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    }
  };
  int completed = 0;
  int aborted = 0;
  for (int i = 0; i < 2000; ++i) {
    SdoClient client{kNode};
    SdoServer server{kNode, dictionary};
    const bool upload = i % 2 == 0;
    const auto first =
        upload ? client.start_upload({0x2100, 0}, 0ms) : client.start_download({0x2100, 0}, pattern(1 + i % 100), 0ms);
    const auto exchange = testing::run_transfer(client, server, first.value(), noise, noise);
    if (std::holds_alternative<SdoCompleted>(exchange.outcome)) ++completed;
    if (std::holds_alternative<SdoAborted>(exchange.outcome)) ++aborted;
    if (client.busy()) {
      // A reply lost to noise (e.g. the server took a corrupted frame as the client's abort):
      // the client's timeout ends it.
      EXPECT_TRUE(client.check_timeout(1h).has_value());
    }
    EXPECT_FALSE(client.busy());
    EXPECT_TRUE(!server.busy() || server.check_timeout(1h).has_value());
  }
  EXPECT_GT(completed, 0);
  EXPECT_GT(aborted, 0);
  RecordProperty("completed", completed);
  RecordProperty("aborted", aborted);
}

TEST(Robustness, HeartbeatConsumerTakesRandomFrames) {
  HeartbeatConsumer consumer{kNode, 100ms};
  RandomFrames frames(1016);
  std::chrono::nanoseconds now{0};
  int events = 0;
  for (int i = 0; i < kFrames; ++i) {
    if (consumer.feed(frames.next(), now)) ++events;
    if (consumer.check(now)) ++events;
    now += std::chrono::milliseconds(frames.pick(5));
  }
  EXPECT_GT(events, 0);
}

}  // namespace
}  // namespace legbench::canopen
