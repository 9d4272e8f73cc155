// What the controller hands a port for one robot after each update() (ros2_control's
// write): the joint command of this cycle.
#pragma once

#include "concerto/port/joint_command.hpp"

namespace concerto::control {

// R: a control::Robot<G, slot>. Written by the controller's update() only:
// Controller::robot_output<I>() is const, so no port, test or application can change a
// command between the controller and the robot.
template <class R>
struct RobotOutput {
  // Positions (rad) within max_tracking_error of the measurement and one velocity limit
  // times dt from the last command, their velocity feed-forward (rad/s), zero torque;
  // mode kNone until the controller starts (nothing to send), kPosition from then on.
  JointCommand<R::kDof> command;
};

}  // namespace concerto::control
