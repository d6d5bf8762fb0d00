// The fault-confinement state followed from error frames, as the kernel's drivers report them.

#include <legbench/drivers/can/error_state.h>

#include <gtest/gtest.h>

namespace legbench::can {
namespace {

CanFrame controller(std::uint8_t status) {
  return CanFrame::error(ErrorClass::controller, ErrorDetails{.controller_status = status});
}

TEST(ErrorState, FollowsControllerReports) {
  ErrorState state = ErrorState::error_active;
  state = next_error_state(state, controller(CAN_ERR_CRTL_TX_WARNING));
  EXPECT_EQ(state, ErrorState::error_warning);
  state = next_error_state(state, controller(CAN_ERR_CRTL_RX_PASSIVE));
  EXPECT_EQ(state, ErrorState::error_passive);
  state = next_error_state(state, controller(CAN_ERR_CRTL_ACTIVE));
  EXPECT_EQ(state, ErrorState::error_active);
}

TEST(ErrorState, BusOffLastsUntilRestart) {
  ErrorState state = next_error_state(ErrorState::error_passive, CanFrame::error(ErrorClass::bus_off));
  EXPECT_EQ(state, ErrorState::bus_off);
  state = next_error_state(state, controller(CAN_ERR_CRTL_ACTIVE));
  EXPECT_EQ(state, ErrorState::bus_off);
  state = next_error_state(state, CanFrame::error(ErrorClass::restarted));
  EXPECT_EQ(state, ErrorState::error_active);
}

TEST(ErrorState, ErrorCountersGiveTheStateByThreshold) {
  const auto counters = [](std::uint8_t tx, std::uint8_t rx) {
    return CanFrame::error(ErrorClass::error_counters, ErrorDetails{.tx_error_count = tx, .rx_error_count = rx});
  };
  EXPECT_EQ(next_error_state(ErrorState::error_active, counters(95, 0)), ErrorState::error_active);
  EXPECT_EQ(next_error_state(ErrorState::error_active, counters(96, 0)), ErrorState::error_warning);
  EXPECT_EQ(next_error_state(ErrorState::error_active, counters(0, 128)), ErrorState::error_passive);
  EXPECT_EQ(next_error_state(ErrorState::error_passive, counters(3, 4)), ErrorState::error_active);
}

TEST(ErrorState, OtherFramesLeaveItAlone) {
  EXPECT_EQ(next_error_state(ErrorState::error_passive, CanFrame::data(0x1, IdFormat::standard, {})),
            ErrorState::error_passive);
  EXPECT_EQ(next_error_state(ErrorState::error_warning,
                             CanFrame::error(ErrorClass::protocol, ErrorDetails{.protocol_type = CAN_ERR_PROT_BIT})),
            ErrorState::error_warning);
  EXPECT_EQ(to_string(ErrorState::bus_off), "bus-off");
}

}  // namespace
}  // namespace legbench::can
