// NMT module control, NMT states and NMT error control (heartbeat, boot-up, node guarding):
// golden frames, round trips, and every way a frame can fail to be one.

#include <legbench/drivers/canopen/nmt.h>

#include <gtest/gtest.h>

#include <array>

#include "canopen_test_support.h"

namespace legbench::canopen {
namespace {

using testing::bytes_of;
using testing::frame;
using Bytes = std::vector<std::uint8_t>;

constexpr std::array kCommands{NmtCommand::start_remote_node, NmtCommand::stop_remote_node,
                               NmtCommand::enter_pre_operational, NmtCommand::reset_node,
                               NmtCommand::reset_communication};
constexpr std::array kStates{NmtState::boot_up, NmtState::stopped, NmtState::operational, NmtState::pre_operational};

TEST(Nmt, GoldenCommandFrames) {
  EXPECT_EQ(encode_nmt(NmtCommand::start_remote_node, 5), frame(0x000, {0x01, 0x05}));
  EXPECT_EQ(encode_nmt(NmtCommand::stop_remote_node, 5), frame(0x000, {0x02, 0x05}));
  EXPECT_EQ(encode_nmt(NmtCommand::enter_pre_operational, 127), frame(0x000, {0x80, 0x7F}));
  EXPECT_EQ(encode_nmt(NmtCommand::reset_node, 1), frame(0x000, {0x81, 0x01}));
  EXPECT_EQ(encode_nmt(NmtCommand::reset_communication, 3), frame(0x000, {0x82, 0x03}));
  EXPECT_EQ(encode_nmt_all(NmtCommand::start_remote_node), frame(0x000, {0x01, 0x00}));
  EXPECT_EQ(encode(NmtRequest{NmtCommand::reset_node, std::nullopt}), frame(0x000, {0x81, 0x00}));
}

TEST(Nmt, EveryCommandToEveryNodeRoundTrips) {
  for (const NmtCommand command : kCommands) {
    EXPECT_TRUE(is_known(command));
    const NmtRequest all{command, std::nullopt};
    EXPECT_EQ(decode_nmt(encode(all)).value(), all);
    for (unsigned n = 1; n <= 127; ++n) {
      const NmtRequest one{command, NodeId::from(n)};
      EXPECT_EQ(decode_nmt(encode(one)).value(), one);
    }
  }
}

TEST(Nmt, AllNodesAddressesEveryone) {
  const NmtRequest all{NmtCommand::start_remote_node, std::nullopt};
  const NmtRequest three{NmtCommand::start_remote_node, NodeId{3}};
  EXPECT_TRUE(all.addresses(1));
  EXPECT_TRUE(all.addresses(127));
  EXPECT_TRUE(three.addresses(3));
  EXPECT_FALSE(three.addresses(4));
}

TEST(Nmt, MalformedCommandsAreReported) {
  EXPECT_EQ(decode_nmt(frame(0x000, {0x01})).error(), DecodeError::wrong_length);
  EXPECT_EQ(decode_nmt(frame(0x000, {0x01, 0x05, 0x00})).error(), DecodeError::wrong_length);
  EXPECT_EQ(decode_nmt(frame(0x000, {0x03, 0x05})).error(), DecodeError::unknown_command);
  EXPECT_EQ(decode_nmt(frame(0x000, {0x00, 0x05})).error(), DecodeError::unknown_command);
  EXPECT_EQ(decode_nmt(frame(0x000, {0x01, 0x80})).error(), DecodeError::invalid_value);  // node 128
  EXPECT_EQ(decode_nmt(frame(0x001, {0x01, 0x05})).error(), DecodeError::wrong_cob_id);
  EXPECT_EQ(decode_nmt(CanFrame::remote(0x000, IdFormat::standard, 2)).error(), DecodeError::wrong_frame_kind);
  EXPECT_EQ(decode_nmt(CanFrame::data(0x000, IdFormat::extended, {0x01, 0x05})).error(), DecodeError::wrong_frame_kind);
  EXPECT_EQ(decode_nmt(CanFrame::fd(0x000, IdFormat::standard, {0x01, 0x05})).error(), DecodeError::wrong_frame_kind);
}

TEST(NmtState, StateBytesAreThoseOfCia301) {
  EXPECT_EQ(static_cast<int>(NmtState::boot_up), 0x00);
  EXPECT_EQ(static_cast<int>(NmtState::stopped), 0x04);
  EXPECT_EQ(static_cast<int>(NmtState::operational), 0x05);
  EXPECT_EQ(static_cast<int>(NmtState::pre_operational), 0x7F);
  EXPECT_FALSE(is_known(static_cast<NmtState>(0x01)));
  EXPECT_EQ(to_string(NmtState::pre_operational), "pre-operational");
}

TEST(NmtState, TransitionsOfTheStateMachine) {
  for (const NmtState state : kStates) {
    EXPECT_EQ(apply(NmtCommand::start_remote_node, state), NmtState::operational);
    EXPECT_EQ(apply(NmtCommand::stop_remote_node, state), NmtState::stopped);
    EXPECT_EQ(apply(NmtCommand::enter_pre_operational, state), NmtState::pre_operational);
    EXPECT_EQ(apply(NmtCommand::reset_node, state), NmtState::boot_up);
    EXPECT_EQ(apply(NmtCommand::reset_communication, state), NmtState::boot_up);
  }
  EXPECT_EQ(after_boot_up(), NmtState::pre_operational);
}

TEST(Heartbeat, GoldenFrames) {
  EXPECT_EQ(encode_heartbeat(3, NmtState::operational), frame(0x703, {0x05}));
  EXPECT_EQ(encode_heartbeat(3, NmtState::pre_operational), frame(0x703, {0x7F}));
  EXPECT_EQ(encode_heartbeat(127, NmtState::stopped), frame(0x77F, {0x04}));
  EXPECT_EQ(encode_boot_up(1), frame(0x701, {0x00}));
}

TEST(Heartbeat, EveryStateOfEveryNodeRoundTrips) {
  for (unsigned n = 1; n <= 127; ++n) {
    for (const NmtState state : kStates) {
      const Heartbeat heartbeat{*NodeId::from(n), state};
      const auto decoded = decode_heartbeat(encode_heartbeat(heartbeat.node, state));
      ASSERT_TRUE(decoded.has_value());
      EXPECT_EQ(*decoded, heartbeat);
      EXPECT_EQ(decoded->is_boot_up(), state == NmtState::boot_up);
    }
  }
}

TEST(Heartbeat, MalformedHeartbeatsAreReported) {
  EXPECT_EQ(decode_heartbeat(frame(0x703, {})).error(), DecodeError::wrong_length);
  EXPECT_EQ(decode_heartbeat(frame(0x703, {0x05, 0x00})).error(), DecodeError::wrong_length);
  EXPECT_EQ(decode_heartbeat(frame(0x703, {0x85})).error(), DecodeError::invalid_value);  // guarding toggle
  EXPECT_EQ(decode_heartbeat(frame(0x703, {0x06})).error(), DecodeError::invalid_value);
  EXPECT_EQ(decode_heartbeat(frame(0x700, {0x05})).error(), DecodeError::wrong_cob_id);  // node 0
  EXPECT_EQ(decode_heartbeat(frame(0x603, {0x05})).error(), DecodeError::wrong_cob_id);
  EXPECT_EQ(decode_heartbeat(CanFrame::remote(0x703, IdFormat::standard, 1)).error(), DecodeError::wrong_frame_kind);
  EXPECT_EQ(decode_heartbeat(CanFrame::data(0x703, IdFormat::extended, {0x05})).error(), DecodeError::wrong_frame_kind);
}

TEST(NodeGuarding, GoldenFrames) {
  const CanFrame request = encode_guard_request(5);
  EXPECT_EQ(request, CanFrame::remote(0x705, IdFormat::standard, 1));
  EXPECT_EQ(encode_guard_response({5, NmtState::operational, false}), frame(0x705, {0x05}));
  EXPECT_EQ(encode_guard_response({5, NmtState::operational, true}), frame(0x705, {0x85}));
  EXPECT_EQ(encode_guard_response({5, NmtState::pre_operational, true}), frame(0x705, {0xFF}));
}

TEST(NodeGuarding, RoundTripsAndErrors) {
  EXPECT_EQ(decode_guard_request(encode_guard_request(9)).value(), NodeId{9});
  EXPECT_EQ(decode_guard_request(CanFrame::remote(0x709, IdFormat::standard, 0)).value(), NodeId{9});
  EXPECT_EQ(decode_guard_request(frame(0x709, {0x05})).error(), DecodeError::wrong_frame_kind);
  EXPECT_EQ(decode_guard_request(CanFrame::remote(0x709, IdFormat::standard, 2)).error(), DecodeError::wrong_length);
  for (const NmtState state : {NmtState::stopped, NmtState::operational, NmtState::pre_operational}) {
    for (const bool toggle : {false, true}) {
      const GuardResponse response{9, state, toggle};
      EXPECT_EQ(decode_guard_response(encode_guard_response(response)).value(), response);
    }
  }
  EXPECT_EQ(decode_guard_response(frame(0x709, {0x80})).error(), DecodeError::invalid_value);  // boot-up
  EXPECT_EQ(decode_guard_response(frame(0x709, {0x05, 0})).error(), DecodeError::wrong_length);
  EXPECT_EQ(decode_guard_response(CanFrame::remote(0x709, IdFormat::standard, 1)).error(),
            DecodeError::wrong_frame_kind);
}

}  // namespace
}  // namespace legbench::canopen
