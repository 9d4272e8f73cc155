// The master in cyclic synchronous velocity (mode 9) and torque (mode 10) with simulated
// drives on the in-process bus: set points scaled into drive units, followed through the
// drives' lag and the SYNC pipeline, torque actual read back, non-finite set points
// rejected and counted (the drive gets 0, never a NaN).
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "socketcan/canopen_master.hpp"
#include "socketcan/sim/in_process_bus.hpp"
#include "socketcan/sim/simulated_drive.hpp"
#include "bus_cycle.hpp"

namespace concerto::socketcan {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr double kCountsPerRadian = 1048576.0 / (2 * std::numbers::pi);
constexpr double kTorqueUnitsPerNm = 1000.0 / 50.0;  // per mille of a 50 N m rated torque
constexpr double kVelocityPerTorqueUnit = 100.0;     // the simulated load: counts/s per torque unit

class ModeRig {
 public:
  explicit ModeRig(OperationMode mode) {
    MasterConfig<3> c;
    c.bus.boot_timeout_ns = 100 * kMs;
    c.bus.sdo_timeout_ns = 20 * kMs;
    c.bus.enable_timeout_ns = 50 * kMs;
    for (std::size_t i = 0; i < 3; ++i) {
      DriveConfig& d = c.drives[i];
      d.node_id = static_cast<std::uint8_t>(20 + i);
      d.mode = mode;
      d.counts_per_radian = kCountsPerRadian;
      d.velocity_units_per_radian_per_second = kCountsPerRadian;  // counts/s per rad/s
      d.torque_units_per_newton_metre = kTorqueUnitsPerNm;
      d.rpdo = default_rpdo(mode);
      d.tpdo = default_tpdo(mode);
      SimulatedDriveConfig s;
      s.node_id = d.node_id;
      s.velocity_per_torque_unit = kVelocityPerTorqueUnit;
      drives_.push_back(std::make_unique<SimulatedDrive>(bus_.port(i + 1), s));
    }
    for (auto& d : drives_) d->power_on(0);
    config_ok_ = master_.configure(c).ok() && master_.start(now_);
  }
  void tick() { bus_cycle(bus_, master_, drives_, command_, now_); }
  template <class Predicate>
  bool run_until(Predicate done, int max_cycles) {
    return run_cycles_until([&] { tick(); }, done, max_cycles);
  }
  bool bring_up_and_enable() {
    if (!config_ok_) return false;
    if (!run_until([&] { return master_.phase() == MasterPhase::kOperational; }, 300)) return false;
    for (int k = 0; k < 3; ++k) tick();
    return master_.enable(now_) && run_until([&] { return master_.all_enabled(); }, 50);
  }

  InProcessBus<4, 64> bus_;
  CanopenMaster<3> master_{bus_.port(0)};
  std::vector<std::unique_ptr<SimulatedDrive>> drives_;
  JointCommand<3> command_{};
  std::int64_t now_ = 0;
  bool config_ok_ = false;
};

TEST(CanCyclicModes, VelocityModeIntegratesTheCommandedVelocity) {
  ModeRig rig(OperationMode::kCyclicVelocity);
  ASSERT_TRUE(rig.bring_up_and_enable()) << to_string(rig.master_.fault());
  for (auto& d : rig.drives_) EXPECT_EQ(d->objects().modes_of_operation, 9);
  std::array<double, 3> start{};
  for (std::size_t i = 0; i < 3; ++i) start[i] = rig.master_.joint_state().position[i];
  // Stated before the run: 0.4 rad/s for 500 cycles, the drive's 4 ms velocity lag and the
  // two-cycle SYNC pipeline (the set point acts two SYNCs later, the position read one SYNC
  // late) cost about 0.4 * (0.004 + 0.002 + 0.001) = 2.8 mrad of the 0.2 rad.
  rig.command_.mode = CommandMode::kVelocity;
  for (std::size_t i = 0; i < 3; ++i) rig.command_.velocity[i] = i == 1 ? -0.4 : 0.4;
  for (int k = 0; k < 500; ++k) rig.tick();
  for (std::size_t i = 0; i < 3; ++i) {
    const double moved = rig.master_.joint_state().position[i] - start[i];
    EXPECT_NEAR(std::abs(moved), 0.2 - 0.0028, 1.5e-3) << "drive " << i;
    EXPECT_GT(moved * rig.command_.velocity[i], 0.0) << "in the commanded direction";
  }
  // Stopped: 0 rad/s, then the position stays (within the encoder's count) over 100 ms.
  for (std::size_t i = 0; i < 3; ++i) rig.command_.velocity[i] = 0.0;
  for (int k = 0; k < 100; ++k) rig.tick();
  const double held = rig.master_.joint_state().position[0];
  for (int k = 0; k < 100; ++k) rig.tick();
  EXPECT_NEAR(rig.master_.joint_state().position[0], held, 2.0 / kCountsPerRadian);
  // A NaN set point is rejected and counted: the drive gets 0 and does not move.
  rig.command_.velocity[0] = std::numeric_limits<double>::quiet_NaN();
  const std::uint64_t rejected = rig.master_.counters().rejected_commands;
  for (int k = 0; k < 50; ++k) rig.tick();
  EXPECT_GE(rig.master_.counters().rejected_commands, rejected + 50);
  EXPECT_EQ(rig.master_.drive(0).objects.target_velocity, 0);
  EXPECT_NEAR(rig.master_.joint_state().position[0], held, 2.0 / kCountsPerRadian);
  EXPECT_EQ(rig.master_.fault(), MasterFault::kNone);
}

TEST(CanCyclicModes, TorqueModeScalesTheTorqueAndReadsItBack) {
  ModeRig rig(OperationMode::kCyclicTorque);
  ASSERT_TRUE(rig.bring_up_and_enable()) << to_string(rig.master_.fault());
  for (auto& d : rig.drives_) EXPECT_EQ(d->objects().modes_of_operation, 10);
  const double start = rig.master_.joint_state().position[2];
  // 2 N m = 40 units of a 50 N m rating; the simulated viscous load turns 40 units into
  // 4000 counts/s = 0.024 rad/s; over 1000 cycles (minus the 7 ms of lag and pipeline) the
  // joint moves 0.024 * 0.993 = 23.8 mrad.
  rig.command_.mode = CommandMode::kTorque;
  for (std::size_t i = 0; i < 3; ++i) rig.command_.torque[i] = 2.0;
  for (int k = 0; k < 1000; ++k) rig.tick();
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(rig.master_.drive(i).objects.target_torque, 40);
    EXPECT_NEAR(rig.master_.joint_state().torque[i], 2.0, 1e-12) << "torque actual (0x6077) back in N m";
  }
  const double per_radian = 40.0 * kVelocityPerTorqueUnit / kCountsPerRadian;  // rad/s
  EXPECT_NEAR(rig.master_.joint_state().position[2] - start, per_radian * 0.993, 0.5e-3);
  EXPECT_EQ(rig.master_.fault(), MasterFault::kNone);
  EXPECT_EQ(rig.master_.counters().malformed_frames, 0u);
}

}  // namespace
}  // namespace concerto::socketcan
