// CiA 402 over the in-process bus: the statusword decode table, every transition of the
// drive state machine (1-16) driven by controlwords in RPDOs of a raw test master and read
// back from the simulated drive's TPDO statusword, and the master-side DriveStateMachine's
// enable, disable, quick stop, fault reset and timeout against the simulated drive.

#include <array>

#include <gtest/gtest.h>

#include "socketcan/cob_id.hpp"
#include "socketcan/drive_state_machine.hpp"
#include "socketcan/sim/in_process_bus.hpp"
#include "socketcan/nmt.hpp"
#include "socketcan/pdo_mapping.hpp"
#include "socketcan/sim/simulated_drive.hpp"

namespace concerto::socketcan {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(CanCia402Statusword, DecodeTableOfCanopenMd) {
  EXPECT_EQ(decode_statusword(0x0000), Cia402State::kNotReadyToSwitchOn);
  EXPECT_EQ(decode_statusword(0x0250), Cia402State::kSwitchOnDisabled);  // extra bits 4 and 9 ignored
  EXPECT_EQ(decode_statusword(0x0231), Cia402State::kReadyToSwitchOn);
  EXPECT_EQ(decode_statusword(0x0233), Cia402State::kSwitchedOn);
  EXPECT_EQ(decode_statusword(0x0637), Cia402State::kOperationEnabled);
  EXPECT_EQ(decode_statusword(0x0217), Cia402State::kQuickStopActive);
  EXPECT_EQ(decode_statusword(0x020F), Cia402State::kFaultReactionActive);
  EXPECT_EQ(decode_statusword(0x0208), Cia402State::kFault);
  EXPECT_EQ(decode_statusword(0x0228), Cia402State::kFault);  // bit 5 is outside the fault mask
  EXPECT_EQ(decode_statusword(0x0001), Cia402State::kUnknown);
  EXPECT_EQ(decode_statusword(0x0061), Cia402State::kUnknown);
  for (Cia402State s : {Cia402State::kNotReadyToSwitchOn, Cia402State::kSwitchOnDisabled, Cia402State::kReadyToSwitchOn,
                        Cia402State::kSwitchedOn, Cia402State::kOperationEnabled, Cia402State::kQuickStopActive,
                        Cia402State::kFaultReactionActive, Cia402State::kFault})
    EXPECT_EQ(decode_statusword(statusword_bits(s)), s) << to_string(s);
}

TEST(CanCia402Controlword, CommandsAsTheDriveReadsThem) {
  EXPECT_TRUE(is_shutdown(kCwShutdown));
  EXPECT_TRUE(is_switch_on(kCwSwitchOn));
  EXPECT_TRUE(is_enable_operation(kCwEnableOperation));
  EXPECT_TRUE(is_disable_voltage(kCwDisableVoltage));
  EXPECT_TRUE(is_quick_stop(kCwQuickStop));
  EXPECT_FALSE(is_shutdown(kCwShutdown | kCwFaultReset));
  EXPECT_FALSE(is_quick_stop(kCwEnableOperation));
  EXPECT_FALSE(is_disable_voltage(kCwQuickStop));
}

// A raw test master: it sends controlwords in RPDO1 (factory layout: controlword + target
// position) followed by SYNC, and reads the statusword from TPDO1.
class RawMaster : public ::testing::Test {
 protected:
  void SetUp() override {
    drive_.power_on(0);
    tick();
    tick();
    tick();  // boot-up after 2 ms
    send({nmt_frame(NmtCommand::kStart, 1)});
    tick();
    ASSERT_EQ(drive_.nmt_state(), NmtState::kOperational);
    ASSERT_EQ(command(0x00), Cia402State::kSwitchOnDisabled);  // transition 1 happened at boot
  }
  void send(std::initializer_list<CanFrame> frames) {
    std::array<CanFrame, 4> out{};
    std::size_t n = 0;
    for (const CanFrame& f : frames) out[n++] = f;
    std::size_t sent = 0;
    ASSERT_EQ(bus_.port(0).send(std::span<const CanFrame>(out.data(), n), sent), TransportStatus::kOk);
  }
  void tick() {
    now_ += kMs;
    bus_.set_time(now_);
    drive_.step(now_);
  }
  // RPDO with cw, then SYNC: the drive applies it and answers with its statusword; and one
  // more SYNC cycle so an automatic transition (fault reaction -> fault) can be seen too.
  Cia402State command(std::uint16_t cw) {
    PdoMapping m;
    m.add(kControlword);
    m.add(kTargetPosition);
    DriveObjects o;
    o.controlword = cw;
    CanFrame rpdo;
    rpdo.id = rpdo_id(1, 1);
    encode_pdo(m, o, rpdo);
    send({rpdo, sync_frame()});
    tick();
    return read_state();
  }
  Cia402State read_state() {
    std::array<CanFrame, 16> in{};
    std::size_t n = 0;
    EXPECT_EQ(bus_.port(0).receive(in, n), TransportStatus::kOk);
    Cia402State s = Cia402State::kUnknown;
    for (std::size_t k = 0; k < n; ++k)
      if (in[k].id == tpdo_id(1, 1)) s = decode_statusword(static_cast<std::uint16_t>(in[k].data[0] | (in[k].data[1] << 8)));
    return s;
  }
  void walk_to_enabled() {
    ASSERT_EQ(command(kCwShutdown), Cia402State::kReadyToSwitchOn);
    ASSERT_EQ(command(kCwSwitchOn), Cia402State::kSwitchedOn);
    ASSERT_EQ(command(kCwEnableOperation), Cia402State::kOperationEnabled);
  }

  InProcessBus<2, 32> bus_;
  SimulatedDrive drive_{bus_.port(1), SimulatedDriveConfig{}};
  std::int64_t now_ = 0;
};

TEST_F(RawMaster, EnableAndDisableWalkTransitions2To7) {
  EXPECT_EQ(command(kCwShutdown), Cia402State::kReadyToSwitchOn);             // 2
  EXPECT_EQ(command(kCwSwitchOn), Cia402State::kSwitchedOn);                  // 3
  EXPECT_EQ(command(kCwEnableOperation), Cia402State::kOperationEnabled);     // 4
  EXPECT_EQ(command(kCwDisableOperation), Cia402State::kSwitchedOn);          // 5
  EXPECT_EQ(command(kCwShutdown), Cia402State::kReadyToSwitchOn);             // 6
  EXPECT_EQ(command(kCwDisableVoltage), Cia402State::kSwitchOnDisabled);      // 7
  EXPECT_EQ(command(kCwShutdown), Cia402State::kReadyToSwitchOn);
  EXPECT_EQ(command(kCwQuickStop), Cia402State::kSwitchOnDisabled);           // 7 by quick stop
}

TEST_F(RawMaster, Transitions8To10) {
  walk_to_enabled();
  EXPECT_EQ(command(kCwShutdown), Cia402State::kReadyToSwitchOn);  // 8
  walk_to_enabled();
  EXPECT_EQ(command(kCwDisableVoltage), Cia402State::kSwitchOnDisabled);  // 9
  ASSERT_EQ(command(kCwShutdown), Cia402State::kReadyToSwitchOn);
  ASSERT_EQ(command(kCwSwitchOn), Cia402State::kSwitchedOn);
  EXPECT_EQ(command(kCwDisableVoltage), Cia402State::kSwitchOnDisabled);  // 10
  ASSERT_EQ(command(kCwShutdown), Cia402State::kReadyToSwitchOn);
  ASSERT_EQ(command(kCwSwitchOn), Cia402State::kSwitchedOn);
  EXPECT_EQ(command(kCwQuickStop), Cia402State::kSwitchOnDisabled);  // 10 by quick stop
}

TEST_F(RawMaster, QuickStopTransitions11_12_16) {
  walk_to_enabled();
  EXPECT_EQ(command(kCwQuickStop), Cia402State::kQuickStopActive);      // 11
  EXPECT_EQ(command(kCwQuickStop), Cia402State::kQuickStopActive);      // stays
  EXPECT_EQ(command(kCwEnableOperation), Cia402State::kOperationEnabled);  // 16
  EXPECT_EQ(command(kCwQuickStop), Cia402State::kQuickStopActive);
  EXPECT_EQ(command(kCwDisableVoltage), Cia402State::kSwitchOnDisabled);  // 12
}

TEST_F(RawMaster, FaultTransitions13To15) {
  walk_to_enabled();
  drive_.inject_fault(0x2310);
  EXPECT_EQ(command(kCwEnableOperation), Cia402State::kFaultReactionActive);  // 13
  EXPECT_EQ(command(kCwEnableOperation), Cia402State::kFault);                // 14, automatic
  EXPECT_EQ(command(kCwFaultReset), Cia402State::kSwitchOnDisabled) << "a rising edge of bit 7 resets";  // 15
  drive_.inject_fault(0x2310);
  EXPECT_EQ(command(kCwFaultReset), Cia402State::kFaultReactionActive);  // 13 from switch on disabled
  EXPECT_EQ(command(kCwFaultReset), Cia402State::kFault);
  EXPECT_EQ(command(kCwFaultReset), Cia402State::kFault) << "bit 7 held high is no edge";
  EXPECT_EQ(command(kCwDisableVoltage), Cia402State::kFault);
  EXPECT_EQ(command(kCwFaultReset), Cia402State::kSwitchOnDisabled);
}

TEST_F(RawMaster, DriveStateMachineEnablesDisablesAndQuickStops) {
  DriveStateMachine m(50 * kMs);
  std::uint16_t sw = statusword_bits(Cia402State::kSwitchOnDisabled);
  auto cycle = [&] {
    const std::uint16_t cw = m.update(sw, now_);
    sw = statusword_bits(command(cw));
  };
  m.enable(now_);
  for (int k = 0; k < 6 && !m.enabled(); ++k) cycle();
  ASSERT_EQ(m.status(), DriveStatus::kEnabled);
  EXPECT_EQ(drive_.state(), Cia402State::kOperationEnabled);
  m.disable(now_);
  for (int k = 0; k < 6 && m.status() != DriveStatus::kDisabled; ++k) cycle();
  ASSERT_EQ(m.status(), DriveStatus::kDisabled);
  EXPECT_EQ(drive_.state(), Cia402State::kSwitchOnDisabled);
  m.enable(now_);
  for (int k = 0; k < 6 && !m.enabled(); ++k) cycle();
  ASSERT_TRUE(m.enabled());
  m.quick_stop(now_);
  for (int k = 0; k < 3 && m.status() != DriveStatus::kQuickStopped; ++k) cycle();
  EXPECT_EQ(m.status(), DriveStatus::kQuickStopped);
  EXPECT_EQ(drive_.state(), Cia402State::kQuickStopActive);
}

TEST_F(RawMaster, DriveStateMachineFaultResetEndsDisabled) {
  DriveStateMachine m(50 * kMs);
  std::uint16_t sw = statusword_bits(Cia402State::kSwitchOnDisabled);
  auto cycle = [&] { sw = statusword_bits(command(m.update(sw, now_))); };
  m.enable(now_);
  for (int k = 0; k < 6 && !m.enabled(); ++k) cycle();
  ASSERT_TRUE(m.enabled());
  drive_.inject_fault(0x7121);
  for (int k = 0; k < 3; ++k) cycle();
  ASSERT_EQ(m.status(), DriveStatus::kFault);
  ASSERT_EQ(drive_.state(), Cia402State::kFault);
  m.fault_reset(now_);
  for (int k = 0; k < 4 && m.state() != Cia402State::kSwitchOnDisabled; ++k) cycle();
  cycle();
  EXPECT_EQ(drive_.state(), Cia402State::kSwitchOnDisabled);
  EXPECT_EQ(m.status(), DriveStatus::kDisabled);
}

TEST(CanDriveStateMachine, TimesOutWhenTheDriveDoesNotFollow) {
  DriveStateMachine m(10 * kMs);
  m.enable(0);
  const std::uint16_t stuck = statusword_bits(Cia402State::kReadyToSwitchOn);  // never switches on
  EXPECT_EQ(m.update(stuck, 5 * kMs), kCwSwitchOn);
  EXPECT_EQ(m.status(), DriveStatus::kEnabling);
  EXPECT_EQ(m.update(stuck, 11 * kMs), kCwDisableVoltage);
  EXPECT_EQ(m.status(), DriveStatus::kTimeout);
  EXPECT_EQ(m.update(stuck, 12 * kMs), kCwDisableVoltage);  // latched until a new request
  m.disable(12 * kMs);
  EXPECT_EQ(m.update(stuck, 13 * kMs), kCwDisableVoltage);
  EXPECT_EQ(m.update(statusword_bits(Cia402State::kSwitchOnDisabled), 14 * kMs), kCwDisableVoltage);
  EXPECT_EQ(m.status(), DriveStatus::kDisabled);
  EXPECT_EQ(m.update(0x0001, 15 * kMs), kCwDisableVoltage);
  EXPECT_EQ(m.status(), DriveStatus::kBadStatusword);
}

}  // namespace
}  // namespace concerto::socketcan
