// The controller's own state for one robot, carried from cycle to cycle: the commanded
// position and velocity, this cycle's bounds, the last reading checked, the wrench estimator.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "concerto/port/wrench.hpp"
#include "concerto/sensing/flange_wrench_estimator.hpp"
#include "concerto/task/joint_limits.hpp"

namespace concerto::control {

// R: a control::Robot<G, slot>. Written by the controller only (its update() and its
// set_wrench_from_joint_torques<I>()): Controller::robot_control_state<I>() is const, so a
// port or a test reads q_cmd and qdot but cannot move them.
template <class R>
struct RobotControlState {
  using Vector = Eigen::Matrix<double, R::kDof, 1>;

  Vector q_cmd = Vector::Zero();  // rad: the commanded position, kept within max_tracking_error of the measured one
  Vector qdot = Vector::Zero();   // rad/s: the commanded velocity of the last cycle
  task::JointVelocityBounds<R::kDof> bounds;  // rad/s: this cycle's hard bounds on qdot
  Eigen::Vector3d flange_velocity = Eigen::Vector3d::Zero();  // m/s, base coordinates, of the last command at the measured pose
  // The last reading that passed its check, to bound how far the next one may have moved.
  Vector last_reading = Vector::Zero();  // rad
  std::int64_t last_reading_stamp_ns = 0;
  bool has_last_reading = false;

  // The raw wrench this cycle checked and compensated (R::kWrench != kNoWrench): the port's
  // (RobotInputs::wrench), or the estimate from the joint torques below (flange axes about
  // the flange origin), as the cycle saw it.
  Wrench raw_wrench;

  // A robot that reports external joint torques but no wrench (the iiwa over Sunrise FRI):
  // with wrench_from_joint_torques, the controller estimates raw_wrench from
  // measured.external_torque through torque_wrench once per new sample, with the flange
  // Jacobian and rotation of this cycle's kinematics (no second forward pass), before it
  // checks the inputs.
  // Why the estimator lives here and not in RobotConfiguration, although the application
  // sets it up: past its settings it is running state (the tare's sum and count, the bias,
  // the low-pass filter's value) that the cycle advances with every sample, so it has one
  // writer, the controller, like q_cmd. The configuration stays what the application writes
  // and the cycle reads (filled in, copied or rewritten between runs without cutting into a
  // tare or a filter in progress). The application sets the estimator up only through
  // Controller::set_wrench_from_joint_torques<I>(settings), which checks the settings,
  // returns the status and starts a fresh tare (not RT), and reads it (tared(), bias())
  // through this const state. The wrench compensator, by contrast, stays in the
  // configuration: its one piece of state, the sensor's bias, changes only when the
  // application asks for a tare (its lock-free request_tare()), never from cycle to cycle.
  bool wrench_from_joint_torques = false;
  FlangeWrenchEstimator<R::kDof> torque_wrench;
  std::int64_t last_torque_stamp_ns = -1;  // the sample torque_wrench last took
};

}  // namespace concerto::control
