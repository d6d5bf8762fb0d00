// SYNC with and without counter, and the SYNC producer's schedule and counter overflow (1019h).

#include <legbench/drivers/canopen/sync.h>

#include <gtest/gtest.h>

#include "canopen_test_support.h"

namespace legbench::canopen {
namespace {

using namespace std::chrono_literals;
using testing::frame;

TEST(Sync, GoldenFrames) {
  EXPECT_EQ(encode_sync(), frame(0x080, {}));
  EXPECT_EQ(encode_sync(1), frame(0x080, {0x01}));
  EXPECT_EQ(encode_sync(240), frame(0x080, {0xF0}));
  EXPECT_EQ(encode_sync(std::nullopt, 0x081), frame(0x081, {}));
}

TEST(Sync, RoundTripsEveryCounter) {
  EXPECT_EQ(decode_sync(encode_sync()).value(), Sync{});
  for (unsigned counter = 1; counter <= 240; ++counter) {
    const auto value = static_cast<std::uint8_t>(counter);
    EXPECT_EQ(decode_sync(encode_sync(value)).value(), Sync{value});
  }
}

TEST(Sync, CountersOutsideOneTo240AreRefused) {
  EXPECT_THROW((void)encode_sync(0), std::invalid_argument);
  EXPECT_THROW((void)encode_sync(241), std::invalid_argument);
  EXPECT_THROW((void)encode_sync(std::nullopt, 0x800), std::invalid_argument);
  EXPECT_EQ(decode_sync(frame(0x080, {0x00})).error(), DecodeError::invalid_value);
  EXPECT_EQ(decode_sync(frame(0x080, {0xF1})).error(), DecodeError::invalid_value);
}

TEST(Sync, MalformedFramesAreReported) {
  EXPECT_EQ(decode_sync(frame(0x080, {0x01, 0x02})).error(), DecodeError::wrong_length);
  EXPECT_EQ(decode_sync(frame(0x081, {})).error(), DecodeError::wrong_cob_id);
  EXPECT_EQ(decode_sync(frame(0x081, {}), 0x081).value(), Sync{});
  EXPECT_EQ(decode_sync(CanFrame::remote(0x080, IdFormat::standard, 0)).error(), DecodeError::wrong_frame_kind);
  EXPECT_EQ(decode_sync(CanFrame::data(0x080, IdFormat::extended, {})).error(), DecodeError::wrong_frame_kind);
}

TEST(SyncProducer, CounterRunsFromOneToTheOverflowValue) {
  SyncProducer producer(2ms, 3);
  std::vector<std::uint8_t> counters;
  for (int i = 0; i < 7; ++i) counters.push_back(decode_sync(producer.next()).value().counter.value());
  EXPECT_EQ(counters, (std::vector<std::uint8_t>{1, 2, 3, 1, 2, 3, 1}));
  producer.reset_counter();
  EXPECT_EQ(producer.next(), frame(0x080, {0x01}));
}

TEST(SyncProducer, OverflowOf240WrapsAfter240) {
  SyncProducer producer(1ms, 240);
  for (unsigned i = 1; i <= 240; ++i) EXPECT_EQ(producer.next(), frame(0x080, {static_cast<std::uint8_t>(i)}));
  EXPECT_EQ(producer.next(), frame(0x080, {0x01}));
}

TEST(SyncProducer, WithoutCounterSendsEmptySyncs) {
  SyncProducer producer(2ms);
  EXPECT_EQ(producer.next(), frame(0x080, {}));
  EXPECT_EQ(producer.next(), frame(0x080, {}));
  EXPECT_EQ(producer.sent(), 2u);
}

TEST(SyncProducer, DueEveryPeriodOnVirtualTime) {
  SyncProducer producer(2ms, 240);
  int sent = 0;
  for (auto now = 0us; now < 20ms; now += 500us) {
    if (producer.due(now)) ++sent;
  }
  EXPECT_EQ(sent, 10);  // 0, 2, ..., 18 ms
  EXPECT_EQ(producer.missed(), 0u);
  EXPECT_EQ(producer.next_due(), 20ms);
}

TEST(SyncProducer, ALateCallCountsTheMissedSyncsAndSendsOne) {
  SyncProducer producer(2ms);
  ASSERT_TRUE(producer.due(0ms));
  ASSERT_TRUE(producer.due(9ms));  // due at 2, 4, 6, 8: one sent now, three missed
  EXPECT_EQ(producer.missed(), 3u);
  EXPECT_EQ(producer.next_due(), 11ms);
  EXPECT_FALSE(producer.due(10ms));
}

TEST(SyncProducer, InvalidConfigurationIsRefusedWithTheValue) {
  EXPECT_THROW(SyncProducer(0ms), std::invalid_argument);
  EXPECT_THROW(SyncProducer(2ms, 1), std::invalid_argument);
  EXPECT_THROW(SyncProducer(2ms, 241), std::invalid_argument);
  try {
    SyncProducer producer(2ms, 1);
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "SyncProducer: the counter overflow value (1019h) must be 0 or 2..240, got 1");
  }
}

}  // namespace
}  // namespace legbench::canopen
