// The simulated cell around the dual-arm controller: what each cycle senses and how the
// simulated world answers the commands.
#include "apps/assembly_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace concerto::board {
namespace {

using cell::kIiwaArm;
using cell::kLwrArm;
constexpr double kTareTime = 0.1;  // s of resting readings the wrench tare averages

}  // namespace

AssemblySimulation::AssemblySimulation(const AssemblyOptions& options)
    : options_(options),
      dt_(static_cast<double>(options.period_ns) / 1e9),
      arms_{Arm{AssemblyArm(robots::kKukaIiwa14, cell::iiwa_base(), cell::iiwa_home(), 1.4, cell::iiwa_task()),
                WrenchSensor(options.seed * 2 + 1, (Vector6() << 0.8, -0.5, 1.1, 0.02, -0.03, 0.01).finished(), 0.5, 0.02),
                WrenchTare(kTareTime, dt_)},
            Arm{AssemblyArm(robots::kKukaLwr4, cell::lwr_base(), cell::lwr_home(), 1.9, cell::lwr_task()),
                WrenchSensor(options.seed * 2 + 2, (Vector6() << -0.6, 0.9, -0.7, -0.01, 0.02, 0.03).finished(), 0.5, 0.02),
                WrenchTare(kTareTime, dt_)}},
      push_(pre_pick_pushes()),
      recorder_(push_, dt_) {
  control::ControllerParameters parameters;
  parameters.cycle_time = dt_;
  // A sample is stamped when the cycle reads it: its age is 0, any period's limit holds.
  parameters.max_sample_age_ns = std::max(parameters.max_sample_age_ns, options.period_ns);
  parameters.compute_budget_ns = options.compute_budget_ns;
  // Simulated time: an overrun of the host's compute time moves no robot, so overruns are
  // counted here, never a fault (the latency tool measures them against real time).
  parameters.max_overrun_time_ns = std::numeric_limits<std::int64_t>::max();
  controller_ = std::make_unique<cell::Controller>(parameters, cell::make_machine());
  cell::configure(*controller_);
}

template <int kArm>
void AssemblySimulation::sense(Arm& arm, std::int64_t now_ns) noexcept {
  auto& channel = controller_->robot<kArm>();
  const auto& q = arm.world.position();
  const auto& v = arm.world.velocity();
  for (int j = 0; j < 7; ++j) {
    channel.measured.position[static_cast<std::size_t>(j)] = q[j];
    channel.measured.velocity[static_cast<std::size_t>(j)] = v[j];
  }
  channel.measured.fields = kJointPosition | kJointVelocity;
  channel.measured.valid = true;
  channel.measured.stamp_ns = now_ns;

  // The true wrench on the robot (the bore and the rotor's weight at the tool tip, the
  // person's push at the flange), measured by the flange's sensor and tared.
  const double pre_pick_entered = recorder_.pre_pick_entered();
  const bool pushed = kArm == kIiwaArm && options_.disturbance && pre_pick_entered >= 0.0;
  const Vector6 truth = arm.world.load(pushed ? push_.force(t_ - pre_pick_entered) : Eigen::Vector3d::Zero(), dt_);
  bool ready = false;
  const Vector6 tared = arm.tare.apply(arm.sensor.read(truth), ready);
  channel.wrench.force = tared.head<3>();
  channel.wrench.torque = tared.tail<3>();
  channel.wrench.valid = ready;
  channel.wrench.stamp_ns = now_ns;
  recorder_.contact(kArm, arm.world.contact().norm());
}

template <int kArm>
void AssemblySimulation::actuate(Arm& arm) noexcept {
  const auto& command = controller_->robot<kArm>().command;
  cell::Vector7 target = arm.world.position();
  if (command.mode == CommandMode::kPosition)
    for (int j = 0; j < 7; ++j) target[j] = command.position[static_cast<std::size_t>(j)];
  if (arm.world.actuate(target, io_.grippers[static_cast<std::size_t>(kArm)], dt_))
    recorder_.released(kArm, arm.world.insertion_depth());
}

bool AssemblySimulation::step() noexcept {
  const auto now_ns = static_cast<std::int64_t>(cycle_) * options_.period_ns;
  sense<kIiwaArm>(arms_[kIiwaArm], now_ns);
  sense<kLwrArm>(arms_[kLwrArm], now_ns);
  controller_->update(now_ns, io_);
  actuate<kIiwaArm>(arms_[kIiwaArm]);
  actuate<kLwrArm>(arms_[kLwrArm]);
  std::array<double, 14> q{};
  for (int j = 0; j < 7; ++j) {
    q[static_cast<std::size_t>(j)] = arms_[kIiwaArm].world.position()[j];
    q[static_cast<std::size_t>(7 + j)] = arms_[kLwrArm].world.position()[j];
  }
  const double pre_pick_entered = recorder_.pre_pick_entered();
  const bool pushed = options_.disturbance && pre_pick_entered >= 0.0;
  recorder_.record(*controller_, t_, q, pushed ? push_.force(t_ - pre_pick_entered).norm() : 0.0,
                   pre_pick_entered >= 0.0 ? t_ - pre_pick_entered : -1.0);
  ++cycle_;
  t_ = static_cast<double>(cycle_) * dt_;
  if (controller_->report().status == control::CycleStatus::kSafeStop) {
    if (fault_since_ < 0.0) fault_since_ = t_;
  } else {
    fault_since_ = -1.0;
  }
  const bool stuck = fault_since_ >= 0.0 && t_ - fault_since_ >= 1.0;
  return !recorder_.both_finished() && !stuck && t_ < options_.duration;
}

}  // namespace concerto::board
