// What a port writes for one robot before each update() (ros2_control's read): the joint
// state, the raw wrench, whether the robot executes this cycle's command.
#pragma once

#include "concerto/port/joint_state.hpp"
#include "concerto/port/wrench.hpp"

namespace concerto::control {

// R: a control::Robot<G, slot>. Written through Controller::robot_inputs<I>() by the port
// (or a simulation, a test) before update(); the controller only reads it: it checks every
// field each cycle (validity, finiteness, age, reach) before anything reaches a command.
template <class R>
struct RobotInputs {
  // Joint positions (rad), velocities (rad/s), torques (N m) as the port reports them,
  // stamped on the monotonic clock the controller's update() takes.
  JointState<R::kDof> measured;
  // The raw wrench, used when R::kWrench != kNoWrench: sensor axes about the sensor origin
  // (the configuration's wrench_compensation sensor frame; the identity, the default, makes
  // it the flange). Ignored for a robot whose wrench comes from its joint torques
  // (Controller::set_wrench_from_joint_torques<I>()): the port then leaves it alone.
  Wrench wrench;
  // The robot executes this cycle's command (an FRI session commanding and this cycle's
  // reply going out, its drives enabled). While it does not, the controller holds it: its
  // velocity is zero in the QP (the other robots plan around it standing), its command
  // stays the last one it took (where a position-controlled robot holds itself), and when
  // it accepts commands again it starts from rest from there, without catching up.
  bool accepts_commands = true;
};

}  // namespace concerto::control
