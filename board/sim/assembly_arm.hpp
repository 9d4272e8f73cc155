// One arm of the assembly cell's simulated world: its servo, its true kinematics, its
// gripper and the rotor it picks, the bore it inserts the rotor into, and the wrench all of
// that (and a person's push) exerts on it. The in-process simulation senses it through a
// simulated force sensor; behind a simulated FRI controller it becomes external joint
// torques (iiwa) or the KRC's wrench estimate (LWR4).
#pragma once

#include <Eigen/Core>

#include "cell/dual_arm_cell.hpp"
#include "concerto/kinematics/chain_kinematics.hpp"
#include "sim/gripper.hpp"
#include "sim/insertion_contact.hpp"
#include "sim/joint_servo.hpp"

namespace concerto::board {

class AssemblyArm {
 public:
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  static constexpr double kServoTimeConstant = 0.005;  // s
  static constexpr double kRotorWeight = 0.15 * 9.81;  // N
  static constexpr double kGraspReach = 0.01;  // m: the fingers close around the rotor when the tip is this near it

  // chain placed at `base` (its pose in world coordinates), with the cell's tool
  // (cell::tool_in_flange()); velocity_max: every joint's (rad/s).
  template <int kMaxSegments>
  AssemblyArm(const SerialChain<kMaxSegments>& chain, const Frame& base, const cell::Vector7& home, double velocity_max,
              const cell::ArmTask& task) noexcept
      : servo_(home, cell::Vector7::Constant(velocity_max), kServoTimeConstant) {
    (void)truth_.configure(chain);
    (void)truth_.set_base(base);
    (void)truth_.set_tool(cell::tool_in_flange());
    start(task);
  }

  // The wrench on the arm at its present position: the bore's force and the rotor's weight
  // at the tool tip while it holds the rotor, `push` (N, world) at the flange; flange
  // coordinates, [force (N); torque (N m) about the flange origin]. dt (s) since the last
  // call gives the rotor's downward speed for the bore's friction.
  [[nodiscard]] Vector6 load(const Eigen::Vector3d& push, double dt) noexcept;

  // Moves for dt: the servo towards `target` (rad), the gripper by the port's command; the
  // rotor is grasped when the fingers close at it, and left where it is when they open.
  // True when it was released in this step.
  bool actuate(const cell::Vector7& target, GripperPort& port, double dt) noexcept;

  [[nodiscard]] const cell::Vector7& position() const noexcept { return servo_.position(); }  // rad
  [[nodiscard]] const cell::Vector7& velocity() const noexcept { return servo_.velocity(); }  // rad/s
  // The true kinematics at the position of the last load() call.
  [[nodiscard]] const ChainKinematics<7>& kinematics() const noexcept { return truth_; }
  [[nodiscard]] const Eigen::Vector3d& contact() const noexcept { return contact_; }  // N, world: bore on rotor
  [[nodiscard]] bool holding() const noexcept { return holding_; }
  [[nodiscard]] bool gripper_closed() const noexcept { return gripper_.closed(); }
  [[nodiscard]] bool gripper_moving() const noexcept { return gripper_.moving(); }
  [[nodiscard]] bool released_in_bore() const noexcept { return released_in_bore_; }
  // m below the bore's entry where the rotor was last released (0 before).
  [[nodiscard]] double insertion_depth() const noexcept { return insertion_depth_; }

 private:
  [[nodiscard]] Eigen::Vector3d tool_tip() const noexcept { return truth_.tool().origin; }
  void start(const cell::ArmTask& task) noexcept;

  JointServo<7> servo_;
  ChainKinematics<7> truth_;
  Gripper gripper_{0.3};
  InsertionContact bore_;
  Eigen::Vector3d rotor_tip_;  // where the rotor's tip is while it is not held (m, world)
  bool holding_ = false;
  bool released_in_bore_ = false;
  double insertion_depth_ = 0.0;
  double previous_tip_z_ = 0.0;
  Eigen::Vector3d contact_ = Eigen::Vector3d::Zero();
};

}  // namespace concerto::board
