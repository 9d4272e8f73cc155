// CiA 301 building blocks on constructed frames: COB-IDs, NMT / heartbeat / EMCY frames, the
// SDO client (expedited write and read, abort codes, timeout, mismatched answers), the
// heartbeat consumer (boot timeout, loss), PDO encoding, and the configuration check,
// including the bus load of seven drives at 1 kHz on one 1 Mbit/s bus.

#include <array>
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "socketcan/cob_id.hpp"
#include "socketcan/emergency.hpp"
#include "socketcan/heartbeat_consumer.hpp"
#include "socketcan/master_config.hpp"
#include "socketcan/nmt.hpp"
#include "socketcan/pdo_mapping.hpp"
#include "socketcan/sdo_abort.hpp"
#include "socketcan/sdo_client.hpp"

namespace concerto::socketcan {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(CanCobId, PredefinedConnectionSet) {
  EXPECT_EQ(tpdo_id(1, 5), 0x185u);
  EXPECT_EQ(tpdo_id(4, 5), 0x485u);
  EXPECT_EQ(rpdo_id(1, 5), 0x205u);
  EXPECT_EQ(rpdo_id(4, 127), 0x57Fu);
  EXPECT_EQ(cob_id(FunctionCode::kSdoRequest, 3), 0x603u);
  EXPECT_EQ(cob_id(FunctionCode::kSdoResponse, 3), 0x583u);
  EXPECT_EQ(cob_id(FunctionCode::kHeartbeat, 3), 0x703u);
  EXPECT_EQ(cob_id(FunctionCode::kEmergency, 3), 0x083u);
  EXPECT_EQ(node_of(0x5FE), 0x7Eu);
  EXPECT_EQ(function_of(0x5FE), 0x580u);
  EXPECT_FALSE(is_node_id(0));
  EXPECT_TRUE(is_node_id(127));
  EXPECT_FALSE(is_node_id(128));
}

TEST(CanNmt, CommandHeartbeatAndSyncFrames) {
  const CanFrame start = nmt_frame(NmtCommand::kStart, 7);
  EXPECT_EQ(start.id, 0u);
  ASSERT_EQ(start.len, 2);
  EXPECT_EQ(start.data[0], 0x01);
  EXPECT_EQ(start.data[1], 7);
  EXPECT_EQ(nmt_frame(NmtCommand::kStop, 0).data[0], 0x02);
  EXPECT_EQ(nmt_frame(NmtCommand::kEnterPreOperational, 0).data[0], 0x80);
  EXPECT_EQ(nmt_frame(NmtCommand::kResetNode, 0).data[0], 0x81);
  EXPECT_EQ(nmt_frame(NmtCommand::kResetCommunication, 0).data[0], 0x82);
  const CanFrame hb = heartbeat_frame(9, NmtState::kPreOperational);
  EXPECT_EQ(hb.id, 0x709u);
  ASSERT_EQ(hb.len, 1);
  EXPECT_EQ(hb.data[0], 0x7F);
  EXPECT_EQ(sync_frame().id, 0x080u);
  EXPECT_EQ(sync_frame().len, 0);
  EXPECT_TRUE(is_nmt_state(0x05));
  EXPECT_FALSE(is_nmt_state(0x06));
}

TEST(CanEmergency, DecodesCodeRegisterAndRejectsShortFrames) {
  CanFrame f = emergency_frame(4, 0x2310, 0x03);  // continuous over-current
  f.data[3] = 0xAB;
  Emergency e;
  ASSERT_TRUE(decode_emergency(f, e));
  EXPECT_EQ(f.id, 0x084u);
  EXPECT_EQ(e.error_code, 0x2310);
  EXPECT_EQ(e.error_register, 0x03);
  EXPECT_EQ(e.manufacturer[0], 0xAB);
  f.len = 7;
  EXPECT_FALSE(decode_emergency(f, e));
}

// The server side of a transfer, written byte by byte from CiA 301.
CanFrame server(std::uint8_t command, std::uint16_t index, std::uint8_t sub, std::uint32_t data) {
  CanFrame f;
  f.id = 0x583;
  f.len = 8;
  f.data = {command, static_cast<std::uint8_t>(index & 0xFF), static_cast<std::uint8_t>(index >> 8), sub,
            static_cast<std::uint8_t>(data), static_cast<std::uint8_t>(data >> 8), static_cast<std::uint8_t>(data >> 16),
            static_cast<std::uint8_t>(data >> 24)};
  return f;
}

TEST(CanSdoClient, ExpeditedDownloadBytesAndConfirmation) {
  SdoClient c;
  c.set_node(3);
  ASSERT_TRUE(c.download(0x1017, 0, 0x1234, 2, 0, 10 * kMs));
  EXPECT_FALSE(c.download(0x1017, 0, 1, 2, 0, 10 * kMs));  // one at a time
  CanFrame req;
  ASSERT_TRUE(c.take_outgoing(req));
  EXPECT_FALSE(c.take_outgoing(req));
  EXPECT_EQ(req.id, 0x603u);
  ASSERT_EQ(req.len, 8);
  const std::array<std::uint8_t, 8> expected = {0x2B, 0x17, 0x10, 0x00, 0x34, 0x12, 0x00, 0x00};
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(req.data[i], expected[i]) << i;
  EXPECT_EQ(c.status(), SdoStatus::kBusy);
  c.on_response(server(0x60, 0x1017, 0, 0));
  EXPECT_EQ(c.status(), SdoStatus::kDone);
  c.acknowledge();
  EXPECT_EQ(c.status(), SdoStatus::kIdle);
  // The command byte for each size: 0x23 / 0x27 / 0x2B / 0x2F.
  const std::array<std::uint8_t, 4> commands = {0x2F, 0x2B, 0x27, 0x23};
  for (unsigned bytes = 1; bytes <= 4; ++bytes) {
    ASSERT_TRUE(c.download(0x2000, 1, 0xFFFFFFFF, bytes, 0, kMs));
    ASSERT_TRUE(c.take_outgoing(req));
    EXPECT_EQ(req.data[0], commands[bytes - 1]);
    EXPECT_EQ(req.data[4 + bytes - 1], 0xFF);
    if (bytes < 4) {
      EXPECT_EQ(req.data[4 + bytes], 0x00);  // unused bytes are zero
    }
    c.on_response(server(0x60, 0x2000, 1, 0));
    c.acknowledge();
  }
  EXPECT_FALSE(c.download(0x2000, 1, 0, 5, 0, kMs));
  EXPECT_FALSE(c.download(0x2000, 1, 0, 0, 0, kMs));
}

TEST(CanSdoClient, ExpeditedUploadOfEachSize) {
  SdoClient c;
  c.set_node(3);
  struct Case {
    std::uint8_t command;
    unsigned bytes;
    std::uint32_t wire;
    std::uint32_t value;
  };
  const std::array<Case, 5> cases = {{{0x43, 4, 0x00020192, 0x00020192},
                                      {0x47, 3, 0xAA123456, 0x123456},
                                      {0x4B, 2, 0xAAAA0192, 0x0192},
                                      {0x4F, 1, 0xAAAAAA08, 0x08},
                                      {0x42, 4, 0x11223344, 0x11223344}}};  // size not indicated: 4
  for (const Case& k : cases) {
    ASSERT_TRUE(c.upload(0x1000, 0, 0, kMs));
    CanFrame req;
    ASSERT_TRUE(c.take_outgoing(req));
    EXPECT_EQ(req.data[0], 0x40);
    EXPECT_EQ(req.data[1], 0x00);
    EXPECT_EQ(req.data[2], 0x10);
    c.on_response(server(k.command, 0x1000, 0, k.wire));
    ASSERT_EQ(c.status(), SdoStatus::kDone) << int(k.command);
    EXPECT_EQ(c.value(), k.value);
    EXPECT_EQ(c.value_bytes(), k.bytes);
    c.acknowledge();
  }
}

TEST(CanSdoClient, AbortCodesAreKeptAndDescribed) {
  SdoClient c;
  c.set_node(3);
  const std::array<std::uint32_t, 4> codes = {kAbortNoObject, kAbortNoSubIndex, kAbortReadOnly, kAbortTimeout};
  for (std::uint32_t code : codes) {
    ASSERT_TRUE(c.download(0x6041, 0, 0, 2, 0, kMs));
    c.on_response(server(0x80, 0x6041, 0, code));
    ASSERT_EQ(c.status(), SdoStatus::kAborted);
    EXPECT_EQ(c.abort_code(), code);
    CanFrame f;
    EXPECT_FALSE(c.take_outgoing(f) && f.data[0] == 0x80);  // only the request was queued, no abort back
    c.acknowledge();
  }
  EXPECT_STREQ(describe_sdo_abort(kAbortNoObject), "object does not exist in the object dictionary");
  EXPECT_STREQ(describe_sdo_abort(kAbortNoSubIndex), "sub-index does not exist");
  EXPECT_STREQ(describe_sdo_abort(kAbortReadOnly), "attempt to write a read-only object");
  EXPECT_STREQ(describe_sdo_abort(kAbortTimeout), "SDO protocol timed out");
  EXPECT_STREQ(describe_sdo_abort(0x12345678), "unknown abort code");
}

TEST(CanSdoClient, TimeoutSendsAnAbortToTheServer) {
  SdoClient c;
  c.set_node(3);
  ASSERT_TRUE(c.upload(0x6064, 0, 100 * kMs, 20 * kMs));
  CanFrame f;
  ASSERT_TRUE(c.take_outgoing(f));
  c.poll(119 * kMs);
  EXPECT_EQ(c.status(), SdoStatus::kBusy);
  c.poll(120 * kMs);
  ASSERT_EQ(c.status(), SdoStatus::kTimeout);
  EXPECT_EQ(c.abort_code(), kAbortTimeout);
  ASSERT_TRUE(c.take_outgoing(f));
  EXPECT_EQ(f.id, 0x603u);
  EXPECT_EQ(f.data[0], 0x80);
  EXPECT_EQ(f.data[1], 0x64);
  EXPECT_EQ(f.data[2], 0x60);
  EXPECT_EQ(f.data[4] | (f.data[5] << 8) | (f.data[6] << 16) | (f.data[7] << 24), 0x05040000);
  // A late answer after the timeout is not taken for a new transfer.
  c.on_response(server(0x43, 0x6064, 0, 5));
  EXPECT_EQ(c.status(), SdoStatus::kTimeout);
  EXPECT_EQ(c.unexpected_responses(), 1u);
}

TEST(CanSdoClient, AnswersThatDoNotFitAreRejected) {
  SdoClient c;
  c.set_node(3);
  ASSERT_TRUE(c.upload(0x6064, 0, 0, kMs));
  c.on_response(server(0x43, 0x6063, 0, 5));  // another object
  EXPECT_EQ(c.status(), SdoStatus::kBadResponse);
  c.acknowledge();
  ASSERT_TRUE(c.upload(0x6064, 0, 0, kMs));
  c.on_response(server(0x41, 0x6064, 0, 100));  // segmented: more than 4 bytes
  EXPECT_EQ(c.status(), SdoStatus::kBadResponse);
  c.acknowledge();
  ASSERT_TRUE(c.download(0x607A, 0, 5, 4, 0, kMs));
  c.on_response(server(0x43, 0x607A, 0, 5));  // a read reply to a write
  EXPECT_EQ(c.status(), SdoStatus::kBadResponse);
  c.acknowledge();
  ASSERT_TRUE(c.download(0x607A, 0, 5, 4, 0, kMs));
  CanFrame short_answer = server(0x60, 0x607A, 0, 0);
  short_answer.len = 4;
  c.on_response(short_answer);
  EXPECT_EQ(c.status(), SdoStatus::kBusy);  // ignored and counted
  EXPECT_EQ(c.unexpected_responses(), 1u);
  SdoClient idle;
  idle.set_node(3);
  idle.on_response(server(0x60, 0x607A, 0, 0));
  EXPECT_EQ(idle.status(), SdoStatus::kIdle);
  EXPECT_EQ(idle.unexpected_responses(), 1u);
}

TEST(CanHeartbeatConsumer, BootTimeoutWhenTheNodeNeverAppears) {
  HeartbeatConsumer h;
  h.arm(0, 100 * kMs, 30 * kMs);
  EXPECT_EQ(h.poll(100 * kMs), HeartbeatStatus::kWaiting);
  EXPECT_EQ(h.poll(100 * kMs + 1), HeartbeatStatus::kBootTimeout);
  h.on_heartbeat(NmtState::kBootUp, 101 * kMs);  // too late: the fault latches
  EXPECT_EQ(h.poll(102 * kMs), HeartbeatStatus::kBootTimeout);
}

TEST(CanHeartbeatConsumer, LossAfterTheConsumerTimeAndOnlyAfterTheFirst) {
  HeartbeatConsumer h;
  h.arm(0, 1000 * kMs, 30 * kMs);
  EXPECT_EQ(h.poll(500 * kMs), HeartbeatStatus::kWaiting);  // no consumer time before the first
  h.on_heartbeat(NmtState::kBootUp, 500 * kMs);
  EXPECT_EQ(h.boot_ups_since_arm(), 1u);
  for (int k = 1; k <= 10; ++k) {
    h.on_heartbeat(NmtState::kOperational, (500 + 10 * k) * kMs);
    EXPECT_EQ(h.poll((505 + 10 * k) * kMs), HeartbeatStatus::kAlive);
  }
  EXPECT_EQ(h.state(), NmtState::kOperational);
  EXPECT_EQ(h.poll(630 * kMs), HeartbeatStatus::kAlive);  // last at 600 ms, 30 ms allowed
  EXPECT_EQ(h.poll(630 * kMs + 1), HeartbeatStatus::kLost);
  h.on_heartbeat(NmtState::kOperational, 631 * kMs);
  EXPECT_EQ(h.poll(632 * kMs), HeartbeatStatus::kLost);  // latched until re-armed
  h.arm(632 * kMs, 100 * kMs, 30 * kMs);
  EXPECT_EQ(h.boot_ups_since_arm(), 0u);
  h.on_heartbeat(NmtState::kOperational, 633 * kMs);
  EXPECT_EQ(h.poll(634 * kMs), HeartbeatStatus::kAlive);
}

TEST(CanPdoMapping, EncodesMappedObjectsInOrderLittleEndian) {
  PdoMapping m;
  ASSERT_TRUE(m.add(kControlword));
  ASSERT_TRUE(m.add(kTargetPosition));
  ASSERT_TRUE(m.add(kModesOfOperation));
  EXPECT_EQ(m.bits(), 56u);
  EXPECT_EQ(m.bytes(), 7u);
  EXPECT_TRUE(m.is_valid(PdoDirection::kReceive));
  EXPECT_FALSE(m.is_valid(PdoDirection::kTransmit));  // a drive does not send its controlword
  DriveObjects o;
  o.controlword = 0x000F;
  o.target_position = -2;  // 0xFFFFFFFE
  o.modes_of_operation = 8;
  CanFrame f;
  encode_pdo(m, o, f);
  ASSERT_EQ(f.len, 7);
  const std::array<std::uint8_t, 7> expected = {0x0F, 0x00, 0xFE, 0xFF, 0xFF, 0xFF, 0x08};
  for (std::size_t i = 0; i < 7; ++i) EXPECT_EQ(f.data[i], expected[i]) << i;
  DriveObjects back;
  ASSERT_TRUE(decode_pdo(m, f, back));
  EXPECT_EQ(back.controlword, 0x000F);
  EXPECT_EQ(back.target_position, -2);
  EXPECT_EQ(back.modes_of_operation, 8);
  EXPECT_EQ(kTargetPosition.mapping_value(), 0x607A0020u);
  EXPECT_EQ(PdoEntry::from_mapping_value(0x60410010u), kStatusword);
}

TEST(CanPdoMapping, WrongLengthIsRejectedAndChangesNothing) {
  const PdoMapping m = default_tpdo(OperationMode::kCyclicPosition);
  EXPECT_EQ(m.bytes(), 8u);
  DriveObjects o;
  o.position_actual = 1234;
  CanFrame f;
  f.len = 6;
  f.data = {0x27, 0x02, 0xFF, 0xFF, 0xFF, 0xFF, 0, 0};
  EXPECT_FALSE(decode_pdo(m, f, o));
  EXPECT_EQ(o.position_actual, 1234);
  EXPECT_EQ(o.statusword, 0);
}

TEST(CanPdoMapping, MoreThanEightBytesDoesNotFit) {
  PdoMapping m;
  ASSERT_TRUE(m.add(kStatusword));
  ASSERT_TRUE(m.add(kPositionActual));
  ASSERT_TRUE(m.add(kVelocityActual));  // 80 bits
  EXPECT_FALSE(m.is_valid(PdoDirection::kTransmit));
}

// The drive configuration the tests use: 2^20 counts per turn at the joint.
DriveConfig drive(std::uint8_t node, OperationMode mode = OperationMode::kCyclicPosition) {
  DriveConfig d;
  d.node_id = node;
  d.mode = mode;
  d.counts_per_radian = 1048576.0 / (2 * std::numbers::pi);
  d.velocity_units_per_radian_per_second = 1048576.0 / (2 * std::numbers::pi);
  d.torque_units_per_newton_metre = 1000.0 / 50.0;  // per mille of a 50 N m rated torque
  d.rpdo = default_rpdo(mode);
  d.tpdo = default_tpdo(mode);
  return d;
}

template <std::size_t N>
MasterConfig<N> config_of(std::uint32_t cycle_us) {
  MasterConfig<N> c;
  c.bus.cycle_us = cycle_us;
  for (std::size_t i = 0; i < N; ++i) c.drives[i] = drive(static_cast<std::uint8_t>(i + 1));
  return c;
}

TEST(CanMasterConfig, SevenDrivesAtOneKilohertzOnOneBusAreRejected) {
  // Worst case per cycle (CANOPEN.md bit counts): SYNC 55 + 7 x (RPDO 6 bytes 115 + TPDO 8
  // bytes 135) + 7 heartbeats of 65 bits every 10 ms = 1850.5 bits = 1.85 ms at 1 Mbit/s.
  const MasterConfig<7> c = config_of<7>(1000);
  const ConfigReport r = check_config(c);
  ASSERT_EQ(r.error, ConfigError::kBusOverloaded);
  EXPECT_NEAR(r.bus_load.worst_bits, 1850.5, 1e-9);
  EXPECT_NEAR(r.bus_load.worst_us, 1850.5, 1e-9);
  EXPECT_NEAR(r.bus_load.load, 1.8505, 1e-9);
  EXPECT_NEAR(r.bus_load.nominal_bits, 47 + 7 * (95 + 111) + 7 * 5.5, 1e-9);
  std::array<char, 512> text{};
  ASSERT_GT(describe(r, c.drives, text.data(), text.size()), 0);
  const std::string message = text.data();
  EXPECT_NE(message.find("bus overloaded"), std::string::npos) << message;
  EXPECT_NE(message.find("7 drives"), std::string::npos) << message;
  EXPECT_NE(message.find("1850 us"), std::string::npos) << message;
  EXPECT_NE(message.find("185%"), std::string::npos) << message;
}

TEST(CanMasterConfig, ThreeDrivesPerBusAtOneKilohertzAndSevenAt250HertzFit) {
  const ConfigReport three = check_config(config_of<3>(1000));
  EXPECT_TRUE(three.ok()) << to_string(three.error);
  EXPECT_NEAR(three.bus_load.worst_bits, 55 + 3 * 250 + 3 * 6.5, 1e-9);  // 824.5 bits: 82% of 1 ms
  EXPECT_LT(three.bus_load.load, 0.9);
  const ConfigReport slow = check_config(config_of<7>(4000));
  EXPECT_TRUE(slow.ok()) << to_string(slow.error);
  EXPECT_NEAR(slow.bus_load.load, (55 + 7 * 250 + 7 * 26.0) / 4000.0, 1e-9);
}

TEST(CanMasterConfig, NodeIdsMustBeInRangeAndUnique) {
  MasterConfig<3> c = config_of<3>(1000);
  c.drives[1].node_id = 0;
  ConfigReport r = check_config(c);
  EXPECT_EQ(r.error, ConfigError::kNodeIdOutOfRange);
  EXPECT_EQ(r.drive, 1);
  c.drives[1].node_id = 128;
  EXPECT_EQ(check_config(c).error, ConfigError::kNodeIdOutOfRange);
  c.drives[1].node_id = 127;
  EXPECT_TRUE(check_config(c).ok());
  c.drives[2].node_id = 1;
  r = check_config(c);
  EXPECT_EQ(r.error, ConfigError::kDuplicateNodeId);
  EXPECT_EQ(r.drive, 2);
  std::array<char, 256> text{};
  ASSERT_GT(describe(r, c.drives, text.data(), text.size()), 0);
  EXPECT_NE(std::string(text.data()).find("drive 2 (node id 1)"), std::string::npos) << text.data();
}

TEST(CanMasterConfig, PdoLayoutScalingModeAndTimingAreChecked) {
  MasterConfig<2> c = config_of<2>(1000);
  c.drives[0].tpdo.add(kVelocityActual);  // 12 bytes
  EXPECT_EQ(check_config(c).error, ConfigError::kTpdoInvalid);
  c = config_of<2>(1000);
  c.drives[0].rpdo = PdoMapping{};
  c.drives[0].rpdo.add(kControlword);
  EXPECT_EQ(check_config(c).error, ConfigError::kRpdoMissingObject);
  c = config_of<2>(1000);
  c.drives[1].rpdo.add(kStatusword);  // not something a master sends
  EXPECT_EQ(check_config(c).error, ConfigError::kRpdoInvalid);
  c = config_of<2>(1000);
  c.drives[1].tpdo = PdoMapping{};
  c.drives[1].tpdo.add(kStatusword);
  EXPECT_EQ(check_config(c).error, ConfigError::kTpdoMissingObject);
  c = config_of<2>(1000);
  c.drives[0].mode = OperationMode::kCyclicVelocity;  // RPDO still carries the target position
  EXPECT_EQ(check_config(c).error, ConfigError::kRpdoMissingObject);
  c.drives[0] = drive(1, OperationMode::kCyclicVelocity);
  EXPECT_TRUE(check_config(c).ok());
  c.drives[0].velocity_units_per_radian_per_second = 0;
  EXPECT_EQ(check_config(c).error, ConfigError::kBadScaling);
  c = config_of<2>(1000);
  c.drives[0].counts_per_radian = std::nan("");
  EXPECT_EQ(check_config(c).error, ConfigError::kBadScaling);
  c = config_of<2>(1000);
  c.drives[0].mode = static_cast<OperationMode>(1);  // profile position: not cyclic
  EXPECT_EQ(check_config(c).error, ConfigError::kBadMode);
  c = config_of<2>(1000);
  c.drives[0].heartbeat_timeout_ms = c.drives[0].heartbeat_period_ms;
  EXPECT_EQ(check_config(c).error, ConfigError::kBadHeartbeat);
  c = config_of<2>(1000);
  c.bus.sdo_timeout_ns = 0;
  EXPECT_EQ(check_config(c).error, ConfigError::kBadTiming);
  c = config_of<2>(300'000);  // 300 ms: not a u8 count of 1 ms .. 1 us
  EXPECT_EQ(check_config(c).error, ConfigError::kCycleNotRepresentable);
}

TEST(CanMasterConfig, InterpolationPeriodUsesTheCoarsestUnit) {
  std::uint8_t value = 0;
  std::int8_t exponent = 0;
  ASSERT_TRUE(interpolation_period(1000, value, exponent));
  EXPECT_EQ(value, 1);
  EXPECT_EQ(exponent, -3);
  ASSERT_TRUE(interpolation_period(4000, value, exponent));
  EXPECT_EQ(value, 4);
  EXPECT_EQ(exponent, -3);
  ASSERT_TRUE(interpolation_period(500, value, exponent));
  EXPECT_EQ(value, 5);
  EXPECT_EQ(exponent, -4);
  ASSERT_TRUE(interpolation_period(250, value, exponent));
  EXPECT_EQ(value, 25);
  EXPECT_EQ(exponent, -5);
  EXPECT_FALSE(interpolation_period(0, value, exponent));
}

}  // namespace
}  // namespace concerto::socketcan
