// The CANopen master with three simulated CiA 402 drives on the in-process bus: boot, SDO
// configuration (the PDO layout read back from the drives), enable -> cyclic position ->
// disable with positions tracked, and the fault paths: SDO abort and timeout, boot timeout,
// heartbeat loss -> quick stop, bus-off, injected ENOBUFS, malformed and unknown frames,
// EMCY, a drive fault and its reset; the cycle allocates nothing.

#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "socketcan/canopen_master.hpp"
#include "socketcan/sim/in_process_bus.hpp"
#include "socketcan/sdo_abort.hpp"
#include "socketcan/sim/simulated_drive.hpp"
#include "bus_cycle.hpp"
#include "support/allocation_counter.hpp"

namespace concerto::socketcan {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr double kCountsPerRadian = 1048576.0 / (2 * std::numbers::pi);  // 2^20 counts per turn

MasterConfig<3> three_drives() {
  MasterConfig<3> c;
  c.bus.boot_timeout_ns = 100 * kMs;
  c.bus.sdo_timeout_ns = 20 * kMs;
  c.bus.enable_timeout_ns = 50 * kMs;
  for (std::size_t i = 0; i < 3; ++i) {
    DriveConfig& d = c.drives[i];
    d.node_id = static_cast<std::uint8_t>(10 + i);
    d.counts_per_radian = kCountsPerRadian;
    d.torque_units_per_newton_metre = 1000.0 / 50.0;
    d.rpdo = default_rpdo(OperationMode::kCyclicPosition);
    d.tpdo = default_tpdo(OperationMode::kCyclicPosition);
  }
  return c;
}

class MasterRig : public ::testing::Test {
 protected:
  void SetUp() override {
    for (std::size_t i = 0; i < 3; ++i) {
      SimulatedDriveConfig d;
      d.node_id = static_cast<std::uint8_t>(10 + i);
      d.initial_position = static_cast<std::int32_t>(1000 * (i + 1));
      drives_.push_back(std::make_unique<SimulatedDrive>(bus_.port(i + 1), d));
    }
    for (auto& d : drives_) d->power_on(0);
  }
  void tick() { bus_cycle(bus_, master_, drives_, command_, now_); }
  template <class Predicate>
  bool run_until(Predicate done, int max_cycles) {
    return run_cycles_until([&] { tick(); }, done, max_cycles);
  }
  void bring_up() {
    ASSERT_TRUE(master_.configure(three_drives()).ok());
    ASSERT_TRUE(master_.start(now_));
    ASSERT_TRUE(run_until([&] { return master_.phase() == MasterPhase::kOperational; }, 200))
        << "phase " << int(master_.phase()) << " fault " << to_string(master_.fault());
  }
  void enable_all() {
    for (int k = 0; k < 3; ++k) tick();  // first TPDOs
    ASSERT_TRUE(master_.enable(now_));
    ASSERT_TRUE(run_until([&] { return master_.all_enabled(); }, 30));
  }

  InProcessBus<4, 64> bus_;
  CanopenMaster<3> master_{bus_.port(0)};
  std::vector<std::unique_ptr<SimulatedDrive>> drives_;
  JointCommand<3> command_{};
  std::int64_t now_ = 0;
};

TEST_F(MasterRig, ConfiguresTheDrivesAsCanopenMdSays) {
  bring_up();
  EXPECT_EQ(master_.fault(), MasterFault::kNone);
  for (std::size_t i = 0; i < 3; ++i) {
    const SimulatedDrive& d = *drives_[i];
    EXPECT_EQ(d.nmt_state(), NmtState::kOperational);
    EXPECT_EQ(d.heartbeat_period_ms(), 10);
    EXPECT_EQ(d.cycle_period_us(), 1000u);
    EXPECT_EQ(d.interpolation_value(), 1);
    EXPECT_EQ(d.interpolation_exponent(), -3);
    EXPECT_EQ(d.objects().modes_of_operation, 8);
    EXPECT_EQ(d.tpdo_mapping(1).count, 3);  // statusword, position actual, torque actual (remapped)
    EXPECT_EQ(d.tpdo_mapping(1).entries[2], kTorqueActual);
    EXPECT_EQ(d.rpdo_mapping(1).entries[1], kTargetPosition);
    EXPECT_EQ(d.rpdo_cob_id(1), 0x200u + 10 + i);
    EXPECT_EQ(d.tpdo_cob_id(2) & 0x80000000u, 0x80000000u);  // PDOs 2..4 off
    EXPECT_EQ(d.sdo_requests(), 27u);  // 0x1000 read, 6 disables, RPDO1 7, TPDO1 8, mode, 0x1006, 0x60C2 x2, 0x1017
  }
}

TEST_F(MasterRig, EnableCyclicPositionDisableTracksThePositions) {
  bring_up();
  enable_all();
  // Expected before the run: a 0.5 rad/s ramp followed through the drive's 4 ms lag and the
  // SYNC pipeline (about 2 cycles) lags by 0.5 * 0.006 = 3 mrad; allowed 5 mrad. After a
  // 200 ms hold the error is the count resolution (6e-6 rad), allowed 1e-4 rad.
  std::array<double, 3> start{};
  for (std::size_t i = 0; i < 3; ++i) {
    start[i] = master_.joint_state().position[i];
    EXPECT_NEAR(start[i], 1000.0 * (i + 1) / kCountsPerRadian, 1e-9);
  }
  command_.mode = CommandMode::kPosition;
  double worst = 0;
  for (int k = 1; k <= 1000; ++k) {
    for (std::size_t i = 0; i < 3; ++i) command_.position[i] = start[i] + 0.5 * k * 1e-3 * (i % 2 == 0 ? 1 : -1);
    tick();
    if (k > 50)
      for (std::size_t i = 0; i < 3; ++i)
        worst = std::max(worst, std::fabs(master_.joint_state().position[i] - command_.position[i]));
  }
  EXPECT_LT(worst, 5e-3);
  EXPECT_GT(worst, 1e-3) << "a lag-free result would mean the plant is not simulated";
  for (int k = 0; k < 200; ++k) tick();
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(master_.joint_state().position[i], command_.position[i], 1e-4);
    EXPECT_NEAR(drives_[i]->position() / kCountsPerRadian, command_.position[i], 1e-4);
  }
  EXPECT_TRUE(master_.joint_state().valid);
  EXPECT_EQ(master_.joint_state().check(now_, 3 * kMs), SampleStatus::kOk);
  master_.disable(now_);
  ASSERT_TRUE(run_until([&] { return master_.all_in(DriveStatus::kDisabled); }, 30));
  for (auto& d : drives_) EXPECT_EQ(d->state(), Cia402State::kSwitchOnDisabled);
  EXPECT_GE(drives_[0]->syncs(), 1200u);
  EXPECT_EQ(master_.counters().malformed_frames, 0u);
  EXPECT_EQ(master_.fault(), MasterFault::kNone);
}

TEST_F(MasterRig, CycleAllocatesNothing) {
  bring_up();
  enable_all();
  command_.mode = CommandMode::kPosition;
  const test::CountingScope scope;
  for (int k = 0; k < 500; ++k) {
    for (std::size_t i = 0; i < 3; ++i) command_.position[i] = 1e-3 * k;
    tick();  // the master and the simulated drives
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

TEST_F(MasterRig, HeartbeatLossQuickStopsEveryDrive) {
  bring_up();
  enable_all();
  drives_[1]->stop_heartbeat();
  ASSERT_TRUE(run_until([&] { return master_.fault() != MasterFault::kNone; }, 60));
  EXPECT_EQ(master_.fault(), MasterFault::kHeartbeatLost);
  EXPECT_EQ(master_.fault_drive(), 1);
  ASSERT_TRUE(run_until([&] { return drives_[0]->state() == Cia402State::kQuickStopActive; }, 5));
  EXPECT_EQ(drives_[1]->state(), Cia402State::kQuickStopActive);  // its PDOs still arrive
  EXPECT_EQ(drives_[2]->state(), Cia402State::kQuickStopActive);
  EXPECT_FALSE(master_.enable(now_));  // refused while the fault is latched
  EXPECT_FALSE(master_.fault_reset(now_));  // and the lost heartbeat keeps it
}

TEST_F(MasterRig, BusOffIsReportedAsAFault) {
  bring_up();
  enable_all();
  bus_.port(0).inject_bus_off();
  tick();
  EXPECT_EQ(master_.fault(), MasterFault::kBusOff);
  EXPECT_EQ(master_.bus_state(), BusState::kBusOff);
  EXPECT_FALSE(master_.joint_state().valid);
  EXPECT_EQ(master_.counters().error_frames, 1u);
}

TEST_F(MasterRig, InjectedEnobufsDropsTheCyclesFramesAndCounts) {
  bring_up();
  enable_all();
  const std::uint64_t syncs_before = drives_[0]->syncs();
  bus_.port(0).fail_sends(1, TransportStatus::kTxQueueFull);
  tick();
  EXPECT_EQ(master_.last_send_status(), TransportStatus::kTxQueueFull);
  EXPECT_EQ(master_.counters().send_failures, 1u);
  EXPECT_EQ(bus_.port(0).counters().tx_dropped, 4u);  // SYNC + 3 RPDOs, not queued for later
  EXPECT_EQ(drives_[0]->syncs(), syncs_before);
  tick();
  EXPECT_EQ(drives_[0]->syncs(), syncs_before + 1);  // one SYNC next cycle, not two
  EXPECT_EQ(master_.fault(), MasterFault::kNone);
  EXPECT_TRUE(master_.all_enabled());
}

TEST_F(MasterRig, MalformedAndUnknownFramesAreIgnoredAndCounted) {
  bring_up();
  enable_all();
  const std::int32_t before = master_.drive(0).objects.position_actual;
  CanFrame short_pdo;
  short_pdo.id = tpdo_id(1, 10);
  short_pdo.len = 6;  // the TPDO is 8 bytes
  short_pdo.data = {0x08, 0x02, 0xFF, 0xFF, 0xFF, 0x7F, 0, 0};
  bus_.port(0).inject(short_pdo);
  CanFrame stranger;
  stranger.id = tpdo_id(1, 99);  // not one of ours
  stranger.len = 8;
  bus_.port(0).inject(stranger);
  CanFrame extended;
  extended.id = kExtendedFlag | 0x18A;
  bus_.port(0).inject(extended);
  CanFrame long_heartbeat = heartbeat_frame(11, NmtState::kOperational);
  long_heartbeat.len = 2;
  bus_.port(0).inject(long_heartbeat);
  master_.cycle(now_ + 1, command_);  // drain exactly these (the drives have not stepped)
  EXPECT_EQ(master_.counters().malformed_frames, 2u);
  EXPECT_EQ(master_.counters().unknown_frames, 2u);
  EXPECT_EQ(master_.drive(0).objects.position_actual, before);
  EXPECT_TRUE(master_.all_enabled());  // the fault bits of the short frame were not taken
  EXPECT_EQ(master_.fault(), MasterFault::kNone);
}

TEST_F(MasterRig, StalePdosAreSupersededAndCounted) {
  bring_up();
  enable_all();
  const std::uint64_t before = master_.counters().superseded_pdos;
  for (auto& d : drives_) d->step(now_);  // nothing new
  // Two SYNC windows' TPDOs in one drain: a late master cycle.
  std::size_t sent = 0;
  const std::array<CanFrame, 1> sync = {sync_frame()};
  ASSERT_EQ(bus_.port(0).send(sync, sent), TransportStatus::kOk);
  for (auto& d : drives_) d->step(now_);
  tick();
  EXPECT_EQ(master_.counters().superseded_pdos, before + 3);
}

TEST_F(MasterRig, EmergencyAndDriveFaultQuickStopTheOthersThenReset) {
  bring_up();
  enable_all();
  drives_[2]->inject_fault(0x2310);  // continuous over-current, with its EMCY
  ASSERT_TRUE(run_until([&] { return master_.fault() != MasterFault::kNone; }, 10));
  EXPECT_EQ(master_.fault(), MasterFault::kDriveFault);
  EXPECT_EQ(master_.fault_drive(), 2);
  EXPECT_EQ(master_.drive(2).emergencies, 1u);
  EXPECT_EQ(master_.drive(2).last_emergency.error_code, 0x2310);
  ASSERT_TRUE(run_until([&] { return drives_[0]->state() == Cia402State::kQuickStopActive; }, 5));
  EXPECT_EQ(drives_[1]->state(), Cia402State::kQuickStopActive);
  ASSERT_TRUE(run_until([&] { return drives_[2]->state() == Cia402State::kFault; }, 5));
  ASSERT_TRUE(master_.fault_reset(now_));
  ASSERT_TRUE(run_until([&] { return master_.all_in(DriveStatus::kDisabled); }, 30));
  EXPECT_EQ(drives_[2]->state(), Cia402State::kSwitchOnDisabled);
  EXPECT_EQ(master_.fault(), MasterFault::kNone);
  EXPECT_EQ(master_.drive(2).last_emergency.error_code, 0x0000);  // the drive's "error reset" EMCY
  ASSERT_TRUE(master_.enable(now_));
  EXPECT_TRUE(run_until([&] { return master_.all_enabled(); }, 30));
}

TEST_F(MasterRig, SdoAbortStopsTheStartWithTheCode) {
  drives_[1]->abort_sdo_on(0x1A00, 3, kAbortNotMappable);
  ASSERT_TRUE(master_.configure(three_drives()).ok());
  ASSERT_TRUE(master_.start(now_));
  ASSERT_TRUE(run_until([&] { return master_.phase() == MasterPhase::kStopped; }, 200));
  EXPECT_EQ(master_.fault(), MasterFault::kSdoAborted);
  EXPECT_EQ(master_.fault_drive(), 1);
  EXPECT_EQ(master_.drive(1).sdo_abort_code, kAbortNotMappable);
  EXPECT_EQ(master_.drive(1).sdo_index, 0x1A00);
  EXPECT_EQ(master_.drive(1).sdo_sub, 3);
}

TEST_F(MasterRig, SdoTimeoutStopsTheStart) {
  drives_[0]->set_sdo_silent(true);
  ASSERT_TRUE(master_.configure(three_drives()).ok());
  ASSERT_TRUE(master_.start(now_));
  ASSERT_TRUE(run_until([&] { return master_.phase() == MasterPhase::kStopped; }, 200));
  EXPECT_EQ(master_.fault(), MasterFault::kSdoTimeout);
  EXPECT_EQ(master_.fault_drive(), 0);
  EXPECT_EQ(master_.drive(0).sdo_abort_code, kAbortTimeout);
  EXPECT_EQ(master_.drive(0).sdo_index, 0x1000);
  EXPECT_GE(now_, 20 * kMs);  // not before the configured 20 ms
}

TEST_F(MasterRig, NotACia402DeviceIsRefused) {
  drives_[2]->set_device_type(0x00000191);  // profile 401: I/O module
  ASSERT_TRUE(master_.configure(three_drives()).ok());
  ASSERT_TRUE(master_.start(now_));
  ASSERT_TRUE(run_until([&] { return master_.phase() == MasterPhase::kStopped; }, 200));
  EXPECT_EQ(master_.fault(), MasterFault::kNotCia402);
  EXPECT_EQ(master_.fault_drive(), 2);
}

TEST_F(MasterRig, ANodeThatNeverBootsTimesOut) {
  drives_[1]->set_never_boot(true);
  ASSERT_TRUE(master_.configure(three_drives()).ok());
  ASSERT_TRUE(master_.start(now_));
  ASSERT_TRUE(run_until([&] { return master_.phase() == MasterPhase::kStopped; }, 300));
  EXPECT_EQ(master_.fault(), MasterFault::kBootTimeout);
  EXPECT_EQ(master_.fault_drive(), 1);
  EXPECT_GE(now_, 100 * kMs);
}

TEST(CanMaster, RejectsSevenDrivesOnOneBusAtOneKilohertz) {
  InProcessBus<2, 8> bus;
  CanopenMaster<7> master(bus.port(0));
  MasterConfig<7> c;
  for (std::size_t i = 0; i < 7; ++i) {
    c.drives[i].node_id = static_cast<std::uint8_t>(i + 1);
    c.drives[i].counts_per_radian = kCountsPerRadian;
    c.drives[i].torque_units_per_newton_metre = 20;
    c.drives[i].rpdo = default_rpdo(OperationMode::kCyclicPosition);
    c.drives[i].tpdo = default_tpdo(OperationMode::kCyclicPosition);
  }
  const ConfigReport r = master.configure(c);
  EXPECT_EQ(r.error, ConfigError::kBusOverloaded);
  EXPECT_GT(r.bus_load.load, 1.0);
  EXPECT_EQ(master.phase(), MasterPhase::kUnconfigured);
  EXPECT_FALSE(master.start(0));
}

}  // namespace
}  // namespace concerto::socketcan
