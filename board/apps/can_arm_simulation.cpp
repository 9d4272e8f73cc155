// The CAN-driven arm: bus and drive configuration, bring-up and the 1 kHz cycle.
#include "apps/can_arm_simulation.hpp"

#include <algorithm>
#include <cmath>

#include "concerto/robots/kuka_iiwa14.hpp"

namespace concerto::board {
namespace {

using namespace can_arm;

Eigen::Matrix<double, 7, 1> start_configuration() {
  Eigen::Matrix<double, 7, 1> q;
  q << 0.0, 0.1865, 0.0, -1.7598, 0.0, 1.1952, 0.0;
  return q;
}

template <std::size_t kDrives>
socketcan::MasterConfig<kDrives> bus_config(int first_joint) {
  socketcan::MasterConfig<kDrives> c;
  c.bus.bitrate_bps = 1'000'000;
  c.bus.cycle_us = static_cast<std::uint32_t>(CanArmSimulation::kPeriodNs / 1000);  // the SYNC period
  for (std::size_t i = 0; i < kDrives; ++i) {
    socketcan::DriveConfig& d = c.drives[i];
    d.node_id = static_cast<std::uint8_t>(1 + first_joint + static_cast<int>(i));
    d.mode = socketcan::OperationMode::kCyclicPosition;
    d.counts_per_radian = kCountsPerRadian;
    d.velocity_units_per_radian_per_second = kCountsPerRadian;
    d.torque_units_per_newton_metre = 1000.0 / 176.0;  // per mille of a 176 N m rated torque (the iiwa's A1, A2)
    d.rpdo = socketcan::default_rpdo(d.mode);
    d.tpdo = socketcan::default_tpdo(d.mode);
  }
  return c;
}

// Copies a master's joint state into joints [first, first + n) of the arm's.
template <int kJoints>
void gather(const JointState<kJoints>& from, int first, JointState<7>& to, bool& valid, std::int64_t& oldest) {
  for (int i = 0; i < kJoints; ++i) {
    to.position[static_cast<std::size_t>(first + i)] = from.position[static_cast<std::size_t>(i)];
    to.torque[static_cast<std::size_t>(first + i)] = from.torque[static_cast<std::size_t>(i)];
  }
  valid = valid && from.valid;
  oldest = std::min(oldest, from.stamp_ns);
}
template <int kJoints>
void scatter(const JointCommand<7>& from, int first, JointCommand<kJoints>& to) {
  to.mode = from.mode;
  to.stamp_ns = from.stamp_ns;
  for (int i = 0; i < kJoints; ++i) {
    to.position[static_cast<std::size_t>(i)] = from.position[static_cast<std::size_t>(first + i)];
    to.velocity[static_cast<std::size_t>(i)] = from.velocity[static_cast<std::size_t>(first + i)];
  }
}

}  // namespace

CanArmSimulation::CanArmSimulation() {
  const Eigen::Matrix<double, 7, 1> q0 = start_configuration();
  for (int j = 0; j < 7; ++j) {
    socketcan::SimulatedDriveConfig d;
    d.node_id = static_cast<std::uint8_t>(1 + j);
    d.initial_position = static_cast<std::int32_t>(std::lround(q0[j] * kCountsPerRadian));
    const int bus = j < 3 ? 0 : (j < 5 ? 1 : 2);
    const std::size_t port = static_cast<std::size_t>(1 + j - kFirstJoint[static_cast<std::size_t>(bus)]);
    socketcan::FrameTransport& t = bus == 0 ? static_cast<socketcan::FrameTransport&>(bus0_.port(port))
                                            : (bus == 1 ? static_cast<socketcan::FrameTransport&>(bus1_.port(port))
                                                        : static_cast<socketcan::FrameTransport&>(bus2_.port(port)));
    drives_[static_cast<std::size_t>(j)] = std::make_unique<socketcan::SimulatedDrive>(t, d);
  }
  control::ControllerParameters parameters;
  // dt: the SYNC period, the clock of the drives' cyclic position mode (bus_config).
  parameters.cycle_time = static_cast<double>(kPeriodNs) / 1e9;
  // The drives report positions sampled at the previous SYNC: up to two periods old.
  parameters.max_sample_age_ns = 3 * kPeriodNs;
  controller_ = std::make_unique<Controller>(parameters);
  (void)controller_->set_chain<0>(robots::kKukaIiwa14);
  auto& r = controller_->robot<0>();
  r.name = "can arm";
  for (int j = 0; j < 7; ++j) {
    const ChainSegment* s = robots::kKukaIiwa14.joint(j);
    r.limits.position_min[j] = s->lower;
    r.limits.position_max[j] = s->upper;
    r.limits.velocity_max[j] = s->velocity;
  }
  r.limits.acceleration_max.setConstant(10.0);
  auto& motion = controller_->machine().region<0>().skill<Move>();
  motion.parameters.goal = goal();
  motion.parameters.velocity_max.setConstant(0.5);
  motion.parameters.acceleration_max.setConstant(1.0);
  motion.weights = {10.0, 1.0};
  controller_->machine().region<0>().skill<Stay>().weights = {10.0, 1.0};
  controller_->machine().region<0>().skill<Safe>().weights = {10.0, 1.0};
}

Eigen::Matrix<double, 7, 1> CanArmSimulation::goal() const noexcept {
  Eigen::Matrix<double, 7, 1> d;
  d << 0.3, -0.2, 0.25, 0.3, -0.4, 0.3, 0.5;  // rad: every joint moves, the slowest sets the time
  return start_configuration() + d;
}

void CanArmSimulation::cycle_masters() noexcept {
  bus0_.set_time(now_ns_);
  bus1_.set_time(now_ns_);
  bus2_.set_time(now_ns_);
  (void)master0_.cycle(now_ns_, command0_);
  (void)master1_.cycle(now_ns_, command1_);
  (void)master2_.cycle(now_ns_, command2_);
}
void CanArmSimulation::step_drives() noexcept {
  for (auto& d : drives_) d->step(now_ns_);
}

socketcan::MasterFault CanArmSimulation::first_fault() const noexcept {
  if (master0_.fault() != socketcan::MasterFault::kNone) return master0_.fault();
  if (master1_.fault() != socketcan::MasterFault::kNone) return master1_.fault();
  return master2_.fault();
}

bool CanArmSimulation::bring_up() noexcept {
  const auto c0 = bus_config<3>(kFirstJoint[0]);
  const auto c1 = bus_config<2>(kFirstJoint[1]);
  const auto c2 = bus_config<2>(kFirstJoint[2]);
  const socketcan::ConfigReport r0 = master0_.configure(c0);
  const socketcan::ConfigReport r1 = master1_.configure(c1);
  const socketcan::ConfigReport r2 = master2_.configure(c2);
  summary_.bus_load = {r0.bus_load.load, r1.bus_load.load, r2.bus_load.load};
  if (!r0.ok() || !r1.ok() || !r2.ok()) return false;
  for (auto& d : drives_) d->power_on(now_ns_);
  if (!master0_.start(now_ns_) || !master1_.start(now_ns_) || !master2_.start(now_ns_)) return false;
  auto operational = [&] {
    return master0_.phase() == socketcan::MasterPhase::kOperational &&
           master1_.phase() == socketcan::MasterPhase::kOperational &&
           master2_.phase() == socketcan::MasterPhase::kOperational;
  };
  bool enable_requested = false;
  for (int k = 0; k < 2000; ++k) {
    now_ns_ += kPeriodNs;
    cycle_masters();
    step_drives();
    if (first_fault() != socketcan::MasterFault::kNone) break;
    if (operational() && !enable_requested && master0_.joint_state().valid && master1_.joint_state().valid &&
        master2_.joint_state().valid) {
      enable_requested = master0_.enable(now_ns_) && master1_.enable(now_ns_) && master2_.enable(now_ns_);
    }
    if (enable_requested && master0_.all_enabled() && master1_.all_enabled() && master2_.all_enabled()) {
      summary_.operational = summary_.enabled = true;
      summary_.bring_up_s = 1e-9 * static_cast<double>(now_ns_);
      return true;
    }
  }
  summary_.operational = operational();
  summary_.master_fault = first_fault();
  return false;
}

void CanArmSimulation::step() noexcept {
  now_ns_ += kPeriodNs;
  cycle_masters();
  // The arm's measurement: all three buses' joints, as old as the oldest bus's sample.
  auto& r = controller_->robot<0>();
  bool valid = true;
  std::int64_t oldest = now_ns_;
  gather(master0_.joint_state(), kFirstJoint[0], r.measured, valid, oldest);
  gather(master1_.joint_state(), kFirstJoint[1], r.measured, valid, oldest);
  gather(master2_.joint_state(), kFirstJoint[2], r.measured, valid, oldest);
  r.measured.fields = kJointPosition | kJointTorque;
  r.measured.valid = valid && first_fault() == socketcan::MasterFault::kNone;
  r.measured.stamp_ns = oldest;
  controller_->update(now_ns_, io_);
  summary_.controller_faults |= controller_->report().faults;
  // The command reaches the drives with the next cycle's RPDOs (and takes effect at the
  // SYNC after them); a controller fault quick-stops the drives.
  scatter(r.command, kFirstJoint[0], command0_);
  scatter(r.command, kFirstJoint[1], command1_);
  scatter(r.command, kFirstJoint[2], command2_);
  if (controller_->latched_faults() != 0) {
    master0_.quick_stop(now_ns_);
    master1_.quick_stop(now_ns_);
    master2_.quick_stop(now_ns_);
  }
  step_drives();
}

CanArmSummary CanArmSimulation::run(double hold_s) noexcept {
  if (!bring_up()) return summary_;
  const auto& region = controller_->machine().region<0>();
  const double start = 1e-9 * static_cast<double>(now_ns_);
  bool nominal_read = false;
  for (int k = 0; k < 20000 && !region.is_active<Stay>() && !region.is_active<Safe>(); ++k) {
    step();
    if (!nominal_read && controller_->report().status == control::CycleStatus::kOk) {
      summary_.motion_nominal_s = region.skill<Move>().profile().chi_profile().duration();
      nominal_read = true;
    }
    const auto& c = controller_->robot<0>();
    for (int j = 0; j < 7; ++j)
      summary_.max_tracking_error =
          std::max(summary_.max_tracking_error, std::abs(c.q_cmd[j] - c.measured.position[static_cast<std::size_t>(j)]));
  }
  summary_.reached = region.is_active<Stay>();
  summary_.motion_s = 1e-9 * static_cast<double>(now_ns_) - start;
  // hold_s of cycles at the SYNC period (a time: the count follows kPeriodNs).
  const auto hold_cycles = static_cast<int>(std::llround(hold_s * 1e9 / static_cast<double>(kPeriodNs)));
  for (int k = 0; k < hold_cycles; ++k) step();
  const Eigen::Matrix<double, 7, 1> target = goal();
  const auto& m = controller_->robot<0>().measured;
  for (int j = 0; j < 7; ++j)
    summary_.final_error = std::max(summary_.final_error, std::abs(m.position[static_cast<std::size_t>(j)] - target[j]));
  summary_.final_hold_error = region.skill<Stay>().error().cwiseAbs().maxCoeff();
  summary_.malformed_frames =
      master0_.counters().malformed_frames + master1_.counters().malformed_frames + master2_.counters().malformed_frames;
  summary_.send_failures =
      master0_.counters().send_failures + master1_.counters().send_failures + master2_.counters().send_failures;
  summary_.master_fault = first_fault();
  return summary_;
}

}  // namespace concerto::board
