// Error frames as the kernel's CAN drivers send them (linux/can/error.h layout), decoded
// into bus-off, error passive / warning, restarts, overflows and error counters.

#include <gtest/gtest.h>

#include "socketcan/error_frame.hpp"

namespace concerto::socketcan {
namespace {

CanFrame error_frame(std::uint32_t classes) {
  CanFrame f;
  f.id = kErrorFlag | classes;
  f.len = kErrorFrameLength;
  return f;
}

TEST(CanErrorFrame, BusOffIsDecodedAndDominates) {
  ErrorFrame e;
  ASSERT_EQ(decode_error_frame(error_frame(kErrBusOff), e), ErrorFrameStatus::kOk);
  EXPECT_TRUE(e.bus_off);
  EXPECT_FALSE(e.error_passive);
  EXPECT_EQ(e.classes, kErrBusOff);
  EXPECT_EQ(e.next_state(BusState::kErrorActive), BusState::kBusOff);
  EXPECT_EQ(e.next_state(BusState::kErrorPassive), BusState::kBusOff);
}

TEST(CanErrorFrame, ControllerPassiveAndWarningFromDataByte1) {
  CanFrame f = error_frame(kErrController);
  f.data[1] = kCtrlTxPassive;
  ErrorFrame e;
  ASSERT_EQ(decode_error_frame(f, e), ErrorFrameStatus::kOk);
  EXPECT_TRUE(e.error_passive);
  EXPECT_FALSE(e.error_warning);
  EXPECT_EQ(e.next_state(BusState::kErrorActive), BusState::kErrorPassive);

  f.data[1] = kCtrlRxWarning;
  ASSERT_EQ(decode_error_frame(f, e), ErrorFrameStatus::kOk);
  EXPECT_TRUE(e.error_warning);
  EXPECT_FALSE(e.error_passive);
  EXPECT_EQ(e.next_state(BusState::kErrorActive), BusState::kErrorWarning);
  // A warning does not improve a passive controller: only "back to active" or a restart does.
  EXPECT_EQ(e.next_state(BusState::kErrorPassive), BusState::kErrorPassive);

  f.data[1] = kCtrlRxOverflow | kCtrlTxOverflow;
  ASSERT_EQ(decode_error_frame(f, e), ErrorFrameStatus::kOk);
  EXPECT_TRUE(e.rx_overflow);
  EXPECT_TRUE(e.tx_overflow);

  f.data[1] = kCtrlActive;
  ASSERT_EQ(decode_error_frame(f, e), ErrorFrameStatus::kOk);
  EXPECT_TRUE(e.back_to_active);
  EXPECT_EQ(e.next_state(BusState::kErrorPassive), BusState::kErrorActive);
}

TEST(CanErrorFrame, RestartLeavesBusOff) {
  ErrorFrame e;
  ASSERT_EQ(decode_error_frame(error_frame(kErrRestarted), e), ErrorFrameStatus::kOk);
  EXPECT_TRUE(e.restarted);
  EXPECT_EQ(e.next_state(BusState::kBusOff), BusState::kErrorActive);
}

TEST(CanErrorFrame, ProtocolDetailsAndCountersAreCopied) {
  CanFrame f = error_frame(kErrProtocol | kErrCounters | kErrNoAck | kErrTxTimeout);
  f.data[2] = 0x04;  // stuff error
  f.data[3] = 0x0A;  // in the data section
  f.data[6] = 130;   // tx error counter: passive level
  f.data[7] = 12;
  ErrorFrame e;
  ASSERT_EQ(decode_error_frame(f, e), ErrorFrameStatus::kOk);
  EXPECT_TRUE(e.protocol_violation);
  EXPECT_EQ(e.protocol_type, 0x04);
  EXPECT_EQ(e.protocol_location, 0x0A);
  EXPECT_TRUE(e.has_counters);
  EXPECT_EQ(e.tx_error_count, 130);
  EXPECT_EQ(e.rx_error_count, 12);
  EXPECT_TRUE(e.no_ack);
  EXPECT_TRUE(e.tx_timeout);
  EXPECT_FALSE(e.bus_off);
}

TEST(CanErrorFrame, RejectsWhatIsNotAWellFormedErrorFrame) {
  ErrorFrame e;
  e.tx_error_count = 77;  // untouched on failure
  CanFrame data;
  data.id = 0x181;
  data.len = 8;
  EXPECT_EQ(decode_error_frame(data, e), ErrorFrameStatus::kNotAnErrorFrame);
  CanFrame short_frame = error_frame(kErrBusOff);
  short_frame.len = 4;
  EXPECT_EQ(decode_error_frame(short_frame, e), ErrorFrameStatus::kBadLength);
  EXPECT_EQ(decode_error_frame(error_frame(0x400), e), ErrorFrameStatus::kUnknownClass);
  EXPECT_EQ(e.tx_error_count, 77);
  EXPECT_FALSE(e.bus_off);
}

TEST(CanErrorFrame, StatesHaveNames) {
  EXPECT_STREQ(to_string(BusState::kBusOff), "bus-off");
  EXPECT_STREQ(to_string(BusState::kErrorPassive), "error passive");
}

}  // namespace
}  // namespace concerto::socketcan
