#include "sim/assembly_arm.hpp"

namespace concerto::board {

void AssemblyArm::start(const cell::ArmTask& task) noexcept {
  truth_.update(servo_.position());
  bore_.entry = task.bore_entry;
  rotor_tip_ = task.grasp - Eigen::Vector3d(0.0, 0.0, cell::kToolLength);  // the rotor waits under the grasp pose
  previous_tip_z_ = tool_tip().z();
}

AssemblyArm::Vector6 AssemblyArm::load(const Eigen::Vector3d& push, double dt) noexcept {
  truth_.update(servo_.position());
  const Frame& flange = truth_.flange();
  const Eigen::Vector3d tip = tool_tip();
  Eigen::Vector3d at_tip = Eigen::Vector3d::Zero();
  contact_.setZero();
  if (holding_) {
    const double downward_speed = (previous_tip_z_ - tip.z()) / dt;
    contact_ = bore_.force(tip, downward_speed);
    at_tip = contact_ + Eigen::Vector3d(0.0, 0.0, -kRotorWeight);
  }
  previous_tip_z_ = tip.z();
  const Eigen::Vector3d force = at_tip + push;
  const Eigen::Vector3d torque = (tip - flange.origin).cross(at_tip);
  Vector6 w;
  w << flange.rotation.transpose() * force, flange.rotation.transpose() * torque;
  return w;
}

bool AssemblyArm::actuate(const cell::Vector7& target, GripperPort& port, double dt) noexcept {
  servo_.step(target, dt);
  gripper_.step(port, dt);
  // The tip where load() last saw it: the fingers close around what they were at.
  const Eigen::Vector3d tip = tool_tip();
  if (gripper_.closed() && !holding_ && !released_in_bore_ && (tip - rotor_tip_).norm() < kGraspReach) holding_ = true;
  if (!holding_ || gripper_.closed()) return false;
  holding_ = false;
  rotor_tip_ = tip;
  insertion_depth_ = bore_.depth(tip);
  released_in_bore_ = insertion_depth_ > 0.0;
  return true;
}

}  // namespace concerto::board
